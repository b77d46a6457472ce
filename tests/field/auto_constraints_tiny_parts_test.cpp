// Automatic constraints on parts too small to have a strict Poisson maximum.
#include <gtest/gtest.h>

#include "hquad/field/auto_constraints.h"
#include "hquad/field/harmonic.h"
#include "shapes.h"

using namespace hquad;

// A sphere and 12 corner tetrahedra (the corner of a cube cut off): the
// seed is the vertex farthest along edges, and the others' Poisson values
// tie, so none is a strict maximum; each still needs a maximum, or its field
// is constant and the whole run fails ("fewer than two distinct constraint
// values").
TEST(AutoConstraintsTinyParts, EveryComponentGetsTwoValues) {
  shapes::Shape s = shapes::icosphere(3);
  const std::vector<Vec3> tet = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const std::vector<Triangle> tris = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (int c = 0; c < 12; ++c) {
    const Index base = Index(s.positions.size());
    for (const Vec3& p : tet) s.positions.push_back(Vec3(3.0 + c, 0, 0) + (0.1 + 0.003 * c) * p);
    for (const Triangle& t : tris) s.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const TriMesh m = s.mesh();
  ASSERT_EQ(m.num_components(), 13u);
  const AutoConstraints ac = auto_constraints(m);
  std::vector<double> lo(m.num_components(), 1e300), hi(m.num_components(), -1e300);
  for (std::size_t i = 0; i < ac.constraints.vertices.size(); ++i) {
    const Index c = m.vertex_component(ac.constraints.vertices[i]);
    lo[c] = std::min(lo[c], ac.constraints.values[i]);
    hi[c] = std::max(hi[c], ac.constraints.values[i]);
  }
  for (Index c = 0; c < m.num_components(); ++c) EXPECT_LT(lo[c], hi[c]) << "component " << c;
  EXPECT_NO_THROW(solve_harmonic(m, ac.constraints));
}
