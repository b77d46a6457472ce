#include "hquad/mesh/features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "hquad/errors.h"
#include "shapes.h"

using namespace hquad;

namespace {

Index halfedge_between(const TriMesh& m, Index a, Index b) {
  Index found = kInvalid;
  m.for_each_outgoing(a, [&](Index h) {
    if (m.to(h) == b) found = h;
  });
  if (found == kInvalid)  // b -> a may be the only halfedge of a boundary edge
    m.for_each_outgoing(b, [&](Index h) {
      if (m.to(h) == a) found = h;
    });
  return found;
}

/// Number of kept interior feature edges plus boundary edges at each vertex.
std::vector<Index> kept_degree(const TriMesh& m, const FeatureSkeleton& s) {
  std::vector<Index> d(m.num_vertices(), 0);
  for (Index h = 0; h < m.num_halfedges(); ++h)
    if (m.is_boundary_halfedge(h) || (s.feature_halfedge[h] && h < m.twin(h))) {
      ++d[m.from(h)];
      ++d[m.to(h)];
    }
  return d;
}

/// The properties every skeleton must have, whatever the mesh.
void expect_consistent(const TriMesh& m, const FeatureSkeleton& s) {
  ASSERT_EQ(s.feature_halfedge.size(), m.num_halfedges());
  ASSERT_EQ(s.vertex_chain.size(), m.num_vertices());
  std::size_t feature_edges = 0;
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    if (m.is_boundary_halfedge(h)) {
      EXPECT_FALSE(s.feature_halfedge[h]) << "boundary halfedge " << h << " marked";
      continue;
    }
    EXPECT_EQ(s.feature_halfedge[h], s.feature_halfedge[m.twin(h)]);
    if (s.feature_halfedge[h] && h < m.twin(h)) ++feature_edges;
  }
  EXPECT_EQ(feature_edges, s.tagged_edges - s.dropped_edges);

  const std::vector<Index> degree = kept_degree(m, s);
  std::vector<int> uses(m.num_halfedges(), 0);
  std::size_t chain_edges = 0;
  std::set<Index> ends;
  for (std::size_t i = 0; i < s.chains.size(); ++i) {
    const FeatureChain& c = s.chains[i];
    ASSERT_GE(c.vertices.size(), c.closed ? 3u : 2u) << "chain " << i;
    const std::size_t n = c.vertices.size(), edges = c.closed ? n : n - 1;
    double length = 0;
    for (std::size_t k = 0; k < edges; ++k) {
      const Index a = c.vertices[k], b = c.vertices[(k + 1) % n];
      const Index h = halfedge_between(m, a, b);
      ASSERT_NE(h, kInvalid) << "chain " << i << " jumps from " << a << " to " << b;
      EXPECT_TRUE(s.feature_halfedge[h]) << "chain " << i << " uses an unmarked edge";
      ++uses[m.canonical(h)];
      length += (m.position(a) - m.position(b)).norm();
    }
    chain_edges += edges;
    EXPECT_NEAR(c.length, length, 1e-12 * (1 + length));
    // Inside a chain every vertex has exactly two feature edges.
    for (std::size_t k = c.closed ? 0 : 1; k < (c.closed ? n : n - 1); ++k)
      EXPECT_EQ(degree[c.vertices[k]], 2u) << "chain " << i << " passes a junction at " << c.vertices[k];
    if (!c.closed) {
      EXPECT_NE(degree[c.vertices.front()], 2u);
      EXPECT_NE(degree[c.vertices.back()], 2u);
      for (Index v : {c.vertices.front(), c.vertices.back()})
        if (degree[v] >= 3) ends.insert(v);
    }
    for (Index v : c.vertices) {
      ASSERT_NE(s.vertex_chain[v], kInvalid);
      const auto& w = s.chains[s.vertex_chain[v]].vertices;
      EXPECT_NE(std::find(w.begin(), w.end(), v), w.end());
    }
  }
  EXPECT_EQ(chain_edges, feature_edges) << "every kept edge is on exactly one chain";
  for (Index h = 0; h < m.num_halfedges(); ++h) EXPECT_LE(uses[h], 1);
  EXPECT_TRUE(std::is_sorted(s.corners.begin(), s.corners.end()));
  EXPECT_EQ(std::vector<Index>(ends.begin(), ends.end()), s.corners);
  std::size_t on_chain = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) on_chain += s.vertex_chain[v] != kInvalid;
  std::set<Index> chain_vertices;
  for (const FeatureChain& c : s.chains) chain_vertices.insert(c.vertices.begin(), c.vertices.end());
  EXPECT_EQ(on_chain, chain_vertices.size());
}

