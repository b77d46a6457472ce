#include "hquad/postprocess/simplify_chain_faces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "hquad/postprocess/check_mesh.h"
#include "shapes.h"

using namespace hquad;

namespace {

// A 2x2 grid of unit quads over [0,2]^2 cut by a straight crease
// y = x - 0.3 (nodes O, P, Q, R where it crosses the grid lines): each of
// the three cells it crosses loses a corner, a triangle and a pentagon
// apiece, as extraction leaves them when a chain crosses the net at an angle.
// The input surface is a fine flat grid on which every vertex used is an
// input vertex.
struct CutGrid {
  TriMesh input;
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  std::vector<char> straight;
  OutputFeatures features;
  FeatureSkeleton skeleton;  // the crease as an input chain
};

CutGrid cut_grid() {
  CutGrid g;
  const int n = 20;  // input spacing 0.1
  g.input = shapes::grid(n, n, 2.0, 2.0).mesh();
  auto id_at = [&](double x, double y) {
    const int i = int(std::lround(x * 10)), j = int(std::lround(y * 10));
    return Index(j * (n + 1) + i);
  };
  const std::vector<std::pair<double, double>> xy = {
      {0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2},  // v00 .. v22 (0..8)
      {0.3, 0}, {1, 0.7}, {1.3, 1}, {2, 1.7}};                               // O P Q R (9..12)
  for (const auto& [x, y] : xy) {
    g.mesh.positions.push_back(Vec3(x, y, 0) + g.input.origin());
    g.points.push_back(SurfacePoint::at_vertex(id_at(x, y)));
  }
  const Index v00 = 0, v10 = 1, v20 = 2, v01 = 3, v11 = 4, v21 = 5, v02 = 6, v12 = 7, v22 = 8;
  const Index O = 9, P = 10, Q = 11, R = 12;
  g.mesh.add_face({O, v10, P});
  g.mesh.add_face({v00, O, P, v11, v01});
  g.mesh.add_face({Q, v11, P});
  g.mesh.add_face({v10, v20, v21, Q, P});
  g.mesh.add_face({Q, v21, R});
  g.mesh.add_face({v11, Q, R, v22, v12});
  g.mesh.add_face({v01, v11, v12, v02});
  g.straight.assign(g.mesh.num_vertices(), 0);
  g.features.vertices.assign(g.mesh.num_vertices(), 0);
  for (Index v : {O, P, Q, R}) g.features.vertices[v] = 1;
  g.features.chain_edges = {{O, P}, {P, Q}, {Q, R}};
  tidy_features(g.features);
  FeatureChain crease;
  for (int k = 0; k <= 17; ++k) crease.vertices.push_back(id_at(0.3 + 0.1 * k, 0.1 * k));
  g.skeleton.chains.push_back(crease);
  return g;
}

std::map<Index, int> sizes(const PolyMesh& m) {
  std::map<Index, int> s;
  for (std::size_t f = 0; f < m.num_faces(); ++f) ++s[m.face_size(f)];
  return s;
}

}  // namespace

TEST(SimplifyChainFaces, CornerCutsBecomeQuadsAndTheCreaseStaysFollowed) {
  CutGrid g = cut_grid();
  ASSERT_TRUE(check_mesh(g.mesh).manifold());
  const long chi = check_mesh(g.mesh).euler_characteristic();
  const ChainSimplifyStats st = simplify_chain_faces(g.input, &g.skeleton, g.mesh, g.points, g.straight, g.features);
  const auto s = sizes(g.mesh);
  const int tris = s.count(3) ? s.at(3) : 0, quads = s.count(4) ? s.at(4) : 0;
  // Three triangles, three pentagons and a quad before.
  EXPECT_LT(tris, 3);
  EXPECT_GE(quads, 4);
  EXPECT_GT(st.quads_gained, 0);
  EXPECT_EQ(long(quads) - 1, st.quads_gained);
  const MeshCheck chk = check_mesh(g.mesh);
  EXPECT_TRUE(chk.manifold());
  EXPECT_EQ(chk.euler_characteristic(), chi);
  EXPECT_EQ(chk.boundary_loops, 1u);
  ASSERT_EQ(g.points.size(), g.mesh.num_vertices());
  ASSERT_EQ(g.features.vertices.size(), g.mesh.num_vertices());
  // Every vertex is still where its surface point is.
  for (Index v = 0; v < g.mesh.num_vertices(); ++v)
    EXPECT_LT((g.points[v].position(g.input) + g.input.origin() - g.mesh.positions[v]).norm(), 1e-12);
  // The chain edges still run from the crease's start to its end, on the crease.
  ASSERT_FALSE(g.features.chain_edges.empty());
  std::map<Index, int> degree;
  for (const auto& e : g.features.chain_edges) {
    ++degree[e[0]];
    ++degree[e[1]];
    for (Index v : e) {
      const Vec3 p = g.mesh.positions[v] - g.input.origin();
      EXPECT_NEAR(p.y(), p.x() - 0.3, 1e-9) << "a chain vertex left the crease";
      EXPECT_EQ(g.features.vertices[v], 1);
    }
  }
  int ends = 0;
  for (const auto& [v, d] : degree) {
    EXPECT_LE(d, 2);
    ends += d == 1;
  }
  EXPECT_EQ(ends, 2);
  EXPECT_EQ(degree.size(), g.features.chain_edges.size() + 1);  // one path
  // Each chain edge is an edge of the mesh.
  for (const auto& e : g.features.chain_edges) {
    bool found = false;
    for (std::size_t f = 0; f < g.mesh.num_faces() && !found; ++f) {
      const Index k = g.mesh.face_size(f);
      for (Index i = 0; i < k; ++i) {
        const Index a = g.mesh.face(f)[i], b = g.mesh.face(f)[(i + 1) % k];
        found = found || (std::min(a, b) == e[0] && std::max(a, b) == e[1]);
      }
    }
    EXPECT_TRUE(found);
  }
}

