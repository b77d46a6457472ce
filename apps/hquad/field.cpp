// hquad field: solve the harmonic field under constraints, report its
// critical points, optionally write it (the file `remesh --field` reads).
#include <iostream>
#include <memory>

#include "cli.h"
#include "hquad/remesh.h"

namespace hquad_cli {
namespace {

struct FieldArgs {
  CommonArgs common;
  std::string constraints;
  std::string output;
  std::string weights = "cotan";
  AutoArgs autoc;
  // --sizing-out: the spacing a remesh with these options would start from.
  std::string sizing_out;
  double spacing = 0;
  std::size_t target_vertices = 5000;
  double alpha = 1;
  std::string sizing;
  double sizing_scale = 1;
};

int run_field(const FieldArgs& a, bool spacing_given, bool target_given) {
  namespace api = hquad::api;
  const api::Progress progress = stderr_progress(a.common.quiet || a.common.json);
  api::FieldOptions fo;
  fo.weights = api::parse_weights(a.weights);
  // The constraints are read before the mesh so a typo there fails fast.
  const api::ConstraintRequest request = constraint_request(a.autoc, a.constraints);
  if (!a.output.empty()) api::check_mesh_output_path(a.output);
  if (!a.sizing_out.empty()) api::check_mesh_output_path(a.sizing_out);
  if (spacing_given && target_given) throw hquad::OptionError("give --spacing or --target-vertices, not both");
  if (spacing_given && !a.sizing.empty())
    throw hquad::OptionError("--sizing gives the spacing; it cannot be combined with --spacing");
  const api::LoadOptions lo = load_options(a.common);
  const api::LoadedMesh l = api::load_mesh(a.common.input, lo, progress);
  const api::ChosenConstraints chosen =
      api::choose_constraints(request, l, api::field_cluster_radius(l.prepared), progress);
  const api::FieldResult field = api::compute_field(l, chosen, fo, progress);
  if (!a.output.empty()) {
    api::StageClock clock;
    write_output_file(a.output, api::field_file_contents(a.output, l, field.u));
    progress.report_stage("write", clock.lap(), a.output);
  }
  if (!a.sizing_out.empty()) {
    api::StageClock clock;
    api::RemeshRequest rr;
    rr.sizing_file = a.sizing;
    rr.sizing_scale = a.sizing_scale;
    rr.options.alpha = a.alpha;
    rr.options.spacing = spacing_given ? a.spacing : 0;
    rr.options.target_vertices = !a.sizing.empty() && !target_given ? 0 : a.target_vertices;
    rr.options.sizing = api::request_sizing(l, rr);
    const hquad::VertexData<double> h = hquad::pipeline_sizing(l.prepared, field.u, rr.options);
    write_output_file(a.sizing_out, api::sizing_file_contents(a.sizing_out, l, h));
    progress.report_stage("write", clock.lap(), a.sizing_out);
  }
  if (a.common.json) std::cout << api::field_report(l, chosen, fo, field, a.output).dump(2) << "\n";
  return kOk;
}

}  // namespace

Subcommand add_field(CLI::App& app) {
  auto args = std::make_shared<FieldArgs>();
  CLI::App* cmd = app.add_subcommand("field", "Solve the harmonic field under constraints and write it");
  add_common(cmd, args->common);
  cmd->add_option("-c,--constraints", args->constraints,
                  "Constraint file (JSON; see README). Without it: automatic constraints (--auto)");
  cmd->add_option("-o,--output", args->output, "Output mesh with the field as vertex property 'u' (.ply)");
  cmd->add_option("--weights", args->weights, "Laplacian weights: cotan or mean-value")->capture_default_str();
  cmd->add_option("--sizing-out", args->sizing_out,
                  "Write the spacing h a remesh with these options would start from (before alpha's eq. 13) as a "
                  "PLY of the input with vertex property h, the file --sizing reads");
  CLI::Option* spacing = cmd->add_option("--spacing", args->spacing, "With --sizing-out: the constant spacing h");
  CLI::Option* target = cmd->add_option("--target-vertices", args->target_vertices,
                                        "With --sizing-out: the output vertex count h is chosen for")
                            ->capture_default_str();
  cmd->add_option("--alpha", args->alpha, "With --sizing-out: the curvature sensitivity the count is estimated with")
      ->capture_default_str();
  cmd->add_option("--sizing", args->sizing,
                  "With --sizing-out: a sizing field (as remesh --sizing), scaled to --target-vertices if given");
  cmd->add_option("--sizing-scale", args->sizing_scale, "With --sizing-out: multiply the --sizing field by S")
      ->capture_default_str();
  add_auto(cmd, args->autoc);
  return {cmd, [args, spacing, target] { return run_field(*args, spacing->count() > 0, target->count() > 0); }};
}

}  // namespace hquad_cli
