// Integration tests on the shared real meshes (skipped when ../shared is absent).
#include <gtest/gtest.h>

#include <filesystem>

#include "hquad/field/resolve_constraints.h"
#include "hquad/io/read_mesh.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/remesh.h"

namespace fs = std::filesystem;
using namespace hquad;

namespace {

std::vector<fs::path> shared_meshes() {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(HQUAD_SHARED_DIR) / "data" / "meshes";
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".obj") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class SharedMesh : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(SharedMesh, DefaultRemeshIsValidAndOnTheSurface) {
  const fs::path path = fs::path(HQUAD_SHARED_DIR) / "data" / "meshes" / (GetParam() + ".obj");
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  const TriMesh& m = pm.mesh;
  for (std::size_t target : {std::size_t(2000), std::size_t(5000)}) {
    RemeshOptions o;
    o.target_vertices = target;
    const RemeshResult r = remesh(pm, diameter_constraints(m), o);
    SCOPED_TRACE(GetParam() + " at " + std::to_string(target));
    EXPECT_TRUE(r.check.manifold());
    long chi = 0;
    for (const auto& c : m.components()) chi += c.euler_characteristic;
    EXPECT_EQ(r.check.euler_characteristic(), chi);
    EXPECT_EQ(r.check.closed(), m.boundary_loops().empty());
    EXPECT_EQ(r.check.boundary_loops, m.boundary_loops().size());
    EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
    // Every vertex is a point of the input surface: exactly its surface point,
    // and (sampled) within 1e-6 of the diagonal from the surface.
    ASSERT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
    for (Index v = 0; v < r.mesh.num_vertices(); ++v)
      ASSERT_LT((r.vertex_points[v].position(m) + m.origin() - r.mesh.positions[v]).norm(), 1e-9 * m.bbox_diagonal());
    for (Index v = 0; v < r.mesh.num_vertices(); v += 97)
      EXPECT_LT(closest_point(m, r.mesh.positions[v] - m.origin()).distance, 1e-6 * m.bbox_diagonal());
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, SharedMesh,
                         ::testing::Values("botijo", "camelhead", "eight_hole", "fandisk", "fertility", "hand", "joint",
                                           "knot", "nefertiti", "octopus", "plane_holes", "rocker-arm"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });
