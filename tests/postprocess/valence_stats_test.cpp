#include "hquad/postprocess/valence_stats.h"

#include <gtest/gtest.h>

#include "shapes.h"

using namespace hquad;

namespace {

// An nx-by-ny grid of quads in the plane: (nx-1)(ny-1) interior vertices.
PolyMesh quad_grid(int nx, int ny) {
  PolyMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back(Vec3(i, j, 0));
  auto id = [&](int i, int j) { return Index(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

// The six quads of a cube, outward.
PolyMesh cube(Index offset = 0) {
  PolyMesh m;
  for (int k = 0; k < 8; ++k) m.positions.push_back(Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  const Index f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) m.add_face({q[0] + offset, q[1] + offset, q[2] + offset, q[3] + offset});
  return m;
}

}  // namespace

TEST(ValenceStats, RegularGridHasOnlyValenceFourInside) {
  const ValenceStats s = valence_stats(quad_grid(5, 4));
  EXPECT_EQ(s.interior_vertices, 12u);  // 4 x 3 inner vertices; the boundary ones are not counted
  EXPECT_EQ(s.irregular_vertices, 0u);
  ASSERT_EQ(s.histogram.size(), 1u);
  EXPECT_EQ(s.histogram.at(4), 12u);
}

TEST(ValenceStats, CubeCornersAreValenceThree) {
  const ValenceStats s = valence_stats(cube());
  EXPECT_EQ(s.interior_vertices, 8u);
  EXPECT_EQ(s.irregular_vertices, 8u);
  EXPECT_EQ(s.histogram.at(3), 8u);
}

TEST(ValenceStats, ValenceCountsDistinctEdgesOfAnyFaceSize) {
  // A closed triangle mesh: the icosahedron has twelve vertices of valence 5.
  const ValenceStats ico = valence_stats(shapes::icosphere(0).poly());
  EXPECT_EQ(ico.interior_vertices, 12u);
  EXPECT_EQ(ico.irregular_vertices, 12u);
  EXPECT_EQ(ico.histogram.at(5), 12u);
  // A vertex no face uses is not counted.
  PolyMesh m = cube();
  m.positions.push_back(Vec3(5, 5, 5));
  EXPECT_EQ(valence_stats(m).interior_vertices, 8u);
}

TEST(ValenceStats, PinchedAndNonManifoldVerticesAreNotInterior) {
  // Two cubes sharing vertex 7 of the first as vertex 0 of the second: the
  // shared vertex has two fans of faces, so it is left out (as qmeval does).
  PolyMesh two = cube();
  const PolyMesh second = cube(7);
  for (std::size_t k = 1; k < second.positions.size(); ++k) two.positions.push_back(second.positions[k] + Vec3(1, 1, 1));
  for (std::size_t f = 0; f < second.num_faces(); ++f) two.add_face(second.face(f), second.face_size(f));
  const ValenceStats s = valence_stats(two);
  EXPECT_EQ(s.interior_vertices, 14u);
  EXPECT_EQ(s.irregular_vertices, 14u);
  // A third quad on one edge of a cube makes it non-manifold: both its ends
  // are left out, and the fin's own two corners lie on boundary edges.
  PolyMesh fin = cube();
  fin.positions.push_back(Vec3(2, 0, 0));
  fin.positions.push_back(Vec3(2, 1, 0));
  fin.add_face({1, 8, 9, 3});
  EXPECT_EQ(valence_stats(fin).interior_vertices, 6u);
}
