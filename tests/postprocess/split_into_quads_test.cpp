#include "hquad/postprocess/split_into_quads.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "hquad/errors.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/postprocess/valence_stats.h"
#include "shapes.h"

using namespace hquad;

namespace {

// The triangles of `s` as a polygon mesh whose vertices are the input's own
// vertices (model coordinates), with quads made of some triangle pairs so
// faces of several sizes are split.
struct OnSurface {
  TriMesh input;
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
};

OnSurface on_surface(const shapes::Shape& s) {
  OnSurface o;
  o.input = s.mesh();
  for (Index v = 0; v < o.input.num_vertices(); ++v) {
    o.points.push_back(SurfacePoint::at_vertex(v));
    o.mesh.positions.push_back(o.input.position(v) + o.input.origin());
  }
  for (Index f = 0; f < o.input.num_faces(); ++f) {
    const Triangle& t = o.input.triangle(f);
    o.mesh.add_face({t[0], t[1], t[2]});
  }
  return o;
}

std::size_t edges_of(const PolyMesh& m) { return check_mesh(m).edges; }

// Pairing triangles off: the split alone, V + E + F.
SplitIntoQuadsOptions no_pairs() {
  SplitIntoQuadsOptions o;
  o.pair_triangles = false;
  return o;
}

void expect_all_quads_same_topology(const OnSurface& o, const SplitIntoQuadsResult& r,
                                    const SplitIntoQuadsOptions& options = no_pairs()) {
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) ASSERT_EQ(r.mesh.face_size(f), 4u) << "face " << f;
  const MeshCheck before = check_mesh(o.mesh), after = check_mesh(r.mesh);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.closed(), before.closed());
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic());
  EXPECT_EQ(r.mesh.num_vertices(), quads_only_vertex_count(o.mesh, nullptr, options));
  if (!options.pair_triangles) {
    EXPECT_EQ(r.mesh.num_vertices(), o.mesh.num_vertices() + edges_of(o.mesh) + o.mesh.num_faces());
  }
  ASSERT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
  // The old vertices are unchanged and first; every new one lies on the
  // input surface where its surface point says.
  for (std::size_t v = 0; v < o.mesh.num_vertices(); ++v) EXPECT_EQ(r.mesh.positions[v], o.mesh.positions[v]);
  for (std::size_t v = o.mesh.num_vertices(); v < r.mesh.num_vertices(); ++v) {
    r.vertex_points[v].validate(o.input);
    const Vec3 p = r.mesh.positions[v] - o.input.origin();
    EXPECT_LT((r.vertex_points[v].position(o.input) - p).norm(), 1e-12);
    EXPECT_LT(closest_point(o.input, p).distance, 1e-9 * o.input.bbox_diagonal());
  }
}

}  // namespace

TEST(SplitIntoQuads, ClosedTriangleMeshBecomesQuadsWithItsTopology) {
  for (const shapes::Shape& s : {shapes::icosphere(2), shapes::torus(16, 8)}) {
    const OnSurface o = on_surface(s);
    const SplitIntoQuadsResult r = split_into_quads(o.input, o.mesh, o.points, nullptr, nullptr, no_pairs());
    expect_all_quads_same_topology(o, r);
    EXPECT_EQ(r.stats.faces_split, o.mesh.num_faces());
    EXPECT_EQ(r.stats.centre_vertices, o.mesh.num_faces());
    EXPECT_EQ(r.stats.edge_vertices, edges_of(o.mesh));
    EXPECT_EQ(r.stats.curve_vertices, 0u);
    // Midpoints have valence 4, triangle centres 3, old vertices keep theirs.
    const ValenceStats before = valence_stats(o.mesh), after = valence_stats(r.mesh);
    EXPECT_EQ(after.histogram.at(3), o.mesh.num_faces() + (before.histogram.count(3) ? before.histogram.at(3) : 0));
    EXPECT_EQ(after.irregular_vertices, before.irregular_vertices + o.mesh.num_faces());
  }
}

