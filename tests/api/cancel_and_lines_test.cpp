// Cancelling a remesh between stages (api::Progress::cancelled, for the
// server's superseded jobs), the traced lines kept for the viewer's
// overlay, and loading a mesh file held in memory (an upload).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hquad/hquad.h"
#include "shapes.h"

using namespace hquad;

namespace {

api::LoadedMesh torus() {
  const auto s = shapes::torus(60, 24);
  return api::load_mesh(s.xyz(), s.face_lists(), "torus");
}

}  // namespace

TEST(CancelRemesh, StopsAtTheStageAfterTheRequestWithCancelled) {
  const api::LoadedMesh l = torus();
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  std::vector<std::string> stages;
  bool stop = false;
  api::Progress progress;
  progress.stage = [&](const std::string& name, double, const std::string&) {
    stages.push_back(name);
    if (name == "spacing") stop = true;  // asked during the first round
  };
  progress.cancelled = [&] { return stop; };
  EXPECT_THROW(api::compute_runs(l, req, api::plan_memory_runs(req), progress), Cancelled);
  // The stage after the request was not run.
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.back(), "spacing");
  EXPECT_TRUE(std::find(stages.begin(), stages.end(), "tracing") == stages.end());
}

TEST(CancelRemesh, CancelledBeforeTheFieldSolvesNothing) {
  const api::LoadedMesh l = torus();
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  std::vector<std::string> stages;
  api::Progress progress;
  progress.stage = [&](const std::string& name, double, const std::string&) { stages.push_back(name); };
  progress.cancelled = [] { return true; };
  EXPECT_THROW(api::compute_runs(l, req, api::plan_memory_runs(req), progress), Cancelled);
  EXPECT_TRUE(std::find(stages.begin(), stages.end(), "field") == stages.end());
}

TEST(CancelRemesh, ACallbackThatNeverCancelsChangesNothing) {
  const api::LoadedMesh l = torus();
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  const api::RemeshRunsResult plain = api::compute_runs(l, req, api::plan_memory_runs(req));
  api::Progress progress;
  int asked = 0;
  progress.cancelled = [&] { return ++asked < 0; };
  req.options.keep_flow_lines = true;
  const api::RemeshRunsResult watched = api::compute_runs(l, req, api::plan_memory_runs(req), progress);
  EXPECT_GT(asked, 3);
  EXPECT_EQ(write_mesh_to_string(plain.runs[0].result.mesh, MeshFormat::Obj),
            write_mesh_to_string(watched.runs[0].result.mesh, MeshFormat::Obj));
}

TEST(FlowLines, KeptOnlyWhenAskedOneLinePerTracedLineOnTheSurface) {
  const api::LoadedMesh l = torus();
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  const RemeshResult without = api::compute_runs(l, req, api::plan_memory_runs(req)).runs[0].result;
  EXPECT_TRUE(without.flow_lines.empty());
  req.options.keep_flow_lines = true;
  const RemeshResult r = api::compute_runs(l, req, api::plan_memory_runs(req)).runs[0].result;
  std::size_t gradient = 0, iso = 0;
  for (const TracedLine& t : r.flow_lines) {
    (t.family == 0 ? gradient : iso) += 1;
    EXPECT_TRUE(t.family == 0 || t.family == 1);
    EXPECT_GE(t.points.size(), 2u);
  }
  EXPECT_EQ(gradient, r.gradient_lines);
  EXPECT_EQ(iso, r.isolines);
  // Every point lies on the torus (shapes::torus's radii 2 and 0.7), in
  // model units: within the chord error of its 60 x 24 facets.
  const double big = 2.0, small = 0.7;
  for (const TracedLine& t : r.flow_lines)
    for (const Vec3& p : t.points) {
      const double ring = std::hypot(p.x(), p.y()) - big;
      EXPECT_NEAR(std::hypot(ring, p.z()), small, 0.02);
    }
}

TEST(LoadFromBuffer, ReadsByTheNamesExtensionAndNamesItInErrors) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  const api::LoadedMesh l = api::load_mesh_from_buffer(obj, "tet.obj");
  EXPECT_EQ(l.source, "tet.obj");
  EXPECT_EQ(l.prepared.mesh.num_vertices(), 4u);
  try {
    api::load_mesh_from_buffer("v 0 0 0\nf 1 2 3\n", "bad.obj");
    FAIL() << "an index out of range must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos) << e.what();
  }
  EXPECT_THROW(api::load_mesh_from_buffer(obj, "tet.xyz"), InputError);
}
