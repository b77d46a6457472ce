#include "hquad/postprocess/pair_odd_faces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "hquad/errors.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/postprocess/split_into_quads.h"
#include "hquad/postprocess/valence_stats.h"
#include "shapes.h"

using namespace hquad;

namespace {

// A quad-dominant mesh on the surface of `s`: its triangles merged in pairs
// across their longest side (a grid's diagonals), except every `keep`-th
// triangle met, which stays a triangle (so are those left without a partner).
struct OnSurface {
  TriMesh input;
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
};

OnSurface quad_dominant(const shapes::Shape& s, int keep) {
  OnSurface o;
  o.input = s.mesh();
  for (Index v = 0; v < o.input.num_vertices(); ++v) {
    o.points.push_back(SurfacePoint::at_vertex(v));
    o.mesh.positions.push_back(o.input.position(v) + o.input.origin());
  }
  std::map<std::pair<Index, Index>, Index> face_of_side;
  for (Index f = 0; f < o.input.num_faces(); ++f) {
    const Triangle& t = o.input.triangle(f);
    for (int i = 0; i < 3; ++i) face_of_side[{t[i], t[(i + 1) % 3]}] = f;
  }
  std::vector<char> used(o.input.num_faces(), 0);
  int met = 0;
  for (Index f = 0; f < o.input.num_faces(); ++f) {
    if (used[f]) continue;
    used[f] = 1;
    const Triangle& t = o.input.triangle(f);
    if (++met % keep == 0) {
      o.mesh.add_face({t[0], t[1], t[2]});
      continue;
    }
    int longest = 0;
    for (int i = 1; i < 3; ++i)
      if ((o.input.position(t[(i + 1) % 3]) - o.input.position(t[i])).norm() >
          (o.input.position(t[(longest + 1) % 3]) - o.input.position(t[longest])).norm())
        longest = i;
    const Index a = t[longest], b = t[(longest + 1) % 3], c = t[(longest + 2) % 3];
    const auto it = face_of_side.find({b, a});
    if (it == face_of_side.end() || used[it->second]) {
      o.mesh.add_face({t[0], t[1], t[2]});
      continue;
    }
    const Triangle& g = o.input.triangle(it->second);
    Index d = kInvalid;
    for (int i = 0; i < 3; ++i)
      if (g[i] != a && g[i] != b) d = g[i];
    used[it->second] = 1;
    o.mesh.add_face({a, d, b, c});
  }
  return o;
}

std::size_t triangles_of(const PolyMesh& m) {
  std::size_t n = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) n += m.face_size(f) == 3;
  return n;
}

void expect_all_quads_same_topology(const OnSurface& o, const PairOddFacesResult& r) {
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) ASSERT_EQ(r.mesh.face_size(f), 4u) << "face " << f;
  const MeshCheck before = check_mesh(o.mesh), after = check_mesh(r.mesh);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.closed(), before.closed());
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic());
  EXPECT_EQ(r.stats.unpaired, 0u);
  EXPECT_EQ(r.mesh.num_vertices(), pair_odd_faces_vertex_count(o.mesh));
  ASSERT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
  for (std::size_t v = 0; v < o.mesh.num_vertices(); ++v) EXPECT_EQ(r.mesh.positions[v], o.mesh.positions[v]);
  for (std::size_t v = o.mesh.num_vertices(); v < r.mesh.num_vertices(); ++v) {
    r.vertex_points[v].validate(o.input);
    const Vec3 p = r.mesh.positions[v] - o.input.origin();
    EXPECT_LT((r.vertex_points[v].position(o.input) - p).norm(), 1e-12);
    EXPECT_LT(closest_point(o.input, p).distance, 1e-9 * o.input.bbox_diagonal());
  }
}

}  // namespace

TEST(PairOddFaces, ClosedQuadDominantMeshesBecomeQuadsWithTheirTopology) {
  // The icosphere pairs badly into quads (a third of its faces are left
  // triangles): long strips, many crossings.
  for (const auto& [s, grid_like] : {std::make_pair(shapes::torus(40, 16), true),
                                     std::make_pair(shapes::slab_with_holes(2, 6), true),
                                     std::make_pair(shapes::icosphere(3), false)}) {
    const OnSurface o = quad_dominant(s, 9);
    ASSERT_GT(triangles_of(o.mesh), 10u);
    const PairOddFacesResult r = pair_odd_faces(o.input, o.mesh, o.points);
    expect_all_quads_same_topology(o, r);
    EXPECT_EQ(r.stats.triangles, triangles_of(o.mesh));
    EXPECT_GT(r.stats.strips, 0u);
    EXPECT_GT(r.stats.merged_ends, 0u);
    // At the mesh's own density: far fewer new vertices than the split of
    // every face (V + E + F, about four times as many).
    if (grid_like) {
      EXPECT_LT(double(r.mesh.num_vertices()), 1.5 * double(o.mesh.num_vertices()));
    }
    EXPECT_LT(r.mesh.num_vertices(), quads_only_vertex_count(o.mesh) / 2);
    // No merge takes an edge from an interior vertex of three: none is left
    // with two (a straight corner) or one (inside a face, which broke the
    // topology on fandisk).
    const ValenceStats vs = valence_stats(r.mesh);
    EXPECT_EQ(vs.histogram.count(1) + vs.histogram.count(2), 0u);
  }
}

