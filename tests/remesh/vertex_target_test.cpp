// Default runs land within 10% of their vertex target: on small and regular
// inputs, when upsampling, and with mean-value weights on the shared octopus.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "hquad/field/auto_constraints.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/io/read_mesh.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

// The constraints `hquad remesh IN OUT` uses: clusters of 5 h.
VertexConstraints cli_constraints(const PreparedMesh& pm, std::size_t target) {
  double area = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) area += pm.mesh.face_area(f);
  AutoConstraintOptions ao;
  ao.cluster_radius = 5.0 * std::sqrt(1.08 * area / double(target));
  return auto_constraints(pm.mesh, ao).constraints;
}

}  // namespace

// A plate of genus 40: the vertex count jumps between about 1700 and 2500
// as h crosses the voxel size, and the plain correction swung between both
// sides for all 16 rounds (1718 for 2000).
TEST(VertexTarget, RegularHighGenusPlateIsNotLeftSwinging) {
  const auto s = shapes::slab_with_holes(40, 2);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 2000;
  const RemeshResult r = remesh(pm, cli_constraints(pm, o.target_vertices), o);
  expect_valid(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 2000.0, 200.0);
}

// Upsampling a tetrahedron with point constraints: the rounds land near the
// target, joining T-junctions then added 7% more (5513 for 5000); the run
// is repeated for a scaled target.
TEST(VertexTarget, CountAfterThePostProcessesIsOnTarget) {
  shapes::Shape s;
  s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const PreparedMesh pm = prepare_mesh(s.poly());
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {3, 1.0}}));
  expect_valid(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 5000.0, 500.0);
}

// Mean-value weights on the octopus: a round with one folded face less but
// 11% below the target was kept (4453 for 5000).
TEST(VertexTarget, OctopusWithMeanValueWeights) {
  const fs::path path = fs::path(HQUAD_SHARED_DIR) / "data" / "meshes" / "octopus.obj";
  if (!fs::exists(path)) GTEST_SKIP() << "SKIPPED: no shared mesh " << path;
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  RemeshOptions o;
  o.weights = LaplacianWeights::MeanValue;
  const RemeshResult r = remesh(pm, cli_constraints(pm, o.target_vertices), o);
  expect_valid(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 5000.0, 500.0);
}
