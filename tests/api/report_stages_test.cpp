// The report's "stages" cover the whole run (issue 18): every stage the
// progress lines name, reading and preparation included, with the same
// seconds, so a user sees where the time of a run went.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <map>

#include "hquad/hquad.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

namespace {

// Stage name to seconds, summed over repeats (tracing in a second round).
struct StageLog {
  std::map<std::string, double> seconds;
  api::Progress progress() {
    api::Progress p;
    p.stage = [this](const std::string& name, double s, const std::string&) { seconds[name] += s; };
    return p;
  }
};

}  // namespace

TEST(ReportStages, EveryProgressStageIsInTheReport) {
  const auto s = shapes::torus(60, 24);
  StageLog log;
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus", {}, log.progress());
  const fs::path dir = fs::temp_directory_path() / ("hquad_report_stages_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  api::RemeshRequest req;
  req.output = (dir / "m.obj").string();
  req.options.target_vertices = 400;
  const api::RemeshRunsResult r = api::remesh_runs(l, req, api::plan_runs(req), log.progress());
  fs::remove_all(dir);
  const api::Json stages = api::remesh_report(l, req, r, 0)["stages"];
  for (const char* name : {"read", "prepare", "constraints", "field", "tracing", "extraction", "write"})
    EXPECT_TRUE(log.seconds.count(name)) << name << " was not reported to the progress";
  for (const auto& [name, sec] : log.seconds) {
    ASSERT_TRUE(stages.contains(name)) << name << " is missing from " << stages.dump();
    EXPECT_GE(stages[name].get<double>(), 0.0) << name;
  }
  // Stages run once have the progress line's very value.
  for (const char* name : {"read", "prepare", "constraints", "field", "write"})
    EXPECT_EQ(stages[name].get<double>(), log.seconds[name]) << name;
}

TEST(ReportStages, GivenFieldHasNoConstraintTime) {
  const auto s = shapes::torus(60, 24);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus");
  api::ConstraintRequest creq;
  creq.diameter = true;
  const api::ChosenConstraints chosen = api::choose_constraints(creq, l, 0);
  EXPECT_GT(chosen.seconds, 0.0);
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  req.field_values = solve_remesh_field(l.prepared, chosen.vertex, RemeshOptions()).u;
  const api::RemeshRunsResult r = api::compute_runs(l, req, api::plan_memory_runs(req));
  const api::Json stages = api::remesh_report(l, req, r, 0)["stages"];
  EXPECT_EQ(stages["constraints"].get<double>(), 0.0);
  EXPECT_GT(stages["prepare"].get<double>(), 0.0);
}
