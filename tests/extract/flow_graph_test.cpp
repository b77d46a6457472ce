#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "hquad/extract/flow_graph.h"
#include "hquad/field/gradient.h"
#include "hquad/trace/gradient_flow.h"
#include "hquad/trace/isoline_flow.h"
#include "shapes.h"

using namespace hquad;

namespace {

constexpr double kPi = 3.14159265358979323846;

VertexData<double> height(const TriMesh& m) {
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = m.position(v).z();
  return u;
}

// A point inside the face of the unit uv sphere under (longitude, z), found
// as the face whose centroid is nearest; barycentric centre, so no tie with
// an edge or a vertex.
SurfacePoint face_point_near(const TriMesh& m, double longitude, double z) {
  const double r = std::sqrt(1 - z * z);
  const Vec3 p(r * std::cos(longitude), r * std::sin(longitude), z);
  Index best = kInvalid;
  double best_d = 1e300;
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const Vec3 c = (m.position(t[0]) + m.position(t[1]) + m.position(t[2])) / 3.0;
    if ((c - p).squaredNorm() < best_d) {
      best_d = (c - p).squaredNorm();
      best = f;
    }
  }
  return SurfacePoint::in_face(best, Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3));
}

// The gradient line along a meridian from z_low to z_high (the poles when
// beyond +-1), seeded half way, ordered by increasing u as the placement makes them; an
// end short of a pole stops as a proximity stop would.
FlowLine meridian(const TriMesh& m, const VertexData<double>& u, const GradientField& g, double longitude,
                  double z_low, double z_high) {
  const SurfacePoint seed = face_point_near(m, longitude, 0.5 * (std::max(z_low, -1.0) + std::min(z_high, 1.0)));
  const PointFilter below_high = [&](const Vec3& p, Index) { return p.z() < z_high; };
  const PointFilter above_low = [&](const Vec3& p, Index) { return p.z() > z_low; };
  const FlowLine up = trace_gradient(m, u, g.g1, seed, +1, {}, below_high);
  const FlowLine down = trace_gradient(m, u, g.g1, seed, -1, {}, above_low);
  FlowLine l;
  l.family = Family::Gradient;
  for (std::size_t i = down.points.size(); i-- > 1;) {
    l.points.push_back(down.points[i]);
    l.u.push_back(down.u[i]);
    l.faces.push_back(down.faces[i - 1]);
  }
  l.points.insert(l.points.end(), up.points.begin(), up.points.end());
  l.u.insert(l.u.end(), up.u.begin(), up.u.end());
  l.faces.insert(l.faces.end(), up.faces.begin(), up.faces.end());
  l.start_reason = down.end_reason;
  l.end_reason = up.end_reason;
  return l;
}

FlowLine ring(const TriMesh& m, const VertexData<double>& u, double z) {
  FlowLine l = trace_isoline(m, u, face_point_near(m, 0.3, z), z);
  l.family = Family::Isoline;
  return l;
}

// Uses per undirected output edge.
std::map<std::pair<Index, Index>, int> edge_uses(const PolyMesh& mesh) {
  std::map<std::pair<Index, Index>, int> uses;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    for (Index i = 0; i < n; ++i) {
      const Index a = mesh.face(f)[i], b = mesh.face(f)[(i + 1) % n];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  return uses;
}

}  // namespace