FeatureSkeleton detect(const TriMesh& m, double angle_deg, double min_length = 0.0) {
  FeatureOptions o;
  o.angle_deg = angle_deg;
  o.min_chain_length = min_length;
  FeatureSkeleton s = detect_features(m, o);
  expect_consistent(m, s);
  return s;
}

/// Number of coordinates of p at 0 or `size`: 3 at a cube corner, 2 on an edge.
int extremal_coordinates(const Vec3& p, double size) {
  int k = 0;
  for (int c = 0; c < 3; ++c) k += p[c] == 0.0 || p[c] == size;
  return k;
}

void expect_cube_skeleton(const TriMesh& m, const FeatureSkeleton& s, int n, double size) {
  ASSERT_EQ(s.chains.size(), 12u);
  ASSERT_EQ(s.corners.size(), 8u);
  EXPECT_EQ(s.tagged_edges, 12u * n);
  for (Index v : s.corners) EXPECT_EQ(extremal_coordinates(m.position(v), size), 3) << "corner " << v;
  std::vector<int> chains_at(m.num_vertices(), 0);
  for (const FeatureChain& c : s.chains) {
    EXPECT_FALSE(c.closed);
    ASSERT_EQ(c.vertices.size(), std::size_t(n) + 1);
    EXPECT_NEAR(c.length, size, 1e-12);
    EXPECT_TRUE(std::binary_search(s.corners.begin(), s.corners.end(), c.vertices.front()));
    EXPECT_TRUE(std::binary_search(s.corners.begin(), s.corners.end(), c.vertices.back()));
    ++chains_at[c.vertices.front()];
    ++chains_at[c.vertices.back()];
    for (std::size_t k = 1; k + 1 < c.vertices.size(); ++k)
      EXPECT_EQ(extremal_coordinates(m.position(c.vertices[k]), size), 2);
  }
  for (Index v : s.corners) EXPECT_EQ(chains_at[v], 3) << "corner " << v << " is not of degree 3";
  for (Index v = 0; v < m.num_vertices(); ++v)
    EXPECT_EQ(s.vertex_chain[v] != kInvalid, extremal_coordinates(m.position(v), size) >= 2) << v;
}

/// Threshold for shapes::ridge_sheet with slope tan(30 deg): between the valleys at a
/// junction (41.4 degrees) and the ridges (60). Free ends are put at vertices with i + j
/// even, where the cone ends the ridge cleanly (at odd ones it adds a 53-degree edge).
constexpr double kRidgeAngle = 47.0;

/// Vertex (i, j) of shapes::grid / shapes::ridge_sheet with nx cells along x.
Index grid_id(int nx, int i, int j) { return Index(j * (nx + 1) + i); }