TEST(SplitIntoQuads, MixedPolygonsAndTheirCentres) {
  // A quad and a pentagon (with a straight corner) on a plane, sharing an edge.
  const TriMesh input = shapes::grid(8, 8, 4.0, 4.0).mesh();
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  for (const Vec2& xy : {Vec2(0.5, 0.5), Vec2(2, 0.5), Vec2(3.5, 0.5), Vec2(3.5, 2), Vec2(2, 2), Vec2(0.5, 2)}) {
    const ClosestPoint cp = closest_point(input, Vec3(xy.x(), xy.y(), 0) - input.origin());
    points.push_back(SurfacePoint::in_face(cp.face, cp.barycentric));
    mesh.positions.push_back(points.back().position(input) + input.origin());
  }
  mesh.add_face({0, 1, 4, 5});
  mesh.add_face({1, 2, 3, 4});
  const SplitIntoQuadsResult r = split_into_quads(input, mesh, points);
  ASSERT_EQ(r.mesh.num_faces(), 8u);
  EXPECT_EQ(r.mesh.num_vertices(), 6u + 7u + 2u);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) ASSERT_EQ(r.mesh.face_size(f), 4u);
  const MeshCheck c = check_mesh(r.mesh);
  EXPECT_TRUE(c.manifold());
  EXPECT_EQ(c.euler_characteristic(), 1);
  // Every boundary midpoint lies on the chord's midpoint (a plane), the
  // centre of the left quad at its middle.
  EXPECT_LT((r.mesh.positions[6] - Vec3(1.25, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((r.mesh.positions[13] - Vec3(1.25, 1.25, 0)).norm(), 1e-12);
  // Faces keep the input's turn: each new quad's normal is +z.
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index* v = r.mesh.face(f);
    const Vec3 n = (r.mesh.positions[v[2]] - r.mesh.positions[v[0]]).cross(r.mesh.positions[v[3]] - r.mesh.positions[v[1]]);
    EXPECT_GT(n.z(), 0) << "face " << f;
  }
}

TEST(SplitIntoQuads, BoundaryMidpointsStayOnTheBoundary) {
  // A grid's own triangles: the output's boundary edges are the input's, so
  // each boundary midpoint must be a point of an input boundary edge.
  const OnSurface o = on_surface(shapes::cylinder(12, 6));
  const SplitIntoQuadsResult r = split_into_quads(o.input, o.mesh, o.points, nullptr, nullptr, no_pairs());
  expect_all_quads_same_topology(o, r);
  const MeshCheck c = check_mesh(o.mesh);
  EXPECT_EQ(r.stats.curve_vertices, std::size_t(c.boundary_edges));
  std::size_t on_boundary = 0;
  for (const SurfacePoint& p : r.vertex_points)
    if (p.kind == SurfacePoint::Kind::Edge && o.input.twin(p.element) == kInvalid) ++on_boundary;
  EXPECT_EQ(on_boundary, std::size_t(c.boundary_edges));
}

TEST(SplitIntoQuads, MidpointsOfChainEdgesLieOnTheChain) {
  // A box's triangles: its 12 sharp edges are feature chains, and each input
  // edge along them gets its midpoint on the chain, marked as a chain vertex.
  const OnSurface o = on_surface(shapes::box(4));
  const FeatureSkeleton sk = detect_features(o.input);
  ASSERT_FALSE(sk.chains.empty());
  std::vector<char> marks(o.mesh.num_vertices(), 0);
  for (Index v = 0; v < o.input.num_vertices(); ++v)
    marks[v] = std::binary_search(sk.corners.begin(), sk.corners.end(), v) ? 2 : sk.vertex_chain[v] != kInvalid;
  const SplitIntoQuadsResult r = split_into_quads(o.input, o.mesh, o.points, &sk, &marks, no_pairs());
  expect_all_quads_same_topology(o, r);
  std::size_t chain_edges = 0;
  for (Index h = 0; h < sk.feature_halfedge.size(); ++h) chain_edges += sk.feature_halfedge[h] && o.input.canonical(h) == h;
  EXPECT_EQ(r.stats.curve_vertices, chain_edges);
  ASSERT_EQ(r.feature_vertices.size(), r.mesh.num_vertices());
  std::size_t marked = 0;
  for (std::size_t v = o.mesh.num_vertices(); v < r.mesh.num_vertices(); ++v) {
    if (!r.feature_vertices[v]) continue;
    ++marked;
    const SurfacePoint& p = r.vertex_points[v];
    ASSERT_EQ(p.kind, SurfacePoint::Kind::Edge);
    EXPECT_TRUE(sk.feature_halfedge[p.element]);
    EXPECT_NEAR(p.t, 0.5, 1e-9);
  }
  EXPECT_EQ(marked, chain_edges);
}

TEST(SplitIntoQuads, MismatchedPointsAreRefused) {
  const OnSurface o = on_surface(shapes::icosphere(1));
  std::vector<SurfacePoint> fewer(o.points.begin(), o.points.end() - 1);
  EXPECT_THROW(split_into_quads(o.input, o.mesh, fewer), InternalError);
}

TEST(SplitIntoQuads, CentreOfAConcaveFaceFoldsNoQuad) {
  // A pentagon with a reflex corner (from the eight_hole's net): the corners'
  // mean puts the centre where one quad folds over (its Newell normal turns
  // against the face's); another centre is found where none does.
  const TriMesh input = shapes::grid(8, 8, 4.0, 4.0).mesh();
  PolyMesh mesh;
  std::vector<SurfacePoint> points;
  for (const Vec2& xy : {Vec2(1.263, 1.733), Vec2(1.143, 1.061), Vec2(0.729, 1.031), Vec2(1.297, 0.924),
                         Vec2(1.404, 1.718)}) {
    const ClosestPoint cp = closest_point(input, Vec3(xy.x(), xy.y(), 0) - input.origin());
    points.push_back(SurfacePoint::in_face(cp.face, cp.barycentric));
    mesh.positions.push_back(points.back().position(input) + input.origin());
  }
  mesh.add_face({0, 1, 2, 3, 4});
  auto folded_quads = [](const PolyMesh& q) {
    std::size_t folded = 0;
    for (std::size_t f = 0; f < q.num_faces(); ++f) {
      Vec3 n = Vec3::Zero();
      for (int k = 0; k < 4; ++k) n += q.positions[q.face(f)[k]].cross(q.positions[q.face(f)[(k + 1) % 4]]);
      folded += n.z() <= 0;
    }
    return folded;
  };
  SplitIntoQuadsOptions at_mean;
  at_mean.min_centre_shape = -1;  // keep the corners' mean
  at_mean.avoid_turned_quads = false;
  const SplitIntoQuadsResult kept = split_into_quads(input, mesh, points, nullptr, nullptr, at_mean);
  EXPECT_EQ(kept.stats.centres_moved, 0u);
  EXPECT_EQ(folded_quads(kept.mesh), 1u);
  const SplitIntoQuadsResult r = split_into_quads(input, mesh, points);
  EXPECT_EQ(r.stats.centres_moved, 1u);
  EXPECT_EQ(folded_quads(r.mesh), 0u);
  EXPECT_TRUE(check_mesh(r.mesh).manifold());
}

TEST(SplitIntoQuads, TrianglePairsBecomeQuadsFirst) {
  // A torus's triangles pair into its grid's quads: every centre then has
  // valence 4, where the triangles' own split gives one valence-3 centre each.
  const OnSurface o = on_surface(shapes::torus(16, 8));
  const SplitIntoQuadsOptions pairs;
  const SplitIntoQuadsResult r = split_into_quads(o.input, o.mesh, o.points, nullptr, nullptr, pairs);
  expect_all_quads_same_topology(o, r, pairs);
  EXPECT_EQ(r.stats.triangle_pairs, o.mesh.num_faces() / 2);
  EXPECT_EQ(r.stats.faces_split, o.mesh.num_faces() / 2);
  const ValenceStats after = valence_stats(r.mesh), unpaired = valence_stats(
      split_into_quads(o.input, o.mesh, o.points, nullptr, nullptr, no_pairs()).mesh);
  EXPECT_LT(after.irregular_vertices, unpaired.irregular_vertices);
  // Never across an edge between two feature vertices: with every vertex
  // marked, nothing pairs.
  std::vector<char> marks(o.mesh.num_vertices(), 1);
  EXPECT_EQ(split_into_quads(o.input, o.mesh, o.points, nullptr, &marks, pairs).stats.triangle_pairs, 0u);
  EXPECT_EQ(quads_only_vertex_count(o.mesh, &marks, pairs), o.mesh.num_vertices() + edges_of(o.mesh) + o.mesh.num_faces());
}
