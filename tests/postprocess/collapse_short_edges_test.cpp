#include "hquad/postprocess/collapse_short_edges.h"

#include <gtest/gtest.h>

#include "hquad/postprocess/check_mesh.h"

using namespace hquad;

namespace {

// A 3x3 grid of unit quads (16 vertices, vertex (i, j) = 4 j + i), every
// vertex a made-up surface point.
PolyMesh quad_grid() {
  PolyMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.positions.push_back(Vec3(i, j, 0));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const Index a = Index(4 * j + i);
      m.add_face({a, a + 1, a + 5, a + 4});
    }
  return m;
}

std::vector<SurfacePoint> points_for(const PolyMesh& m) {
  std::vector<SurfacePoint> p;
  for (Index v = 0; v < m.num_vertices(); ++v) p.push_back(SurfacePoint::at_vertex(v));
  return p;
}

}  // namespace

TEST(CollapseShortEdges, TinyEdgeInsideQuadsIsCollapsed) {
  PolyMesh m = quad_grid();
  // Split the interior edge 5-6 by a vertex a rounding error from 5: the two
  // quads on it become pentagons with an invisible edge.
  m.positions.push_back(Vec3(1 + 1e-12, 1, 0));
  const Index x = 16;
  PolyMesh n;
  n.positions = m.positions;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    std::vector<Index> fv(m.face(f), m.face(f) + m.face_size(f));
    std::vector<Index> out;
    for (std::size_t i = 0; i < fv.size(); ++i) {
      out.push_back(fv[i]);
      const Index a = fv[i], b = fv[(i + 1) % fv.size()];
      if ((a == 5 && b == 6) || (a == 6 && b == 5)) out.push_back(x);
    }
    n.add_face(out);
  }
  auto pts = points_for(n);
  std::vector<char> flags(n.num_vertices(), 0);
  flags[x] = 1;
  const MeshCheck before = check_mesh(n);
  const CollapseStats st = collapse_short_edges(n, pts, flags, 1e-9);
  EXPECT_EQ(st.collapsed, 1u);
  const MeshCheck after = check_mesh(n);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic());
  EXPECT_EQ(n.num_vertices(), 16u);
  EXPECT_EQ(after.faces_by_size.size(), 5u);  // quads only again
  EXPECT_EQ(after.faces_by_size[4], 9u);
  ASSERT_EQ(pts.size(), n.num_vertices());
  ASSERT_EQ(flags.size(), n.num_vertices());
  EXPECT_EQ(std::count(flags.begin(), flags.end(), 1), 1);  // the survivor keeps the flag
}

TEST(CollapseShortEdges, TriangleOnTheEdgeDisappears) {
  // A fan of triangles around vertex 0 with one very short spoke 0-1: the
  // two triangles on it vanish, the rest stays manifold.
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1e-12, 0, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0), Vec3(1, -1, 0)};
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  m.add_face({0, 3, 4});
  m.add_face({0, 4, 5});
  m.add_face({0, 5, 1});
  auto pts = points_for(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const long chi = check_mesh(m).euler_characteristic();
  const CollapseStats st = collapse_short_edges(m, pts, flags, 1e-9);
  EXPECT_EQ(st.collapsed, 1u);
  EXPECT_EQ(m.num_faces(), 3u);  // the two triangles on the spoke go; 1 lay on the rim only through them
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.manifold());
  EXPECT_EQ(c.euler_characteristic(), chi);
}

TEST(CollapseShortEdges, FaceHoldingBothEndsApartIsNotCollapsed) {
  // Vertices 0 and 1 are a hair apart but not consecutive in the face
  // {0, 2, 1, 3}: collapsing would make a face that touches itself.
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1e-12, 0, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(0, -1, 0)};
  m.add_face({0, 2, 1, 3});
  m.add_face({0, 4, 2});
  auto pts = points_for(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const CollapseStats st = collapse_short_edges(m, pts, flags, 1e-9);
  EXPECT_EQ(st.collapsed, 0u);
  EXPECT_EQ(m.num_faces(), 2u);
}
