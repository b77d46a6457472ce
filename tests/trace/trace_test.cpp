#include <gtest/gtest.h>

#include <cmath>

#include "hquad/trace/gradient_flow.h"
#include "hquad/trace/isoline_flow.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Per-face gradient of a piecewise-linear field (test-local, independent of the field module).
FaceData<Vec3> face_gradient(const TriMesh& m, const VertexData<double>& u) {
  FaceData<Vec3> g(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const Vec3 n2 = m.face_vector_area(f);
    Vec3 s = Vec3::Zero();
    for (int i = 0; i < 3; ++i) s += u[t[i]] * n2.cross(m.position(t[(i + 2) % 3]) - m.position(t[(i + 1) % 3]));
    g[f] = s / n2.squaredNorm();
  }
  return g;
}

VertexData<double> coordinate(const TriMesh& m, int axis) {
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = m.position(v)[axis];
  return u;
}

void expect_consistent(const TriMesh& m, const FlowLine& l, const VertexData<double>& u) {
  ASSERT_EQ(l.points.size(), l.faces.size() + 1);
  ASSERT_EQ(l.points.size(), l.u.size());
  for (std::size_t i = 0; i < l.points.size(); ++i) {
    l.points[i].validate(m);
    EXPECT_NEAR(l.points[i].interpolate(m, u), l.u[i], 1e-9);
  }
  // Every segment lies in its face: both ends have valid barycentrics there.
  for (std::size_t i = 0; i < l.faces.size(); ++i) {
    for (const SurfacePoint* p : {&l.points[i], &l.points[i + 1]}) {
      const Vec3 b = p->bary_in(m, l.faces[i]);
      EXPECT_NEAR(b.sum(), 1.0, 1e-9) << "segment " << i << " not in its face";
    }
  }
}

}  // namespace

TEST(GradientFlow, SphereMeridianReachesThePole) {
  const TriMesh m = shapes::uv_sphere(24, 32).mesh();
  const auto u = coordinate(m, 2);
  const auto g = face_gradient(m, u);
  // Start inside a face near the equator.
  const Index f = 32 * 2 * 10 + 5;
  const SurfacePoint s = SurfacePoint::in_face(f, Vec3(0.2, 0.3, 0.5));
  GradientTraceStats stats;
  const FlowLine up = trace_gradient(m, u, g, s, +1, {}, nullptr, &stats);
  expect_consistent(m, up, u);
  EXPECT_EQ(up.end_reason, StopReason::ReachedExtremum);
  ASSERT_EQ(up.points.back().kind, SurfacePoint::Kind::Vertex);
  EXPECT_EQ(up.points.back().element, m.num_vertices() - 1);
  for (std::size_t i = 1; i < up.u.size(); ++i) EXPECT_GT(up.u[i], up.u[i - 1]);
  const FlowLine down = trace_gradient(m, u, g, s, -1);
  expect_consistent(m, down, u);
  EXPECT_EQ(down.points.back().element, 0u);
  EXPECT_GT(stats.face_steps, 10u);
}

TEST(GradientFlow, VertexRuleAndEdgeSlide) {
  // A ridge along y = 0.5, which runs along grid edges: lines ascending towards
  // it converge on the ridge and must follow its edges towards larger x.
  const TriMesh m = shapes::grid(10, 10).mesh();
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3& p = m.position(v);
    u[v] = p.x() - 3.0 * std::abs(p.y() - 0.5);
  }
  const auto g = face_gradient(m, u);
  GradientTraceStats stats;
  const FlowLine l = trace_gradient(m, u, g, SurfacePoint::at_vertex(11 * 2 + 1), +1, {}, nullptr, &stats);
  expect_consistent(m, l, u);
  EXPECT_GT(stats.edge_slides, 0u);
  EXPECT_GT(stats.vertex_passes, 0u);
  const Vec3 end = l.points.back().position(m) + m.origin();
  EXPECT_NEAR(end.x(), 1.0, 1e-12);
  EXPECT_NEAR(end.y(), 0.5, 1e-12);
  for (std::size_t i = 1; i < l.u.size(); ++i) EXPECT_GT(l.u[i], l.u[i - 1]);
}

