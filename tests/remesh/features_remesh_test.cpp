// Sharp features through the whole pipeline (paper sections 5.4 and 6.1):
// feature corners become output vertices and every feature chain is followed
// by output edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hquad/errors.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/mesh/features.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

// Length of the part of segment [a, b] covered by output edges lying on it.
double covered_length(const PolyMesh& out, const Vec3& a, const Vec3& b, double tol) {
  const Vec3 d = b - a;
  const double len = d.norm();
  std::vector<std::pair<double, double>> spans;
  std::set<std::pair<Index, Index>> seen;
  auto param_on = [&](const Vec3& p, double* t) {
    *t = (p - a).dot(d) / (len * len);
    return (a + *t * d - p).norm() < tol && *t > -1e-9 && *t < 1 + 1e-9;
  };
  for (std::size_t f = 0; f < out.num_faces(); ++f) {
    const Index n = out.face_size(f);
    const Index* fv = out.face(f);
    for (Index i = 0; i < n; ++i) {
      const Index x = fv[i], y = fv[(i + 1) % n];
      if (!seen.insert({std::min(x, y), std::max(x, y)}).second) continue;
      double tx, ty;
      if (param_on(out.positions[x], &tx) && param_on(out.positions[y], &ty))
        spans.push_back({std::min(tx, ty), std::max(tx, ty)});
    }
  }
  std::sort(spans.begin(), spans.end());
  double covered = 0, reach = 0;
  for (auto [s, e] : spans) {
    s = std::max(s, reach);
    if (e > s) {
      covered += e - s;
      reach = e;
    }
  }
  return covered * len;
}