std::vector<Index> sorted(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(Features, SubdividedCubeHasTwelveChainsBetweenEightCorners) {
  const int n = 6;
  const TriMesh m = shapes::box(n, 2.0).mesh();
  const FeatureSkeleton s = detect(m, 40.0);
  expect_cube_skeleton(m, s, n, 2.0);
  EXPECT_EQ(s.dropped_edges, 0u);
}

TEST(Features, NoisyCubeSidesKeepTheSameSkeleton) {
  const int n = 6;
  const shapes::Shape flat = shapes::box(n, 2.0), noisy = shapes::box(n, 2.0, 0.08, 7);
  // The noise must really bend the sides, or this test would prove nothing.
  double moved = 0;
  for (std::size_t v = 0; v < flat.positions.size(); ++v)
    moved = std::max(moved, (flat.positions[v] - noisy.positions[v]).norm());
  ASSERT_GT(moved, 0.01);
  const TriMesh m = noisy.mesh();
  EXPECT_GT(detect(m, 1.0).tagged_edges, 12u * n) << "at 1 degree the bumps are creases";
  for (double min_length : {0.0, 1.0, 100.0}) {
    // Corner-to-corner chains stay whatever min_chain_length says.
    SCOPED_TRACE(min_length);
    const FeatureSkeleton s = detect(m, 40.0, min_length);
    expect_cube_skeleton(m, s, n, 2.0);
    EXPECT_EQ(s.dropped_edges, 0u);
  }
}

TEST(Features, SmoothSurfacesHaveNone) {
  for (const shapes::Shape& shape :
       {shapes::uv_sphere(24, 32), shapes::icosphere(3), shapes::torus(40, 20)}) {
    const TriMesh m = shape.mesh();
    const FeatureSkeleton s = detect(m, 40.0);
    EXPECT_EQ(s.tagged_edges, 0u);
    EXPECT_TRUE(s.chains.empty());
    EXPECT_TRUE(s.corners.empty());
    EXPECT_EQ(std::count(s.feature_halfedge.begin(), s.feature_halfedge.end(), 1), 0);
  }
}

TEST(Features, CappedCylinderRimsAreTwoClosedLoops) {
  const int around = 32, along = 6;
  const TriMesh m = shapes::capped_cylinder(around, along, 4, 1.0, 2.0).mesh();
  const FeatureSkeleton s = detect(m, 40.0);
  ASSERT_EQ(s.chains.size(), 2u);
  EXPECT_TRUE(s.corners.empty());
  const double rim = around * 2.0 * std::sin(M_PI / around);
  for (int r = 0; r < 2; ++r) {
    const FeatureChain& c = s.chains[r];
    EXPECT_TRUE(c.closed);
    EXPECT_NEAR(c.length, rim, 1e-12);
    std::vector<Index> ring;
    for (int i = 0; i < around; ++i) ring.push_back(Index((r == 0 ? 0 : along) * around + i));
    EXPECT_EQ(sorted(c.vertices), ring);
    EXPECT_EQ(c.vertices.front(), ring.front()) << "a loop starts at its smallest vertex";
  }
  // Loops are closed chains: shorter than min_chain_length, they are noise.
  EXPECT_EQ(detect(m, 40.0, rim - 0.01).chains.size(), 2u);
  const FeatureSkeleton dropped = detect(m, 40.0, rim + 0.01);
  EXPECT_TRUE(dropped.chains.empty());
  EXPECT_EQ(dropped.dropped_edges, 2u * around);
}

TEST(Features, OpenCylinderWithOneSharpRing) {
  const int around = 24, along = 8, kink = 4;
  shapes::Shape shape = shapes::cylinder(around, along, 1.0, 2.0);
  // Above ring `kink` the surface flares out at 50 degrees: a crease along that ring only.
  const double dz = 2.0 / along;
  for (int k = kink + 1; k <= along; ++k)
    for (int i = 0; i < around; ++i) {
      Vec3& p = shape.positions[k * around + i];
      const double r = 1.0 + (k - kink) * dz * std::tan(50.0 * M_PI / 180.0);
      p.x() *= r;
      p.y() *= r;
    }
  const TriMesh m = shape.mesh();
  ASSERT_EQ(m.boundary_loops().size(), 2u);
  const FeatureSkeleton s = detect(m, 40.0);
  EXPECT_EQ(s.tagged_edges, Index(around));
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_TRUE(s.chains[0].closed);
  std::vector<Index> ring;
  for (int i = 0; i < around; ++i) ring.push_back(Index(kink * around + i));
  EXPECT_EQ(sorted(s.chains[0].vertices), ring);
  EXPECT_TRUE(s.corners.empty()) << "boundary vertices no chain reaches are not corners";
}

TEST(Features, CreaseMeetingTheBoundaryEndsAtCorners) {
  const int nx = 12, ny = 8;
  shapes::Shape shape = shapes::grid(nx, ny, nx, ny, false);
  // Fold along x = 6: two planes 70 degrees apart.
  for (Vec3& p : shape.positions) p.z() = std::tan(35.0 * M_PI / 180.0) * std::abs(p.x() - 6.0);
  const TriMesh m = shape.mesh();
  const FeatureSkeleton s = detect(m, 40.0, 100.0);  // corner to corner: kept however short
  ASSERT_EQ(s.chains.size(), 1u);
  const FeatureChain& c = s.chains[0];
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.vertices.size(), std::size_t(ny) + 1);
  EXPECT_NEAR(c.length, ny, 1e-12);
  EXPECT_EQ(s.corners, sorted({grid_id(nx, 6, 0), grid_id(nx, 6, ny)}));
  for (Index v : s.corners) EXPECT_TRUE(m.is_boundary_vertex(v));
}