TEST(PairOddFaces, StripsMayEndOnTheBoundary) {
  // An open cylinder: two boundary loops, which every strip may end on.
  const OnSurface o = quad_dominant(shapes::cylinder(32, 12), 7);
  ASSERT_GT(triangles_of(o.mesh), 5u);
  const PairOddFacesResult r = pair_odd_faces(o.input, o.mesh, o.points);
  expect_all_quads_same_topology(o, r);
  EXPECT_EQ(check_mesh(r.mesh).boundary_loops, 2u);
}

TEST(PairOddFaces, TwoTrianglesAcrossARowOfQuadsMergeIntoTheStrip) {
  // A row on a plane: triangle (0, 1, 2) | quads | triangle, all sides unit
  // long: the strip crosses three quads, both triangles merge into the quad
  // beyond, and only the two sides between the quads get a new vertex. No
  // quad turns against the plane and none has a straight corner.
  const TriMesh input = shapes::grid(10, 4, 6.0, 2.0).mesh();
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  auto add = [&](double x, double y) {
    const ClosestPoint cp = closest_point(input, Vec3(x, y, 0) - input.origin());
    points.push_back(SurfacePoint::in_face(cp.face, cp.barycentric));
    mesh.positions.push_back(points.back().position(input) + input.origin());
  };
  add(0.5, 1.0);  // 0: the left triangle's far corner
  for (int i = 0; i < 4; ++i) {
    add(1.0 + i, 0.5);  // 1 + 2 i: bottom
    add(1.0 + i, 1.5);  // 2 + 2 i: top
  }
  add(4.5, 1.0);  // 9: the right triangle's far corner
  mesh.add_face({0, 1, 2});
  for (Index i = 0; i < 3; ++i) mesh.add_face({1 + 2 * i, 3 + 2 * i, 4 + 2 * i, 2 + 2 * i});
  mesh.add_face({7, 9, 8});
  const PairOddFacesResult r = pair_odd_faces(input, mesh, points);
  ASSERT_EQ(r.stats.unpaired, 0u);
  EXPECT_EQ(r.stats.strips, 1u);
  EXPECT_EQ(r.stats.strip_quads, 3u);
  EXPECT_EQ(r.stats.merged_ends, 2u);
  EXPECT_EQ(r.stats.straight_corners, 0u);
  EXPECT_EQ(r.stats.edge_vertices, 2u);
  EXPECT_EQ(r.mesh.num_vertices(), 12u);
  ASSERT_EQ(r.mesh.num_faces(), 6u);
  const MeshCheck c = check_mesh(r.mesh);
  EXPECT_TRUE(c.manifold());
  EXPECT_EQ(c.euler_characteristic(), 1);
  // The new vertices are the midpoints of the two inner sides.
  EXPECT_LT((r.mesh.positions[10] - Vec3(2, 1, 0)).norm(), 1e-12);
  EXPECT_LT((r.mesh.positions[11] - Vec3(3, 1, 0)).norm(), 1e-12);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    ASSERT_EQ(r.mesh.face_size(f), 4u);
    const Index* v = r.mesh.face(f);
    for (int k = 0; k < 4; ++k) {
      const Vec3 &a = r.mesh.positions[v[(k + 3) % 4]], &b = r.mesh.positions[v[k]], &n = r.mesh.positions[v[(k + 1) % 4]];
      EXPECT_GT((b - a).cross(n - b).z(), 1e-6) << "face " << f << " corner " << k << " straight or turned";
    }
  }
}

TEST(PairOddFaces, RefusesFacesOtherThanQuadsAndTriangles) {
  const TriMesh input = shapes::grid(4, 4, 2.0, 2.0).mesh();
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  for (const Vec2& xy : {Vec2(0.2, 0.2), Vec2(1, 0.2), Vec2(1.8, 0.2), Vec2(1.8, 1.8), Vec2(0.2, 1.8)}) {
    const ClosestPoint cp = closest_point(input, Vec3(xy.x(), xy.y(), 0) - input.origin());
    points.push_back(SurfacePoint::in_face(cp.face, cp.barycentric));
    mesh.positions.push_back(points.back().position(input) + input.origin());
  }
  mesh.add_face({0, 1, 2, 3, 4});
  EXPECT_THROW(pair_odd_faces(input, mesh, points), InternalError);
  EXPECT_EQ(pair_odd_faces_vertex_count(mesh), 5u);  // not conforming yet: its own count
  points.pop_back();
  EXPECT_THROW(pair_odd_faces(input, mesh, points), InternalError);
}
