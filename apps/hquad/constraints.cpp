// hquad constraints: write the automatic (or diameter) constraints as an
// editable constraint file in input vertex numbering.
#include <iostream>
#include <memory>

#include "cli.h"

namespace hquad_cli {
namespace {

struct ConstraintsArgs {
  CommonArgs common;
  AutoArgs autoc;
  std::string output;
};

int run_constraints(const ConstraintsArgs& a) {
  namespace api = hquad::api;
  const api::Progress progress = stderr_progress(a.common.quiet || a.common.json);
  api::check_output_path(a.output);
  const api::LoadOptions lo = load_options(a.common);
  const api::LoadedMesh l = api::load_mesh(a.common.input, lo, progress);
  const api::ChosenConstraints chosen =
      api::choose_constraints(constraint_request(a.autoc, ""), l, api::field_cluster_radius(l.prepared), progress);
  const hquad::ConstraintSpec spec = api::constraints_as_spec(chosen, l);
  api::StageClock clock;
  write_output_file(a.output, hquad::constraints_to_json(spec));
  progress.report_stage("write", clock.lap(), a.output);
  if (a.common.json) std::cout << api::constraints_report(a.output, chosen, spec.points.size()).dump(2) << "\n";
  return kOk;
}

}  // namespace

Subcommand add_constraints(CLI::App& app) {
  auto args = std::make_shared<ConstraintsArgs>();
  CLI::App* cmd =
      app.add_subcommand("constraints", "Write the automatic constraints as an editable constraint file");
  add_common(cmd, args->common);
  cmd->add_option("-o,--output", args->output, "Constraint file to write (JSON)")->required();
  add_auto(cmd, args->autoc);
  return {cmd, [args] { return run_constraints(*args); }};
}

}  // namespace hquad_cli