TEST(Features, ShortIsolatedCreaseIsDropped) {
  const int nx = 22, ny = 20;
  // A ridge of 6 edges whose ends fade into cones: a dart-to-dart chain.
  // Ridge 60 degrees, foot of the tent at most 30: the threshold sees the ridge only.
  const TriMesh m =
      shapes::ridge_sheet(nx, ny, {{Vec2(8, 10), Vec2(14, 10)}}, std::tan(M_PI / 6), 3.0).mesh();
  const FeatureSkeleton all = detect(m, kRidgeAngle);
  ASSERT_EQ(all.chains.size(), 1u);
  EXPECT_FALSE(all.chains[0].closed);
  EXPECT_NEAR(all.chains[0].length, 6.0, 1e-12);
  std::vector<Index> ridge;
  for (int i = 8; i <= 14; ++i) ridge.push_back(grid_id(nx, i, 10));
  EXPECT_EQ(sorted(all.chains[0].vertices), ridge);
  EXPECT_TRUE(all.corners.empty()) << "both ends are darts";

  EXPECT_EQ(detect(m, kRidgeAngle, 5.9).chains.size(), 1u);
  EXPECT_EQ(detect(m, kRidgeAngle, 6.0).chains.size(), 1u) << "only strictly shorter chains are dropped";
  const FeatureSkeleton pruned = detect(m, kRidgeAngle, 6.1);
  EXPECT_TRUE(pruned.chains.empty());
  EXPECT_EQ(pruned.tagged_edges, 6u);
  EXPECT_EQ(pruned.dropped_edges, 6u);
  EXPECT_EQ(std::count(pruned.feature_halfedge.begin(), pruned.feature_halfedge.end(), 1), 0);
  for (Index c : pruned.vertex_chain) EXPECT_EQ(c, kInvalid);
}

