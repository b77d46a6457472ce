#include "hquad/postprocess/conforming.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hquad/errors.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/mesh/closest_point.h"
#include "shapes.h"

using namespace hquad;

namespace {

// A polygon mesh drawn on the plane z = 0 over a grid TriMesh covering
// [0, 4]^2 (normal +z): every vertex is a surface point of the grid.
struct Drawn {
  TriMesh input;
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  std::vector<char> straight;
};

Drawn draw(const std::vector<Vec2>& xy, const std::vector<std::vector<Index>>& faces,
           const std::vector<Index>& straight = {}) {
  Drawn d;
  d.input = shapes::grid(8, 8, 4.0, 4.0).mesh();
  for (const Vec2& p : xy) {
    const ClosestPoint cp = closest_point(d.input, Vec3(p.x(), p.y(), 0.0));
    d.points.push_back(SurfacePoint::in_face(cp.face, cp.barycentric));
    d.mesh.positions.push_back(d.points.back().position(d.input));
  }
  for (const auto& f : faces) d.mesh.add_face(f);
  d.straight.assign(xy.size(), 0);
  for (Index v : straight) d.straight[v] = 1;
  return d;
}

ConformResult conform(const Drawn& d, const ConformOptions& o = {}) {
  return make_conforming(d.input, d.mesh, d.points, d.straight, o);
}

// Merging and splitting only: these small patches have their T-junctions
// on the patch boundary, where strips would end.
ConformOptions no_strips() {
  ConformOptions o;
  o.strips = false;
  return o;
}

// Sine of the corner at v[i] about +z (the input normal), its angle in degrees.
double corner_sine(const PolyMesh& m, const Index* v, Index n, Index i) {
  const Vec3& p = m.positions[v[i]];
  const Vec3 e1 = m.positions[v[(i + 1) % n]] - p, e2 = m.positions[v[(i + n - 1) % n]] - p;
  return e1.cross(e2).z() / (e1.norm() * e2.norm());
}
double corner_degrees(const PolyMesh& m, const Index* v, Index n, Index i) {
  const Vec3& p = m.positions[v[i]];
  const Vec3 e1 = m.positions[v[(i + 1) % n]] - p, e2 = m.positions[v[(i + n - 1) % n]] - p;
  return std::acos(std::clamp(e1.dot(e2) / (e1.norm() * e2.norm()), -1.0, 1.0)) * 180.0 / M_PI;
}

double signed_area(const PolyMesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (Index i = 0; i < m.face_size(f); ++i)
      a += 0.5 * m.positions[m.face(f)[i]].cross(m.positions[m.face(f)[(i + 1) % m.face_size(f)]]).z();
  return a;
}

// What every result must be: triangles and quads only, each convex, not
// degenerate and counter-clockwise about +z; the same vertices, topology
// and covered area; no vertex in the interior of an edge it is not on, and
// no straight angle (T-junction) left at any corner.
void expect_conforming(const Drawn& d, const ConformResult& r) {
  const MeshCheck before = check_mesh(d.mesh), after = check_mesh(r.mesh);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.vertices, before.vertices + r.stats.added_vertices);
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic());
  EXPECT_EQ(after.component_euler, before.component_euler);
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.boundary_edges, before.boundary_edges + r.stats.boundary_strips);
  EXPECT_NEAR(signed_area(r.mesh), signed_area(d.mesh), 1e-12);
  EXPECT_EQ(r.stats.unsplit_polygons, 0u);
  EXPECT_EQ(r.stats.other_out, 0u);
  EXPECT_EQ(r.stats.inverted_out, 0u);
  EXPECT_EQ(r.stats.degenerate_out, 0u);
  // The old vertices stay; new ones lie on the surface (z = 0) at their points.
  ASSERT_EQ(r.mesh.positions.size(), d.mesh.positions.size() + r.stats.added_vertices);
  ASSERT_EQ(r.vertex_points.size(), r.mesh.positions.size());
  EXPECT_TRUE(std::equal(d.mesh.positions.begin(), d.mesh.positions.end(), r.mesh.positions.begin()));
  for (std::size_t v = d.mesh.positions.size(); v < r.mesh.positions.size(); ++v) {
    r.vertex_points[v].validate(d.input);
    EXPECT_LT((r.vertex_points[v].position(d.input) - r.mesh.positions[v]).norm(), 1e-12);
    EXPECT_NEAR(r.mesh.positions[v].z(), 0.0, 1e-12);
  }
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index n = r.mesh.face_size(f);
    const Index* v = r.mesh.face(f);
    ASSERT_TRUE(n == 3 || n == 4) << "face " << f << " has " << n << " sides";
    for (Index i = 0; i < n; ++i) {
      EXPECT_GT(corner_sine(r.mesh, v, n, i), 1e-3) << "face " << f << " corner " << i;
      EXPECT_LT(corner_degrees(r.mesh, v, n, i), 170.0) << "face " << f << " corner " << i;
    }
    // Geometric T-junction test: no vertex near the interior of an edge not incident to it.
    for (Index i = 0; i < n; ++i) {
      const Vec3 a = r.mesh.positions[v[i]], b = r.mesh.positions[v[(i + 1) % n]];
      for (Index w = 0; w < r.mesh.num_vertices(); ++w) {
        if (w == v[i] || w == v[(i + 1) % n]) continue;
        const Vec3 p = r.mesh.positions[w];
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        EXPECT_GT((a + t * (b - a) - p).norm(), 1e-9) << "vertex " << w << " on edge of face " << f;
      }
    }
  }
}

