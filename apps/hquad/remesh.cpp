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
  api::RemeshRequest request = remesh_request_of(a.opt, spacing_given, target_given);
  request.output = a.output;
  request.report = a.report;
  // The constraint options (and the file's name) are checked against --field
  // with every output path before any work; the file is read next, before
  // the mesh, so a typo there fails fast.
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