TEST(Features, DroppedSpurJoinsTheTwoChainsAtItsCorner) {
  const int nx = 20, ny = 20;
  // A ridge across the sheet (boundary to boundary) with a 4-edge spur at (10, 8).
  const TriMesh m = shapes::ridge_sheet(nx, ny, {{Vec2(10, -5), Vec2(10, 25)}, {Vec2(10, 8), Vec2(14, 8)}},
                                        std::tan(M_PI / 6), 3.0)
                        .mesh();
  const Index bottom = grid_id(nx, 10, 0), top = grid_id(nx, 10, ny), junction = grid_id(nx, 10, 8);
  const FeatureSkeleton all = detect(m, kRidgeAngle);
  ASSERT_EQ(all.chains.size(), 3u);
  EXPECT_EQ(all.corners, sorted({bottom, top, junction}));

  for (double min_length : {5.0, 100.0}) {
    // The spur (dart to corner) goes; the junction is left with two chains, which become one,
    // and that one runs corner to corner, so it stays even when shorter than min_length.
    SCOPED_TRACE(min_length);
    const FeatureSkeleton s = detect(m, kRidgeAngle, min_length);
    ASSERT_EQ(s.chains.size(), 1u);
    EXPECT_EQ(s.dropped_edges, 4u);
    EXPECT_EQ(s.corners, sorted({bottom, top}));
    EXPECT_NEAR(s.chains[0].length, ny, 1e-12);
    EXPECT_EQ(sorted({s.chains[0].vertices.front(), s.chains[0].vertices.back()}), s.corners);
    EXPECT_EQ(s.vertex_chain[junction], 0u);
  }
}

TEST(Features, DroppingRepeatsUntilNoShortDartChainIsLeft) {
  const int nx = 28, ny = 30;
  // A ridge across the sheet at x = 20, a stem of 8 edges from it to (12, 14), and two
  // 4-edge spurs there. Spurs go first, both in the same round (dropping one first would
  // join the other to the stem); then (12, 14) is a dart and the stem is a dart chain.
  const TriMesh m =
      shapes::ridge_sheet(
          nx, ny, {{Vec2(20, -5), Vec2(20, 35)}, {Vec2(12, 14), Vec2(20, 14)}, {Vec2(12, 10), Vec2(12, 18)}},
          std::tan(M_PI / 6), 3.0)
          .mesh();
  const Index bottom = grid_id(nx, 20, 0), top = grid_id(nx, 20, ny), fork = grid_id(nx, 12, 14),
              junction = grid_id(nx, 20, 14);
  const FeatureSkeleton all = detect(m, kRidgeAngle);
  ASSERT_EQ(all.chains.size(), 5u);
  EXPECT_EQ(all.corners, sorted({bottom, top, fork, junction}));

  const FeatureSkeleton once = detect(m, kRidgeAngle, 5.0);  // the stem is long enough to stay
  EXPECT_EQ(once.chains.size(), 3u);
  EXPECT_EQ(once.dropped_edges, 8u);
  EXPECT_EQ(once.corners, sorted({bottom, top, junction}));
  EXPECT_NE(once.vertex_chain[fork], kInvalid) << "the fork is now the stem's dart end";

  const FeatureSkeleton twice = detect(m, kRidgeAngle, 9.0);
  ASSERT_EQ(twice.chains.size(), 1u);
  EXPECT_EQ(twice.dropped_edges, 16u);
  EXPECT_EQ(twice.corners, sorted({bottom, top}));
  EXPECT_EQ(twice.vertex_chain[fork], kInvalid);
}

