#pragma once
// Helpers the remesh tests share: point constraints from a list, and the
// properties every remesh output must have.
#include <gtest/gtest.h>

#include <initializer_list>
#include <utility>

#include "hquad/mesh/closest_point.h"
#include "hquad/remesh.h"

namespace hquad::testing_util {

inline VertexConstraints points(std::initializer_list<std::pair<Index, double>> list) {
  VertexConstraints c;
  for (auto [v, x] : list) {
    c.vertices.push_back(v);
    c.values.push_back(x);
  }
  return c;
}

/// Closed / manifold / oriented as the input, the same chi and boundary loop
/// count, every output vertex a valid surface point at its stored position
/// and (sampled) on the input surface.
inline void expect_valid(const PreparedMesh& pm, const RemeshResult& r) {
  const MeshCheck& c = r.check;
  EXPECT_TRUE(c.manifold()) << "nonmanifold edges " << c.nonmanifold_edges << ", inconsistent " << c.inconsistent_edges
                            << ", repeated " << c.repeated_vertex_faces << ", nm vertices " << c.nonmanifold_vertices;
  long chi = 0;
  for (const auto& comp : pm.mesh.components()) chi += comp.euler_characteristic;
  EXPECT_EQ(c.euler_characteristic(), chi);
  EXPECT_EQ(c.boundary_loops, pm.mesh.boundary_loops().size());
  EXPECT_EQ(c.closed(), pm.mesh.boundary_loops().empty());
  ASSERT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
  const double tol = 1e-9 * pm.mesh.bbox_diagonal();
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    const SurfacePoint& p = r.vertex_points[v];
    EXPECT_NO_THROW(p.validate(pm.mesh)) << "output vertex " << v;
    EXPECT_LT((r.mesh.positions[v] - (p.position(pm.mesh) + pm.mesh.origin())).norm(), tol) << "output vertex " << v;
  }
  for (Index v = 0; v < r.mesh.num_vertices(); v += 7)
    EXPECT_LT(closest_point(pm.mesh, r.mesh.positions[v] - pm.mesh.origin()).distance, tol);
}

}  // namespace hquad::testing_util
