// hquad field: solve the harmonic field under constraints, report its
// critical points, optionally write it (the file `remesh --field` reads).
#include <iostream>
#include <memory>

#include "cli.h"

namespace hquad_cli {
namespace {

struct FieldArgs {
  CommonArgs common;
  std::string constraints;
  std::string output;
  std::string weights = "cotan";
  AutoArgs autoc;
};

int run_field(const FieldArgs& a) {
  namespace api = hquad::api;
  const api::Progress progress = stderr_progress(a.common.quiet || a.common.json);
  api::FieldOptions fo;
  fo.weights = api::parse_weights(a.weights);
  // The constraints are read before the mesh so a typo there fails fast.
  const api::ConstraintRequest request = constraint_request(a.autoc, a.constraints);
  if (!a.output.empty()) api::check_mesh_output_path(a.output);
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
  add_auto(cmd, args->autoc);
  return {cmd, [args] { return run_field(*args); }};
}

}  // namespace hquad_cli