// Distance from p to the nearest output edge.
double distance_to_edges(const PolyMesh& out, const Vec3& p) {
  double best = 1e300;
  for (std::size_t f = 0; f < out.num_faces(); ++f) {
    const Index n = out.face_size(f);
    const Index* fv = out.face(f);
    for (Index i = 0; i < n; ++i) {
      const Vec3 a = out.positions[fv[i]], b = out.positions[fv[(i + 1) % n]];
      const double t = std::clamp((p - a).dot(b - a) / std::max(1e-300, (b - a).squaredNorm()), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  }
  return best;
}

}  // namespace

TEST(FeatureRemesh, NoisyCubeKeepsItsTwelveEdgesAndEightCorners) {
  // Bumpy sides (noise well under the feature angle), straight sharp edges.
  const auto s = shapes::box(16, 1.0, 0.06, 7);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  ASSERT_EQ(sk.chains.size(), 12u);
  ASSERT_EQ(sk.corners.size(), 8u);
  for (const VertexConstraints& c :
       {points({{sk.corners.front(), 0.0}, {sk.corners.back(), 1.0}}),
        points({{Index(s.positions.size() / 3), 0.0}, {Index(2 * s.positions.size() / 3), 1.0}})}) {
    RemeshOptions o;
    o.target_vertices = 600;
    const RemeshResult r = remesh(pm, c, o);
    expect_valid(pm, r);
    EXPECT_EQ(r.feature_chains, 12u);
    EXPECT_EQ(r.feature_corners, 8u);
    // Every corner is an output vertex.
    for (Index corner : sk.corners) {
      bool found = false;
      for (const SurfacePoint& p : r.vertex_points)
        found = found || (p.kind == SurfacePoint::Kind::Vertex && p.element == corner);
      EXPECT_TRUE(found) << "corner " << corner << " is not an output vertex";
    }
    // Every cube edge is covered end to end by output edges lying on it.
    const double tol = 1e-9;
    for (const FeatureChain& ch : sk.chains) {
      const Vec3 a = pm.mesh.position(ch.vertices.front()) + pm.mesh.origin();
      const Vec3 b = pm.mesh.position(ch.vertices.back()) + pm.mesh.origin();
      EXPECT_NEAR(covered_length(r.mesh, a, b, tol), (b - a).norm(), 1e-6) << "a cube edge is not kept";
    }
  }
}

TEST(FeatureRemesh, WithoutFeaturesTheCubeEdgesAreCut) {
  // The control: the same cube with features off does not keep its edges,
  // so the test above measures the feature handling and not luck.
  const auto s = shapes::box(16, 1.0, 0.06, 7);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  RemeshOptions o;
  o.target_vertices = 600;
  o.features = false;
  const RemeshResult r = remesh(pm, points({{Index(s.positions.size() / 3), 0.0}, {Index(2 * s.positions.size() / 3), 1.0}}), o);
  expect_valid(pm, r);
  double covered = 0, total = 0;
  for (const FeatureChain& ch : sk.chains) {
    const Vec3 a = pm.mesh.position(ch.vertices.front()) + pm.mesh.origin();
    const Vec3 b = pm.mesh.position(ch.vertices.back()) + pm.mesh.origin();
    covered += covered_length(r.mesh, a, b, 1e-9);
    total += (b - a).norm();
  }
  EXPECT_LT(covered, 0.5 * total);
}

TEST(FeatureRemesh, CappedCylinderRimsAreFollowed) {
  // Two closed feature loops; the field runs along the axis, so isolines
  // run next to the rims: the case where nodes must be merged into the chain.
  const auto s = shapes::capped_cylinder(48, 24, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  ASSERT_EQ(sk.chains.size(), 2u);
  Index bottom = 0, top = 0;
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) {
    if (pm.mesh.position(v).z() < pm.mesh.position(bottom).z()) bottom = v;
    if (pm.mesh.position(v).z() > pm.mesh.position(top).z()) top = v;
  }
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult r = remesh(pm, points({{bottom, 0.0}, {top, 1.0}}), o);
  expect_valid(pm, r);
  // Every rim vertex of the input is within a small chord distance of an output edge.
  const double diag = pm.mesh.bbox_diagonal();
  for (const FeatureChain& ch : sk.chains) {
    for (Index v : ch.vertices) {
      const double best = distance_to_edges(r.mesh, pm.mesh.position(v) + pm.mesh.origin());
      EXPECT_LT(best, 0.002 * diag) << "rim vertex " << v << " is off the output edges";
    }
  }
}

TEST(FeatureRemesh, RimsStayFollowedWhenChainNodesAreMerged) {
  // At these spacings nodes next to the deviation vertices of the rims are
  // closer than the merge distance: merging them must not leave a chord.
  const auto s = shapes::capped_cylinder(48, 24, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  Index bottom = 0, top = 0;
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) {
    if (pm.mesh.position(v).z() < pm.mesh.position(bottom).z()) bottom = v;
    if (pm.mesh.position(v).z() > pm.mesh.position(top).z()) top = v;
  }
  const double diag = pm.mesh.bbox_diagonal();
  for (double spacing : {0.19, 0.222738, 0.26}) {
    RemeshOptions o;
    o.spacing = spacing;
    const RemeshResult r = remesh(pm, points({{bottom, 0.0}, {top, 1.0}}), o);
    expect_valid(pm, r);
    double worst = 0;
    for (const FeatureChain& ch : sk.chains)
      for (Index v : ch.vertices)
        worst = std::max(worst, distance_to_edges(r.mesh, pm.mesh.position(v) + pm.mesh.origin()));
    EXPECT_LT(worst, 0.0015 * diag) << "spacing " << spacing;
  }
}

TEST(FeatureRemesh, CreaseEndingInsideTheSurface) {
  // A ridge with a free end (a dart): the chain dangles and must not break
  // the extraction.
  const auto s = shapes::ridge_sheet(40, 30, {{Vec2(8, 15), Vec2(30, 15)}}, 1.0, 3.0);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  ASSERT_FALSE(sk.chains.empty());
  RemeshOptions o;
  o.target_vertices = 700;
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}}), o);
  expect_valid(pm, r);
  EXPECT_GT(r.extraction.feature_nodes, 10u);
}

TEST(FeatureRemesh, FeatureAngleIsValidated) {
  const auto s = shapes::box(4);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.feature_angle_deg = 180;
  EXPECT_THROW(remesh(pm, points({{0, 0.0}, {5, 1.0}}), o), OptionError);
  o.feature_angle_deg = -1;
  EXPECT_THROW(remesh(pm, points({{0, 0.0}, {5, 1.0}}), o), OptionError);
}