std::size_t count_size(const PolyMesh& m, Index n) {
  std::size_t k = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) k += m.face_size(f) == n;
  return k;
}

}  // namespace

TEST(Conforming, PentagonBesidePentagonBecomesThreeQuads) {
  // Two unit cells with a T-junction each: C1 on the top of the left cell,
  // C2 on the bottom of the right one. Alone each would need a triangle;
  // merged they are an octagon that splits into three quads.
  const std::vector<Vec2> xy = {{1, 1}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {1, 2}, {1.5, 2}, {2.5, 1}};
  //                              0 BL    1 BM    2 BR    3 TR    4 TM    5 TL    6 C1      7 C2
  const Drawn d = draw(xy, {{0, 1, 4, 6, 5}, {1, 7, 2, 3, 4}}, {6, 7});
  const ConformResult r = conform(d, no_strips());
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.merged_groups, 1u);
  EXPECT_EQ(r.stats.quads_out, 3u);
  EXPECT_EQ(r.stats.triangles_out, 0u);

  ConformOptions alone = no_strips();
  alone.pair_faces = false;
  const ConformResult s = conform(d, alone);
  expect_conforming(d, s);
  EXPECT_EQ(s.stats.quads_out, 2u);
  EXPECT_EQ(s.stats.triangles_out, 2u);
}

TEST(Conforming, LonePentagonIsCutFromItsStraightVertex) {
  // A square with a T-junction C in its top side: the only cuts that leave
  // no straight corner and no collinear triangle start at C.
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 2}, {1.5, 2}, {1, 2}}, {{0, 1, 2, 3, 4}}, {3});
  const ConformResult r = conform(d, no_strips());
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.quads_out, 1u);
  EXPECT_EQ(r.stats.triangles_out, 1u);
  std::size_t faces_at_c = 0;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f)
    for (Index i = 0; i < r.mesh.face_size(f); ++i) faces_at_c += r.mesh.face(f)[i] == 3;
  EXPECT_EQ(faces_at_c, 2u);
}

