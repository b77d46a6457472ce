// Every defective real mesh of shared/data/awkward gives a valid remesh with
// its repairs reported (skipped, loudly, when the shared data is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "component_topology.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/io/read_mesh.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

fs::path awkward(const std::string& name) { return fs::path(HQUAD_SHARED_DIR) / "data" / "awkward" / (name + ".obj"); }

Index repairs_made(const RepairReport& r) {
  return r.welded + r.degenerate_faces + r.unreferenced + r.flipped + r.split_vertices + r.triangulated_polygons +
         r.edge_splits;
}

// Prepared, remeshed at the default target, valid per component.
void remesh_awkward(const std::string& name) {
  const fs::path path = awkward(name);
  if (!fs::exists(path)) GTEST_SKIP() << "SKIPPED: no shared mesh " << path;
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  EXPECT_GT(repairs_made(pm.repairs), 0u) << "an awkward mesh needs a repair, and it is reported";
  // The constraints `hquad remesh IN OUT` uses: clusters of 5 h.
  double area = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) area += pm.mesh.face_area(f);
  AutoConstraintOptions ao;
  ao.cluster_radius = 5.0 * std::sqrt(1.08 * area / 5000.0);
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh, ao).constraints);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 5000.0, 500.0);
}

}  // namespace

TEST(AwkwardMeshes, CowWithAPinchedVertex) { remesh_awkward("cow"); }
TEST(AwkwardMeshes, BunnyWithHolesAndUnreferencedVertices) { remesh_awkward("stanford-bunny"); }
TEST(AwkwardMeshes, OgreOf44Components) { remesh_awkward("ogre"); }
// Non-manifold edges, cut into manifold sheets by prepare_mesh.
TEST(AwkwardMeshes, BeetleWithNonManifoldEdges) { remesh_awkward("beetle"); }

// Ogre's first rounds failed on one horn at chi 0 for 2, a manifold output
// with no defect to point at: the perturbed stop distance kept it twice and
// only two 0.9 steps of the part cut it (4 failed rounds before the first
// valid one). RemeshOptions::refine_unlocated_handles takes 0.8 at the second failure.
TEST(AwkwardMeshes, OgreHornCutInFewerFailedRounds) {
  const fs::path path = awkward("ogre");
  if (!fs::exists(path)) GTEST_SKIP() << "SKIPPED: no shared mesh " << path;
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  double area = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) area += pm.mesh.face_area(f);
  AutoConstraintOptions ao;
  ao.cluster_radius = 5.0 * std::sqrt(1.08 * area / 5000.0);
  RemeshOptions o;
  int failed_before_valid = 0;
  bool valid_seen = false;
  o.progress = [&](const std::string& stage, double, const std::string& detail) {
    if (stage != "extraction" || valid_seen) return;
    if (detail.find("retrying") != std::string::npos)
      ++failed_before_valid;
    else
      valid_seen = true;
  };
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh, ao).constraints, o);
  expect_valid(pm, r);
  EXPECT_TRUE(valid_seen);
  // Four failed rounds before the rule; the first failure gets a perturbed
  // round (remesh_attempts.cpp), the second the finer component. With the
  // small parts' own spacing the first round also fails on component 30
  // (non-manifold edges, cut by the local refinement): three.
  EXPECT_LE(failed_before_valid, 3);
  EXPECT_LT(r.attempts, 16);
  // Valence-two vertices: the small parts that had most of them (176 on
  // main) are minimal meshes now; DissolveValenceTwo.* test the pass itself.
}