TEST(FeatureRemesh, CornerCutsAlongCreasesAreMadeQuads) {
  // Poles at two opposite corners: the net crosses every cube edge at an
  // angle, so each crossed quad of the net is cut into a triangle and a
  // pentagon. Moving net vertices onto the chains must turn many of those
  // into quads, and the edges must still be followed end to end.
  const auto s = shapes::box(16, 1.0, 0.06, 7);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const FeatureSkeleton sk = detect_features(pm.mesh);
  const VertexConstraints c = points({{sk.corners.front(), 0.0}, {sk.corners.back(), 1.0}});
  auto quad_share = [](const RemeshResult& r) {
    std::size_t q = 0;
    for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) q += r.mesh.face_size(f) == 4;
    return double(q) / double(r.mesh.num_faces());
  };
  RemeshOptions o;
  o.target_vertices = 600;
  RemeshOptions off = o;
  off.simplify_chain_faces = false;
  const RemeshResult plain = remesh(pm, c, off);
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, plain);
  expect_valid(pm, r);
  EXPECT_EQ(plain.chain_simplify.snaps + plain.chain_simplify.slides, 0u);
  EXPECT_GT(r.chain_simplify.snaps, 0u);
  EXPECT_GT(quad_share(r), quad_share(plain) + 0.01);
  for (const FeatureChain& ch : sk.chains) {
    const Vec3 a = pm.mesh.position(ch.vertices.front()) + pm.mesh.origin();
    const Vec3 b = pm.mesh.position(ch.vertices.back()) + pm.mesh.origin();
    EXPECT_NEAR(covered_length(r.mesh, a, b, 1e-9), (b - a).norm(), 1e-6) << "a cube edge is not kept";
  }
}

namespace {

// A genus-1 voxel slab (3 x 3 x 1 with the middle voxel missing) squashed to a
// tenth of its thickness: every voxel edge is a sharp feature, and the bars
// around the hole are so thin that at 80 output vertices no net along the
// chains cuts the surface into disks.
shapes::Shape thin_slab() {
  shapes::Shape s = shapes::slab_with_holes(1, 8);
  for (Vec3& p : s.positions) p.z() *= 0.1;
  return s;
}

}  // namespace

// README: "If no valid net can be built along the chains (after six tries)
// the output is built without them, with a warning and features.dropped in
// the report." The warning is the CLI's (tests/remesh/cli_warnings_test.cpp).
TEST(FeaturesRemesh, FeaturesAreDroppedAfterSixFailedTries) {
  const PreparedMesh pm = prepare_mesh(thin_slab().poly());
  // Which retry succeeds depends on the target; at 40 and 60 vertices the
  // chains were dropped when written (2026-12), at 80 the sixth try passed.
  std::size_t dropped = 0;
  for (std::size_t target : {std::size_t(40), std::size_t(60)}) {
    SCOPED_TRACE(target);
    RemeshOptions o;
    o.target_vertices = target;
    const VertexConstraints c = cli_default_constraints(pm, target);
    const RemeshResult r = remesh(pm, c, o);
    EXPECT_GT(r.feature_chains, 0u);
    expect_valid(pm, r);
    if (!r.features_dropped) continue;
    ++dropped;
    EXPECT_GE(r.attempts, 7) << "six failed tries with the chains, then at least one without";
    // Control: without features nothing is dropped. (Its faces wrap over the
    // thin rims, 14% of the diagonal off the surface at 40 vertices, so only
    // its topology is checked.)
    RemeshOptions plain = o;
    plain.features = false;
    const RemeshResult p = remesh(pm, c, plain);
    EXPECT_FALSE(p.features_dropped);
    expect_manifold_and_consistent(p.mesh);
    expect_euler_per_component(pm, p.mesh);
  }
  EXPECT_GT(dropped, 0u) << "the thin slab should make the chains be dropped";
}