TEST(Conforming, HexagonBecomesTwoQuads) {
  const Drawn d = draw({{1, 1}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {1, 2}}, {{0, 1, 2, 3, 4, 5}}, {1, 4});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  ASSERT_EQ(r.stats.quads_out, 2u);
  EXPECT_EQ(r.stats.triangles_out, 0u);
  // The chord joins the two straight vertices (the only split into two rectangles).
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f)
    for (Index i = 0; i < 4; ++i) EXPECT_NEAR(corner_degrees(r.mesh, r.mesh.face(f), 4, i), 90.0, 1e-9);
}

TEST(Conforming, OctagonBecomesThreeQuads) {
  const Drawn d = draw({{0.5, 1}, {1.5, 1}, {2.5, 1}, {3.5, 1}, {3.5, 2}, {2.5, 2}, {1.5, 2}, {0.5, 2}},
                       {{0, 1, 2, 3, 4, 5, 6, 7}}, {1, 2, 5, 6});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.quads_out, 3u);
  EXPECT_EQ(r.stats.triangles_out, 0u);
  EXPECT_EQ(r.stats.split_polygons, 1u);
}

TEST(Conforming, ConcaveHexagonAvoidsTheInvertingDiagonal) {
  // An L: the corner (2, 2) is reflex. Cutting from (3, 1) to (2, 3), or
  // from (3, 2) to (1, 3), would give a concave quad or a triangle outside
  // the polygon (inverted); both quads must take the reflex corner.
  const Drawn d = draw({{1, 1}, {3, 1}, {3, 2}, {2, 2}, {2, 3}, {1, 3}}, {{0, 1, 2, 3, 4, 5}});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.quads_out, 2u);
  std::size_t at_reflex = 0;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f)
    for (Index i = 0; i < r.mesh.face_size(f); ++i) at_reflex += r.mesh.face(f)[i] == 3;
  EXPECT_EQ(at_reflex, 2u);
}

TEST(Conforming, StripCarriesTheTJunctionToItsPartner) {
  // A column of three unit cells: a T-junction on the bottom of the lowest
  // and on the top of the highest. The line between them crosses the middle
  // cell: two new vertices, six half cells.
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 2}, {1, 2}, {2, 3}, {1, 3}, {2, 4}, {1, 4}, {1.5, 1}, {1.5, 4}},
                       {{0, 8, 1, 2, 3}, {3, 2, 4, 5}, {5, 4, 6, 9, 7}}, {8, 9});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.strips, 1u);
  ASSERT_EQ(r.stats.added_vertices, 2u);
  EXPECT_LT((r.mesh.positions[10] - Vec3(1.5, 2, 0)).norm(), 1e-12);
  EXPECT_LT((r.mesh.positions[11] - Vec3(1.5, 3, 0)).norm(), 1e-12);
  EXPECT_EQ(r.stats.quads_out, 6u);
  EXPECT_EQ(r.stats.triangles_out, 0u);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f)
    for (Index i = 0; i < 4; ++i) EXPECT_NEAR(corner_degrees(r.mesh, r.mesh.face(f), 4, i), 90.0, 1e-9);

  ConformOptions o;
  o.max_strip_quads = 0;  // the middle cell is one too many
  EXPECT_EQ(conform(d, o).stats.strips, 0u);
}

TEST(Conforming, StripEndsOnTheBoundary) {
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 2}, {1.5, 2}, {1, 2}}, {{0, 1, 2, 3, 4}}, {3});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.strips, 1u);
  ASSERT_EQ(r.stats.added_vertices, 1u);
  EXPECT_LT((r.mesh.positions[5] - Vec3(1.5, 1, 0)).norm(), 1e-12);
  EXPECT_EQ(r.stats.quads_out, 2u);
  EXPECT_EQ(check_mesh(r.mesh).boundary_edges, 6u);
}

