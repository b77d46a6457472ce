// hquad remesh: the quad-dominant mesh of IN, once or for a list of
// spacings or target counts from one field solve (all outputs or none).
#include <iostream>
#include <memory>

#include "cli.h"

namespace hquad_cli {
namespace {

struct RemeshArgs {
  AutoArgs autoc;
  CommonArgs common;
  std::string output;
  std::string constraints;
  std::string weights = "cotan";
  std::string report;
  std::string field;
  std::string spacing;                   // one value or a comma-separated list
  std::string target_vertices = "5000";  // likewise
  double alpha = 1;
  double tau = 0.5;
  double feature_angle = 40;
  bool no_features = false;
  bool conforming = false;
  bool triangulate = false;
  bool keep_t_junctions = false;
};

int run_remesh(const RemeshArgs& a, bool spacing_given, bool target_given) {
  namespace api = hquad::api;
  const api::Progress progress = stderr_progress(a.common.quiet);
  if (spacing_given && target_given) throw hquad::OptionError("give --spacing or --target-vertices, not both");
  api::RemeshRequest request;
  request.output = a.output;
  request.report = a.report;
  hquad::RemeshOptions& o = request.options;
  o.weights = api::parse_weights(a.weights);
  o.alpha = a.alpha;
  o.tau = a.tau;
  o.features = !a.no_features;
  o.feature_angle_deg = a.feature_angle;
  o.conforming = a.conforming;
  o.triangulate = a.triangulate;
  o.join_t_junctions = !a.keep_t_junctions;
  request.vary = spacing_given ? api::RunParameter::Spacing : api::RunParameter::TargetVertices;
  request.values = spacing_given ? parse_number_list(a.spacing, "--spacing")
                                 : parse_number_list(a.target_vertices, "--target-vertices");
  request.field_file = a.field;
  request.weld = a.common.weld;
  // The constraint options (and the file's name) are checked against --field
  // with every output path before any work; the file is read next, before
  // the mesh, so a typo there fails fast.
  request.constraints = constraint_request(a.autoc, "");
  request.constraints.spec_name = a.constraints;
  const std::vector<api::PlannedRun> plan = api::plan_runs(request);
  api::read_constraint_file(request.constraints, a.constraints);
  const api::LoadOptions lo = load_options(a.common);
  const api::LoadedMesh l = api::load_mesh(a.common.input, lo, progress);
  const api::RemeshRunsResult result = api::remesh_runs(l, request, plan, progress);
  if (a.common.json) std::cout << api::remesh_reports(l, request, result).dump(2) << "\n";
  return kOk;
}

}  // namespace

Subcommand add_remesh(CLI::App& app) {
  auto args = std::make_shared<RemeshArgs>();
  RemeshArgs& a = *args;
  CLI::App* rem = app.add_subcommand("remesh", "Remesh IN into a quad-dominant mesh OUT (.obj, .off, .ply, .gltf, .glb)");
  add_common(rem, a.common);
  rem->add_option("output", a.output, "Output mesh (.obj, .off, .ply, .gltf or .glb)")->required();
  rem->add_option("-c,--constraints", a.constraints,
                  "Constraint file (JSON; see README). Without it: automatic constraints (--auto)");
  CLI::Option* spacing_opt = rem->add_option(
      "--spacing", a.spacing,
      "Isotropic spacing h in model units; a list H1,H2,... writes one output per value ({} in OUT), "
      "every one or, if a value fails, none");
  CLI::Option* target_opt =
      rem->add_option("--target-vertices", a.target_vertices,
                      "Choose h so the output has about N vertices (default 5000); a list N1,N2,... as for --spacing");
  rem->add_option("--field", a.field, "Use the field written by 'hquad field' for this mesh instead of solving it again");
  rem->add_option("--alpha", a.alpha, "Curvature sensitivity of the spacing (paper eq. 13); 0 = isotropic")
      ->capture_default_str();
  rem->add_option("--tau", a.tau, "Lines stop closer than tau*h to a line of their family")->capture_default_str();
  rem->add_option("--weights", a.weights, "Laplacian weights: cotan or mean-value")->capture_default_str();
  rem->add_option("--feature-angle", a.feature_angle,
                  "Input edges with a dihedral angle above DEG degrees are sharp features, kept as output edges")
      ->capture_default_str();
  rem->add_flag("--no-features", a.no_features, "Do not keep sharp features");
  rem->add_flag("--conforming", a.conforming,
                "Conforming output of quads and triangles only: T-junctions resolved, larger polygons cut");
  rem->add_flag("--keep-t-junctions", a.keep_t_junctions,
                "Keep every stopped flow line as it stops (the paper's output); by default stopped lines that meet "
                "end to end across a few quads are carried on to each other");
  rem->add_flag("--triangulate", a.triangulate,
                "All-triangle output: each quad split along its shorter diagonal (after --conforming if given)");
  rem->add_option("--report", a.report, "Write a JSON report (options, stage times, counts)");
  add_auto(rem, a.autoc);
  return {rem, [args, spacing_opt, target_opt] {
            return run_remesh(*args, spacing_opt->count() > 0, target_opt->count() > 0);
          }};
}

}  // namespace hquad_cli
