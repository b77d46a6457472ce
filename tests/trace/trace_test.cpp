#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/task_arena.h>

#include "hquad/trace/gradient_flow.h"
#include "hquad/trace/isoline_flow.h"
#include "hquad/trace/proximity_grid.h"
#include "hquad/trace/seeding.h"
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

// A sector of a boundary vertex whose only way up is an interior edge the
// flow crosses (u = y climbs straight across v-B from face vAB into vBC):
// near a hole's stagnation point such a separatrix slid along the edge
// into the net while its neighbours crossed that edge on their way to the
// rim, and the net's lines crossed without a node (nefertiti with 38 holes
// cut: a non-manifold rim in every round). It is no line now; the whole fan
// still leaves through the corner that holds the gradient.
TEST(GradientFlow, NoLineAlongAnEdgeTheFlowCrossesAtABoundaryVertex) {
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(1, 2, 0), Vec3(-1, 1, 0)};
  const TriMesh m = TriMesh::build(p, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}});
  const VertexData<double> u = coordinate(m, 1);
  const auto g = face_gradient(m, u);
  ASSERT_TRUE(m.is_boundary_vertex(0) && m.is_boundary_vertex(2));
  Index vb = kInvalid;
  m.for_each_outgoing(0, [&](Index h) {
    if (m.to(h) == 2) vb = h;
  });
  ASSERT_NE(vb, kInvalid);
  ASSERT_NE(m.twin(vb), kInvalid) << "v-B is an interior edge";
  const FlowLine sector = trace_gradient(m, u, g, SurfacePoint::at_vertex(0), +1, {}, nullptr, nullptr, {vb, vb});
  EXPECT_EQ(sector.points.size(), 1u) << "no line runs along v-B";
  const FlowLine fan = trace_gradient(m, u, g, SurfacePoint::at_vertex(0), +1);
  expect_consistent(m, fan, u);
  ASSERT_GE(fan.points.size(), 2u);
  EXPECT_EQ(fan.faces[0], 2u) << "through the corner of face v-C-D, which holds the gradient";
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

TEST(GradientFlow, ProximityStopIsInsideTheFaceNotAtItsEntry) {
  // Cells of 0.5 (the coarse-input case: triangles longer than the spacing).
  // The line must end where the filter first fails, to within a 32nd of the
  // sampling step, not at the last edge it crossed before that.
  const TriMesh m = shapes::grid(2, 2).mesh();
  const auto u = coordinate(m, 0);
  const auto g = face_gradient(m, u);
  const double x0 = -m.origin().x(), y0 = -m.origin().y();
  const double stop = x0 + 0.37;
  TraceOptions o;
  o.sample_step = 0.05;
  for (double y : {0.2, 0.7}) {
    SurfacePoint s;
    for (Index f = 0; f < m.num_faces(); ++f) {  // the face containing (0.01, y)
      const Triangle& t = m.triangle(f);
      const Vec3 p(x0 + 0.01, y0 + y, 0.0);
      const Vec3 a = m.position(t[0]), b = m.position(t[1]), c = m.position(t[2]);
      const double area = (b - a).cross(c - a).z();
      const Vec3 bary((b - p).cross(c - p).z() / area, (c - p).cross(a - p).z() / area,
                      (a - p).cross(b - p).z() / area);
      if (bary.minCoeff() >= 0) s = SurfacePoint::in_face(f, bary);
    }
    ASSERT_EQ(s.kind, SurfacePoint::Kind::Face);
    const FlowLine l = trace_gradient(m, u, g, s, +1, o, [&](const Vec3& p, Index) { return p.x() < stop; });
    expect_consistent(m, l, u);
    EXPECT_EQ(l.end_reason, StopReason::TooClose);
    EXPECT_EQ(l.points.back().kind, SurfacePoint::Kind::Face);
    const double end = l.points.back().position(m).x();
    EXPECT_LT(end, stop);
    EXPECT_GT(end, stop - o.sample_step / 32) << "y " << y;
    for (std::size_t i = 1; i < l.u.size(); ++i) EXPECT_GT(l.u[i], l.u[i - 1]);
  }
  // Without sampling only the segment's far end is tested; the bisection still
  // finds the stop to 1/32 of the segment.
  const SurfacePoint s = SurfacePoint::on_edge(m, [&] {
    for (Index h = 0; h < m.num_halfedges(); ++h)
      if (m.twin(h) == kInvalid && std::abs(m.position(m.from(h)).x() - x0) < 1e-12 &&
          std::abs(m.position(m.to(h)).x() - x0) < 1e-12)
        return h;
    return kInvalid;
  }(), 0.5);
  const FlowLine l = trace_gradient(m, u, g, s, +1, {}, [&](const Vec3& p, Index) { return p.x() < stop; });
  EXPECT_EQ(l.end_reason, StopReason::TooClose);
  EXPECT_LT(l.points.back().position(m).x(), stop);
  EXPECT_GT(l.points.back().position(m).x(), stop - 0.5 / 32 - 1e-12);
}