TEST(Conforming, ConcavePentagonNeverGetsAnInvertedTriangle) {
  // A square with its top-right side pushed in to the reflex corner 3. The
  // chord 2-4 would leave a perfect square and a triangle (2, 3, 4) that lies
  // outside the polygon, facing down; every quad with corner 3 is concave.
  // Only three triangles around the reflex corner are valid.
  const Drawn d = draw({{1, 1}, {3, 1}, {3, 3}, {2, 1.8}, {1, 3}}, {{0, 1, 2, 3, 4}});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.triangles_out, 3u);
  EXPECT_EQ(r.stats.quads_out, 0u);
}

TEST(Conforming, QuadWithStraightCornerBecomesTwoTriangles) {
  // A triangle with a T-junction on its base, stored as a quad.
  const Drawn d = draw({{1, 1}, {2, 1}, {3, 1}, {2, 2}}, {{0, 1, 2, 3}}, {1});
  const ConformResult r = conform(d);
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.triangles_out, 2u);
  EXPECT_EQ(r.stats.split_quads, 1u);
}

TEST(Conforming, PentagonAndTriangleBecomeTwoQuads) {
  // A pentagon (square with a T on its right side) beside a triangle on
  // that side: merged they are a parallelogram and a trapezoid.
  const Drawn d =
      draw({{1, 1}, {2, 1}, {2, 1.75}, {2, 2}, {1, 2}, {3, 1.75}}, {{0, 1, 2, 3, 4}, {1, 5, 2}}, {2});
  const ConformResult r = conform(d, no_strips());
  expect_conforming(d, r);
  EXPECT_EQ(r.stats.quads_out, 2u);
  EXPECT_EQ(r.stats.triangles_out, 0u);
}

TEST(Conforming, PentagonsAcrossAQuadAreJoinedThroughIt) {
  // Pentagon, quad, pentagon in a row, T-junctions on the outer sides.
  const std::vector<Vec2> xy = {{0.5, 1}, {1.5, 1}, {2.5, 1}, {3.5, 1}, {3.5, 2},
                                {2.5, 2}, {1.5, 2}, {0.5, 2}, {1, 2},   {3, 1}};
  const Drawn d = draw(xy, {{0, 1, 6, 8, 7}, {1, 2, 5, 6}, {2, 9, 3, 4, 5}}, {8, 9});
  ConformOptions o = no_strips();
  o.max_bridge_faces = 0;
  const ConformResult direct = conform(d, o);
  expect_conforming(d, direct);
  EXPECT_EQ(direct.stats.triangles_out, 2u);
  const ConformResult bridged = conform(d, no_strips());
  expect_conforming(d, bridged);
  EXPECT_EQ(bridged.stats.triangles_out, 0u);
  EXPECT_EQ(bridged.stats.quads_out, 4u);
  EXPECT_EQ(bridged.stats.merged_faces, 3u);
}

TEST(Conforming, RowsOfTJunctionsKeepTheirTopology) {
  // Bottom row: cells of width 0.5 whose top sides each hold a T-junction
  // (pentagons); top row: cells of width 0.25 (quads). Both with and
  // without merging, every check holds.
  std::vector<Vec2> xy;
  const int k = 6;                                                                  // pentagons
  for (int i = 0; i <= k; ++i) xy.push_back({0.5 + 0.5 * i, 1.0});                  // bottom: i
  for (int i = 0; i <= 2 * k; ++i) xy.push_back({0.5 + 0.25 * i, 1.6});             // middle: k+1+i
  for (int i = 0; i <= 2 * k; ++i) xy.push_back({0.5 + 0.25 * i, 2.0 + 0.02 * i});  // top (tilted)
  auto bottom = [](int i) { return Index(i); };
  auto middle = [&](int i) { return Index(k + 1 + i); };
  auto top = [&](int i) { return Index(k + 1 + 2 * k + 1 + i); };
  std::vector<std::vector<Index>> faces;
  std::vector<Index> straight;
  for (int i = 0; i < k; ++i) {
    faces.push_back({bottom(i), bottom(i + 1), middle(2 * i + 2), middle(2 * i + 1), middle(2 * i)});
    straight.push_back(middle(2 * i + 1));
  }
  for (int i = 0; i < 2 * k; ++i) faces.push_back({middle(i), middle(i + 1), top(i + 1), top(i)});
  const Drawn d = draw(xy, faces, straight);
  for (int mode = 0; mode < 3; ++mode) {
    SCOPED_TRACE(mode == 0 ? "strips and groups" : mode == 1 ? "groups" : "alone");
    ConformOptions o;
    o.strips = mode == 0;
    o.pair_faces = mode < 2;
    const ConformResult r = conform(d, o);
    expect_conforming(d, r);
    EXPECT_GE(r.stats.quad_fraction(), 0.6);
  }
}