TEST(GradientFlow, StopsAtBoundaryFilterAndLength) {
  const TriMesh m = shapes::grid(12, 12).mesh();
  const auto u = coordinate(m, 0);
  const auto g = face_gradient(m, u);
  const SurfacePoint s = SurfacePoint::in_face(7, Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3));
  const FlowLine b = trace_gradient(m, u, g, s, +1);
  EXPECT_TRUE(b.end_reason == StopReason::HitBoundary || b.end_reason == StopReason::ReachedExtremum);
  EXPECT_NEAR(b.points.back().position(m).x() + m.origin().x(), 1.0, 1e-12);
  const double x0 = -m.origin().x();
  const FlowLine f = trace_gradient(m, u, g, s, +1, {}, [&](const Vec3& p, Index) { return p.x() < x0 + 0.5; });
  EXPECT_EQ(f.end_reason, StopReason::TooClose);
  EXPECT_LT(f.points.back().position(m).x(), x0 + 0.5);
  TraceOptions o;
  o.max_length = 0.3;
  const FlowLine w = trace_gradient(m, u, g, s, +1, o);
  EXPECT_EQ(w.end_reason, StopReason::MaxLength);
  EXPECT_NEAR(w.length(m), 0.3, 1e-12);
  expect_consistent(m, w, u);
}

TEST(IsolineFlow, ClosesExactlyOnASphere) {
  const TriMesh m = shapes::uv_sphere(20, 28).mesh();
  const auto u = coordinate(m, 2);
  Index start = kInvalid;
  for (Index h = 0; h < m.num_halfedges() && start == kInvalid; ++h)
    if (level_crosses(u[m.from(h)], u[m.to(h)], 0.3)) start = h;
  const FlowLine l = trace_isoline(m, u, SurfacePoint::in_face(TriMesh::face_of(start), Vec3(0.3, 0.3, 0.4)), 0.3);
  EXPECT_TRUE(l.closed);
  EXPECT_EQ(l.end_reason, StopReason::Closed);
  expect_consistent(m, l, u);
  for (const SurfacePoint& p : l.points) EXPECT_NEAR(p.interpolate(m, u), 0.3, 1e-12);
  EXPECT_EQ(l.points.front().element, l.points.back().element);
  EXPECT_EQ(l.points.front().t, l.points.back().t);
  // Crossing every meridian edge ring once: the length approaches 2 pi r.
  EXPECT_NEAR(l.length(m), 2 * M_PI * std::sqrt(1 - 0.09), 0.05);
}

TEST(IsolineFlow, LevelAtAVertexValueNeverTouchesTheVertex) {
  const TriMesh m = shapes::uv_sphere(20, 28).mesh();
  const auto u = coordinate(m, 2);
  const double level = u[5 * 28 + 3];  // exactly a ring of vertex values
  const FlowLine l = trace_isoline(m, u, SurfacePoint::at_vertex(5 * 28 + 3), level);
  EXPECT_TRUE(l.closed);
  for (const SurfacePoint& p : l.points) {
    EXPECT_EQ(p.kind, SurfacePoint::Kind::Edge);
    EXPECT_GT(p.t, 0.0);
    EXPECT_LT(p.t, 1.0);
  }
}

TEST(IsolineFlow, OpenSurfaceEndsAtBoundaries) {
  const TriMesh m = shapes::grid(9, 7).mesh();
  const auto u = coordinate(m, 0);
  Index start = kInvalid;
  for (Index h = 0; h < m.num_halfedges() && start == kInvalid; ++h)
    if (level_crosses(u[m.from(h)], u[m.to(h)], 0.37) && m.position(m.from(h)).y() > 0.5) start = h;
  const FlowLine l = trace_isoline(m, u, SurfacePoint::on_edge(m, start, 0.5), 0.37);
  EXPECT_FALSE(l.closed);
  EXPECT_EQ(l.start_reason, StopReason::HitBoundary);
  EXPECT_EQ(l.end_reason, StopReason::HitBoundary);
  EXPECT_NEAR(l.length(m), 1.0, 1e-9);
  expect_consistent(m, l, u);
}