TEST(Placement, StoppedGradientLinesEndAtTheStopDistance) {
  // A coarse sphere (triangles about 0.4 across) with a spacing far below the
  // triangle size, as on a coarse input remeshed finely: gradient lines of
  // u = z converge towards the poles and stop within tau * h of a neighbour.
  // Each stopped end must be that close to another line, not up to a whole
  // triangle farther out (which left polygons several h wide near extrema).
  const TriMesh m = shapes::uv_sphere(8, 12).mesh();
  const auto u = coordinate(m, 2);
  const auto g = face_gradient(m, u);
  const double h = 0.15;
  const VertexData<double> hv(m.num_vertices(), h);
  CriticalSeeds crit;
  crit.minima = {0};
  crit.maxima = {m.num_vertices() - 1};
  PlacementOptions po;
  const FlowNet net = place_flow_lines(m, u, g, hv, hv, crit, po);
  ASSERT_GT(net.gradient.size(), 20u);
  std::size_t stopped = 0;
  double worst = 0;
  for (std::size_t i = 0; i < net.gradient.size(); ++i) {
    const FlowLine& l = net.gradient[i];
    for (const bool at_end : {false, true}) {
      if ((at_end ? l.end_reason : l.start_reason) != StopReason::TooClose) continue;
      ++stopped;
      const Vec3 p = (at_end ? l.points.back() : l.points.front()).position(m);
      double gap = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < net.gradient.size(); ++j) {
        if (j == i) continue;
        const FlowLine& o = net.gradient[j];
        for (std::size_t k = 0; k + 1 < o.points.size(); ++k)
          gap = std::min(gap, point_segment_distance(p, o.points[k].position(m), o.points[k + 1].position(m)));
      }
      worst = std::max(worst, gap);
    }
  }
  EXPECT_GT(stopped, 10u);
  // The last sample that passed is at least tau * h away; the stop is found to
  // 1/32 of a sampling step (0.25 tau h) beyond it.
  EXPECT_LT(worst, po.tau * h * 1.02);
}

TEST(Placement, SameNetOnOneThreadAsOnSeveral) {
  // The walks to each line's side seeds run in parallel; the seeds must still
  // be queued in the line's order, or the net would change with the number
  // of threads. A torus with u = x + z / 2 (saddles and extrema, long lines
  // of a hundred seed sites and more) and a constant spacing, so seeds tie
  // on their key and the queue's order decides which comes first.
  const TriMesh m = shapes::torus(120, 50).mesh();
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = m.position(v).x() + 0.5 * m.position(v).z();
  const VertexData<double> h(m.num_vertices(), 0.08);
  const auto g = face_gradient(m, u);
  CriticalSeeds crit;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    bool lower = false, higher = false;
    m.for_each_outgoing(v, [&](Index e) { (u[m.to(e)] < u[v] ? lower : higher) = true; });
    if (!lower) crit.minima.push_back(v);
    if (!higher) crit.maxima.push_back(v);
  }
  ASSERT_FALSE(crit.minima.empty());
  const PlacementOptions po;
  auto place_on = [&](int threads) {
    tbb::task_arena arena(threads);
    FlowNet net;
    arena.execute([&] { net = place_flow_lines(m, u, g, h, h, crit, po); });
    return net;
  };
  const FlowNet one = place_on(1);
  ASSERT_GT(one.gradient.size() + one.isolines.size(), 50u);
  for (int threads : {2, 4}) {
    const FlowNet many = place_on(threads);
    for (const auto& [a, b] : {std::make_pair(&one.gradient, &many.gradient), std::make_pair(&one.isolines, &many.isolines)}) {
      ASSERT_EQ(a->size(), b->size()) << threads << " threads";
      for (std::size_t i = 0; i < a->size(); ++i) {
        const FlowLine& la = (*a)[i];
        const FlowLine& lb = (*b)[i];
        ASSERT_EQ(la.points.size(), lb.points.size()) << "line " << i << ", " << threads << " threads";
        EXPECT_EQ(la.faces, lb.faces);
        EXPECT_EQ(la.u, lb.u);
        for (std::size_t k = 0; k < la.points.size(); ++k) {
          EXPECT_EQ(la.points[k].kind, lb.points[k].kind);
          EXPECT_EQ(la.points[k].element, lb.points[k].element);
          EXPECT_EQ(la.points[k].t, lb.points[k].t);
          EXPECT_EQ(la.points[k].bary, lb.points[k].bary);
        }
      }
    }
  }
}