TEST(Conforming, PolygonWithCoincidentCornersIsSplitAnywayOrKept) {
  // Corners 1 and 2 coincide: every split has a zero-length edge somewhere.
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 1}, {2, 2}, {1, 2}}, {{0, 1, 2, 3, 4}});
  const ConformResult r = conform(d);
  EXPECT_EQ(r.stats.forced_splits, 1u);
  EXPECT_EQ(r.stats.other_out, 0u);
  EXPECT_EQ(r.stats.degenerate_out, 1u);  // the defect is carried on, in one piece
  EXPECT_EQ(r.stats.quads_out, 1u);
  EXPECT_TRUE(check_mesh(r.mesh).manifold());
  ConformOptions keep;
  keep.keep_unsplittable = true;
  const ConformResult k = conform(d, keep);
  EXPECT_EQ(k.stats.unsplit_polygons, 1u);
  EXPECT_EQ(k.stats.other_out, 1u);
  EXPECT_EQ(k.mesh.face_vertices, d.mesh.face_vertices);
}

TEST(Conforming, ExistingEdgeIsNeverADiagonal) {
  // The chord 1-4 that would split the hexagon into two rectangles is
  // already an edge (of the triangle 1, 6, 4): using it again would give an
  // edge of three faces.
  const Drawn d =
      draw({{1, 1}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {1, 2}, {3.5, 0.5}}, {{0, 1, 2, 3, 4, 5}, {1, 6, 4}});
  const ConformResult r = conform(d);
  const MeshCheck c = check_mesh(r.mesh);
  EXPECT_EQ(c.nonmanifold_edges, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_EQ(c.repeated_vertex_faces, 0u);
  EXPECT_EQ(c.euler_characteristic(), check_mesh(d.mesh).euler_characteristic());
  EXPECT_EQ(r.stats.other_out, 0u);
  std::size_t uses = 0;  // faces with the side 1-4 or 4-1
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f)
    for (Index i = 0; i < r.mesh.face_size(f); ++i) {
      const Index a = r.mesh.face(f)[i], b = r.mesh.face(f)[(i + 1) % r.mesh.face_size(f)];
      uses += (a == 1 && b == 4) || (a == 4 && b == 1);
    }
  EXPECT_EQ(uses, 1u);
}

TEST(Conforming, ChecksItsArguments) {
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 2}, {1, 2}}, {{0, 1, 2, 3}});
  std::vector<SurfacePoint> short_points(d.points.begin(), d.points.end() - 1);
  EXPECT_THROW(make_conforming(d.input, d.mesh, short_points, d.straight), InputError);
  EXPECT_THROW(make_conforming(d.input, d.mesh, d.points, std::vector<char>(2, 0)), InputError);
  ConformOptions bad;
  bad.min_quad_sine = 1.5;
  EXPECT_THROW(make_conforming(d.input, d.mesh, d.points, d.straight, bad), OptionError);
  // No straight-vertex flags at all is fine.
  EXPECT_EQ(make_conforming(d.input, d.mesh, d.points, {}).stats.quads_out, 1u);
}