TEST(SimplifyChainFaces, NothingMovesWhenMovesAreForbidden) {
  CutGrid g = cut_grid();
  ChainSimplifyOptions o;
  o.max_move = 0;
  const PolyMesh before = g.mesh;
  const ChainSimplifyStats st = simplify_chain_faces(g.input, &g.skeleton, g.mesh, g.points, g.straight, g.features, o);
  EXPECT_EQ(st.snaps + st.slides, 0u);
  EXPECT_EQ(g.mesh.face_vertices, before.face_vertices);
}

TEST(SimplifyChainFaces, ACornerNeverMoves) {
  CutGrid g = cut_grid();
  // Make every chain node a corner: no slide along the chain is allowed, and
  // the only moves left bring net vertices onto the chain.
  for (char& f : g.features.vertices)
    if (f) f = 2;
  const std::vector<Vec3> corners = {g.mesh.positions[9], g.mesh.positions[10], g.mesh.positions[11],
                                     g.mesh.positions[12]};
  const ChainSimplifyStats st = simplify_chain_faces(g.input, &g.skeleton, g.mesh, g.points, g.straight, g.features);
  EXPECT_EQ(st.slides, 0u);
  for (const Vec3& c : corners) {
    bool kept = false;
    for (const Vec3& p : g.mesh.positions) kept = kept || (p - c).norm() < 1e-12;
    EXPECT_TRUE(kept);
  }
  EXPECT_TRUE(check_mesh(g.mesh).manifold());
}

TEST(SimplifyChainFaces, WithoutChainsNothingHappens) {
  CutGrid g = cut_grid();
  g.features = OutputFeatures{};
  const PolyMesh before = g.mesh;
  const ChainSimplifyStats st = simplify_chain_faces(g.input, &g.skeleton, g.mesh, g.points, g.straight, g.features);
  EXPECT_EQ(st.snaps + st.slides, 0u);
  EXPECT_EQ(g.mesh.face_vertices, before.face_vertices);
}

// A 2x2 grid of unit quads whose bottom boundary has an extra node at
// (0.5, y) on its first edge, as the extraction leaves where it followed a
// boundary: that quad is a pentagon. The boundary is not listed among the
// chain edges (the extraction lists chains only), yet its nodes slide along
// it like along a chain.
struct BoundaryCase {
  TriMesh input = shapes::grid(20, 20, 2.0, 2.0).mesh();
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  std::vector<char> straight;
  OutputFeatures features;
};

BoundaryCase boundary_case(double y) {
  BoundaryCase c;
  auto add = [&](double px, double py) {
    c.mesh.positions.push_back(Vec3(px, py, 0) + c.input.origin());
    c.points.push_back(SurfacePoint::at_vertex(Index(std::lround(py * 10) * 21 + std::lround(px * 10))));
  };
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) add(i, j);
  add(0.5, y);  // 9
  c.mesh.add_face({0, 9, 1, 4, 3});
  c.mesh.add_face({1, 2, 5, 4});
  c.mesh.add_face({3, 4, 7, 6});
  c.mesh.add_face({4, 5, 8, 7});
  c.straight.assign(c.mesh.num_vertices(), 0);
  c.features.vertices.assign(c.mesh.num_vertices(), 0);
  for (Index v : {0u, 1u, 2u, 9u, 4u}) c.features.vertices[v] = 1;
  c.features.chain_edges = {{1, 4}};
  return c;
}

TEST(SimplifyChainFaces, StraightBoundaryPointIsDropped) {
  BoundaryCase c = boundary_case(0.0);
  PolyMesh& m = c.mesh;
  const ChainSimplifyStats st = simplify_chain_faces(c.input, nullptr, m, c.points, c.straight, c.features);
  EXPECT_EQ(st.slides, 1u);
  EXPECT_EQ(m.num_faces(), 4u);
  for (std::size_t k = 0; k < m.num_faces(); ++k) EXPECT_EQ(m.face_size(k), 4u);
  EXPECT_EQ(m.num_vertices(), 9u);
  const MeshCheck chk = check_mesh(m);
  EXPECT_TRUE(chk.manifold());
  EXPECT_EQ(chk.boundary_loops, 1u);
  EXPECT_EQ(chk.euler_characteristic(), 1);
}

TEST(SimplifyChainFaces, BentBoundaryPointIsKept) {
  // The extra node 0.1 off the bottom line (3.5% of the diagonal, far over
  // the allowed deviation): it stays.
  BoundaryCase c = boundary_case(0.1);
  const ChainSimplifyStats st = simplify_chain_faces(c.input, nullptr, c.mesh, c.points, c.straight, c.features);
  EXPECT_EQ(st.slides, 0u);
  EXPECT_EQ(c.mesh.num_vertices(), 10u);
}