// The octopus at 1000 vertices, in every round: a closed isoline near a
// maximum is crossed by three lines when the graph is built, but one of them
// is a short piece stopped on both sides, so the clean-up removes it and
// leaves the ring with two nodes. Its two arcs join the same two nodes, and
// with the two lines that go on to the maximum they made two triangles on
// one pair of vertices: one output edge used by four faces (the net "does
// not cut the surface into disks", exit 4). The ring must go, as one crossed
// by fewer than three lines does at build time.
TEST(FlowGraph, ARingLeftWithTwoNodesByTheCleanUpIsDropped) {
  const TriMesh m = shapes::uv_sphere(40, 48).mesh();
  const VertexData<double> u = height(m);
  const GradientField g = compute_gradient(m, u);
  FlowNet net;
  // Two meridians from pole to pole, two from the south pole to a proximity
  // stop at z = 0.7, and one short piece across the ring at z = 0.8.
  net.gradient.push_back(meridian(m, u, g, 0.0, -2, 2));
  net.gradient.push_back(meridian(m, u, g, 0.5 * kPi, -2, 0.7));
  net.gradient.push_back(meridian(m, u, g, kPi, -2, 2));
  net.gradient.push_back(meridian(m, u, g, 1.5 * kPi, -2, 0.7));
  net.gradient.push_back(meridian(m, u, g, 0.25 * kPi, 0.75, 0.85));
  for (const FlowLine& l : net.gradient) ASSERT_GE(l.points.size(), 2u);
  ASSERT_EQ(net.gradient[0].end_reason, StopReason::ReachedExtremum);
  ASSERT_EQ(net.gradient[1].end_reason, StopReason::TooClose);
  ASSERT_EQ(net.gradient[4].start_reason, StopReason::TooClose);
  ASSERT_EQ(net.gradient[4].end_reason, StopReason::TooClose);
  for (double z : {-0.5, 0.0, 0.5, 0.8}) {
    net.isolines.push_back(ring(m, u, z));
    ASSERT_TRUE(net.isolines.back().closed);
  }
  CriticalSeeds crit;
  crit.minima = {0};
  crit.maxima = {m.num_vertices() - 1};
  const VertexData<double> h(m.num_vertices(), 0.3);
  // Off by default (the pipeline's first pass): the ring stays, and so does
  // the edge of four faces.
  const ExtractResult plain = extract_mesh(m, u, g.g2, net, crit, h);
  EXPECT_EQ(plain.stats.removed_rings, 0u);
  int overused = 0;
  for (const auto& [edge, n] : edge_uses(plain.mesh)) overused += n > 2;
  EXPECT_EQ(overused, 1);
  ExtractOptions eo;
  eo.drop_thin_rings = true;
  const ExtractResult ex = extract_mesh(m, u, g.g2, net, crit, h, eo);

  for (const auto& [edge, n] : edge_uses(ex.mesh))
    EXPECT_EQ(n, 2) << "output edge " << edge.first << "-" << edge.second << " used by " << n << " faces";
  EXPECT_EQ(long(ex.mesh.num_vertices()) - long(edge_uses(ex.mesh).size()) + long(ex.mesh.num_faces()), 2);
  EXPECT_EQ(ex.stats.removed_rings, 1u);
  // No output vertex is left on the ring: its nodes were crossings of lines
  // that now pass through them.
  for (const SurfacePoint& p : ex.vertex_points) EXPECT_GT(std::abs(p.interpolate(m, u) - 0.8), 1e-6);
}

// A ring every line still crosses stays: three edges and more bound proper
// polygons on both sides, and the rule must not thin a regular net.
TEST(FlowGraph, ARingCrossedByThreeLinesStays) {
  const TriMesh m = shapes::uv_sphere(40, 48).mesh();
  const VertexData<double> u = height(m);
  const GradientField g = compute_gradient(m, u);
  FlowNet net;
  for (int k = 0; k < 3; ++k) net.gradient.push_back(meridian(m, u, g, 2 * kPi * k / 3, -2, 2));
  for (double z : {-0.5, 0.0, 0.5, 0.8}) net.isolines.push_back(ring(m, u, z));
  CriticalSeeds crit;
  crit.minima = {0};
  crit.maxima = {m.num_vertices() - 1};
  const VertexData<double> h(m.num_vertices(), 0.3);
  ExtractOptions eo;
  eo.drop_thin_rings = true;
  const ExtractResult ex = extract_mesh(m, u, g.g2, net, crit, h, eo);
  for (const auto& [edge, n] : edge_uses(ex.mesh)) EXPECT_EQ(n, 2);
  EXPECT_EQ(ex.stats.removed_rings, 0u);
  // 3 lines x 4 rings crossings and the two poles.
  EXPECT_EQ(ex.mesh.num_vertices(), 14u);
}