TEST(TriangulateFaces, QuadsAlongTheShorterDiagonal) {
  PolyMesh m;
  m.positions = {{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0.5, 0}};  // a flat rhombus: 1-3 is short
  m.add_face({0, 1, 2, 3});
  const PolyMesh t = triangulate_faces(m);
  ASSERT_EQ(t.num_faces(), 2u);
  for (std::size_t f = 0; f < 2; ++f) {
    const Index* v = t.face(f);
    EXPECT_TRUE(std::find(v, v + 3, 1u) != v + 3 && std::find(v, v + 3, 3u) != v + 3);
  }
}

TEST(TriangulateFaces, AllTrianglesSameTopology) {
  const Drawn d = draw({{1, 1}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {1, 2}, {1.5, 2}, {2.5, 1}, {3.5, 1.5}},
                       {{0, 1, 4, 6, 5}, {1, 7, 2, 3, 4}, {2, 8, 3}});
  const PolyMesh conf = conform(d).mesh;
  for (const PolyMesh* m : {&d.mesh, &conf}) {
    const PolyMesh t = triangulate_faces(*m);
    const MeshCheck a = check_mesh(*m), b = check_mesh(t);
    EXPECT_EQ(count_size(t, 3), t.num_faces());
    EXPECT_TRUE(b.manifold());
    EXPECT_EQ(b.euler_characteristic(), a.euler_characteristic());
    EXPECT_NEAR(signed_area(t), signed_area(*m), 1e-12);
  }
}

TEST(JoinTJunctions, PartnersAreJoinedAndTheRestIsKept) {
  // The column of StripCarriesTheTJunctionToItsPartner: the two stopped
  // lines are joined through the middle cell, six quads, and both line
  // ends become proper corners.
  const Drawn d = draw({{1, 1}, {2, 1}, {2, 2}, {1, 2}, {2, 3}, {1, 3}, {2, 4}, {1, 4}, {1.5, 1}, {1.5, 4}},
                       {{0, 8, 1, 2, 3}, {3, 2, 4, 5}, {5, 4, 6, 9, 7}}, {8, 9});
  std::vector<char> straight;
  const ConformResult r = join_t_junctions(d.input, d.mesh, d.points, d.straight, {}, &straight);
  EXPECT_EQ(r.stats.strips, 1u);
  EXPECT_EQ(r.stats.added_vertices, 2u);
  EXPECT_EQ(r.stats.quads_out, 6u);
  EXPECT_EQ(r.stats.triangles_out + r.stats.other_out, 0u);
  ASSERT_EQ(straight.size(), r.mesh.num_vertices());
  EXPECT_EQ(straight[8], 0) << "a joined line end is a proper corner";
  EXPECT_EQ(straight[9], 0);
  const MeshCheck chk = check_mesh(r.mesh);
  EXPECT_TRUE(chk.manifold());
  EXPECT_EQ(chk.euler_characteristic(), check_mesh(d.mesh).euler_characteristic());
  EXPECT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
}

TEST(JoinTJunctions, PentagonWithoutPartnerStaysAPentagon) {
  // Two cells side by side. The left one has a T-junction on its top side,
  // whose line runs down through it to the bottom boundary. The right one
  // has its T-junction on its right side (on the boundary); its line would
  // run left into the left cell, a pentagon not entered across from its own
  // T-junction. make_conforming would cut it; joining keeps it.
  const Drawn d = draw({{1, 1}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {1, 2}, {1.5, 2}, {3, 1.5}},
                       {{0, 1, 4, 6, 5}, {1, 2, 7, 3, 4}}, {6, 7});
  std::vector<char> straight;
  const ConformResult r = join_t_junctions(d.input, d.mesh, d.points, d.straight, {}, &straight);
  EXPECT_EQ(r.stats.strips, 1u);
  EXPECT_EQ(r.stats.triangles_out, 0u);
  EXPECT_EQ(r.stats.other_out, 1u) << "the unpaired pentagon is kept";
  EXPECT_EQ(straight[7], 1) << "its line end is still a straight vertex";
  EXPECT_TRUE(check_mesh(r.mesh).manifold());
}
