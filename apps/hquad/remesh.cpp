// hquad remesh: the quad-dominant mesh of IN, once or for a list of
// spacings or target counts from one field solve (all outputs or none).
#include <iostream>
#include <memory>

#include "cli.h"
#include "remesh_options.h"

namespace hquad_cli {
namespace {

struct RemeshArgs {
  RemeshOptionArgs opt;
  std::string input;
  std::string output;
  std::string report;
  bool json = false;
  bool quiet = false;
};

int run_remesh(const RemeshArgs& a, bool spacing_given, bool target_given) {
  namespace api = hquad::api;
  const api::Progress progress = stderr_progress(a.quiet);
  if (spacing_given && target_given) throw hquad::OptionError("give --spacing or --target-vertices, not both");
  api::RemeshRequest request;
  request.output = a.output;
  request.report = a.report;
  hquad::RemeshOptions& o = request.options;
  o.weights = api::parse_weights(a.opt.weights);
  o.alpha = a.opt.alpha;
  o.tau = a.opt.tau;
  o.features = !a.opt.no_features;
  o.feature_angle_deg = a.opt.feature_angle;
  o.conforming = a.opt.conforming;
  o.triangulate = a.opt.triangulate;
  o.join_t_junctions = !a.opt.keep_t_junctions;
  o.max_deviation = a.opt.max_deviation;
  o.max_vertices = a.opt.max_vertices;
  request.vary = spacing_given ? api::RunParameter::Spacing : api::RunParameter::TargetVertices;
  request.values = spacing_given ? parse_number_list(a.opt.spacing, "--spacing")
                                 : parse_number_list(a.opt.target_vertices, "--target-vertices");
  request.field_file = a.opt.field;
  request.sizing_file = a.opt.sizing;
  request.sizing_scale = a.opt.sizing_scale;
  if (!a.opt.sizing.empty() && !target_given) {
    // The field as given: no count to steer towards.
    request.values.clear();
    o.target_vertices = 0;
  }
  request.weld = a.opt.weld;
  // The constraint options (and the file's name) are checked against --field
  // with every output path before any work; the file is read next, before
  // the mesh, so a typo there fails fast.
  request.constraints = constraint_request(a.opt.autoc, "");
  request.constraints.spec_name = a.opt.constraints;
  const std::vector<api::PlannedRun> plan = api::plan_runs(request);
  api::read_constraint_file(request.constraints, a.opt.constraints);
  api::LoadOptions lo;
  lo.weld = a.opt.weld;
  lo.strict = a.opt.strict;
  const api::LoadedMesh l = api::load_mesh(a.input, lo, progress);
  const api::RemeshRunsResult result = api::remesh_runs(l, request, plan, progress);
  if (a.json) std::cout << api::remesh_reports(l, request, result).dump(2) << "\n";
  return kOk;
}

}  // namespace

Subcommand add_remesh(CLI::App& app) {
  auto args = std::make_shared<RemeshArgs>();
  RemeshArgs& a = *args;
  CLI::App* rem = app.add_subcommand("remesh", "Remesh IN into a quad-dominant mesh OUT (.obj, .off, .ply, .gltf, .glb)");
  rem->add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl, .gltf, .glb)")->required();
  rem->add_option("output", a.output, "Output mesh (.obj, .off, .ply, .gltf or .glb)")->required();
  const RemeshOptionSet set = add_remesh_options(rem, a.opt);
  rem->add_option("--report", a.report, "Write a JSON report (options, stage times, counts)");
  rem->add_flag("--json", a.json, "Print one JSON object on stdout instead of text");
  rem->add_flag("-q,--quiet", a.quiet, "No progress output on stderr");
  return {rem, [args, set] {
            return run_remesh(*args, set.spacing->count() > 0, set.target_vertices->count() > 0);
          }};
}

}  // namespace hquad_cli