TEST(Features, ChainBackToItsCornerClosesWhenTheSpurGoes) {
  const int nx = 24, ny = 20;
  // A square ridge loop (8 x 8) with a 4-edge spur at (14, 10) on its right side.
  const TriMesh m = shapes::ridge_sheet(nx, ny,
                                        {{Vec2(6, 6), Vec2(14, 6)},
                                         {Vec2(14, 6), Vec2(14, 14)},
                                         {Vec2(14, 14), Vec2(6, 14)},
                                         {Vec2(6, 14), Vec2(6, 6)},
                                         {Vec2(14, 10), Vec2(18, 10)}},
                                        std::tan(M_PI / 6), 3.0)
                        .mesh();
  const Index junction = grid_id(nx, 14, 10);
  const FeatureSkeleton all = detect(m, kRidgeAngle);
  ASSERT_EQ(all.chains.size(), 2u);
  EXPECT_EQ(all.corners, std::vector<Index>{junction});
  // The square is an open chain that leaves the junction and comes back: listed at both ends.
  const auto square = std::find_if(all.chains.begin(), all.chains.end(),
                                   [](const FeatureChain& c) { return c.vertices.size() > 10; });
  ASSERT_NE(square, all.chains.end());
  EXPECT_FALSE(square->closed);
  EXPECT_EQ(square->vertices.front(), junction);
  EXPECT_EQ(square->vertices.back(), junction);
  EXPECT_EQ(square->vertices.size(), 33u);
  EXPECT_NEAR(square->length, 32.0, 1e-12);

  // Without the spur the junction has degree 2: the square becomes a loop, kept when long enough.
  const FeatureSkeleton loop = detect(m, kRidgeAngle, 5.0);
  ASSERT_EQ(loop.chains.size(), 1u);
  EXPECT_TRUE(loop.chains[0].closed);
  EXPECT_EQ(loop.chains[0].vertices.size(), 32u);
  EXPECT_EQ(loop.chains[0].vertices.front(), grid_id(nx, 6, 6)) << "smallest vertex first";
  EXPECT_TRUE(loop.corners.empty());
  EXPECT_EQ(loop.dropped_edges, 4u);
  // ... and dropped in the next round when the loop itself is short.
  const FeatureSkeleton none = detect(m, kRidgeAngle, 40.0);
  EXPECT_TRUE(none.chains.empty());
  EXPECT_EQ(none.dropped_edges, 36u);
}

TEST(Features, ThresholdAroundTheCubeDihedral) {
  const TriMesh m = shapes::box(3).mesh();
  EXPECT_EQ(detect(m, 89.0).chains.size(), 12u);
  EXPECT_EQ(detect(m, 91.0).chains.size(), 0u);
  EXPECT_EQ(detect(m, 91.0).tagged_edges, 0u);
  EXPECT_EQ(detect(m, 0.0).tagged_edges, 36u) << "flat sides are exactly flat";
}

TEST(Features, ZeroAreaFacesMakeNoFeature) {
  // A flat fan around a zero-area face (0, 2, 1) whose vertices are collinear.
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, -1, 0}};
  const TriMesh m = TriMesh::build(p, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}, {0, 4, 2}});
  ASSERT_EQ(m.face_area(2), 0.0);
  for (double angle : {0.0, 40.0, 179.0}) {
    const FeatureSkeleton s = detect(m, angle);
    EXPECT_EQ(s.tagged_edges, 0u) << angle;
  }
}

TEST(Features, SkeletonIsDeterministic) {
  const TriMesh m = shapes::box(5, 1.0, 0.05, 3).mesh();
  const FeatureSkeleton a = detect(m, 40.0, 0.5), b = detect(m, 40.0, 0.5);
  ASSERT_EQ(a.chains.size(), b.chains.size());
  for (std::size_t i = 0; i < a.chains.size(); ++i) EXPECT_EQ(a.chains[i].vertices, b.chains[i].vertices);
  EXPECT_EQ(a.corners, b.corners);
  EXPECT_EQ(a.vertex_chain, b.vertex_chain);
}

TEST(Features, EmptyMesh) {
  const FeatureSkeleton s = detect_features(TriMesh::build({}, {}));
  EXPECT_TRUE(s.chains.empty());
  EXPECT_TRUE(s.feature_halfedge.empty());
}

TEST(Features, BadOptionsThrowOptionError) {
  const TriMesh m = shapes::box(2).mesh();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double angle : {-1.0, 180.0, 200.0, nan, inf}) {
    FeatureOptions o;
    o.angle_deg = angle;
    EXPECT_THROW(detect_features(m, o), OptionError) << angle;
  }
  for (double min_length : {-0.5, nan, inf}) {
    FeatureOptions o;
    o.min_chain_length = min_length;
    EXPECT_THROW(detect_features(m, o), OptionError) << min_length;
  }
  FeatureOptions ok;
  ok.angle_deg = 0.0;
  EXPECT_NO_THROW(detect_features(m, ok));
}
