#include "hquad/trace/isoline_flow.h"

#include <algorithm>
#include <cmath>

#include "hquad/errors.h"

namespace hquad {

namespace {

// Keeps isoline points off vertices: a crossing exactly at a vertex would make
// zero-length segments and ambiguous crossings with lines through that vertex.
constexpr double kOffVertex = 1e-9;

struct HalfTrace {
  std::vector<SurfacePoint> points;
  std::vector<Index> faces;
  StopReason reason = StopReason::None;
  bool closed = false;
};

// |grad u| on face f (u is linear on the face).
double gradient_norm(const TriMesh& m, const VertexData<double>& u, Index f) {
  const Triangle& t = m.triangle(f);
  const Vec3 n2 = m.face_vector_area(f);
  const double a2 = n2.squaredNorm();
  if (!(a2 > 0)) return 0.0;
  Vec3 g = Vec3::Zero();
  for (int i = 0; i < 3; ++i) g += u[t[i]] * n2.cross(m.position(t[(i + 2) % 3]) - m.position(t[(i + 1) % 3]));
  return g.norm() / a2;
}

// The other halfedge of face(h) crossed by the level, given that h is crossed.
Index exit_halfedge(const TriMesh& m, const VertexData<double>& u, Index h, double level) {
  const Index n = TriMesh::next(h), p = TriMesh::prev(h);
  if (level_crosses(u[m.from(n)], u[m.to(n)], level)) return n;
  if (level_crosses(u[m.from(p)], u[m.to(p)], level)) return p;
  return kInvalid;
}

// Walks from point `p` into face(into) and onwards. `start_edge` (canonical) is
// the edge whose re-crossing closes the loop.
HalfTrace walk(const TriMesh& m, const VertexData<double>& u, SurfacePoint p, double level, Index into,
               Index start_edge, const TraceOptions& opt, const PointFilter& filter, Index end_edge = kInvalid) {
  HalfTrace out;
  out.points.push_back(p);
  double length = 0;
  Vec3 last = p.position(m);
  Index h = into;  // the halfedge of the face we are entering, through which we enter
  const std::size_t max_steps = 2 * std::size_t(m.num_faces()) + 8;
  for (std::size_t step = 0; step < max_steps; ++step) {
    const Index f = TriMesh::face_of(h);
    // Level sets of a field flat to rounding are noise: they would meander.
    if (opt.min_gradient > 0 && gradient_norm(m, u, f) < opt.min_gradient) {
      out.reason = StopReason::Stalled;
      return out;
    }
    Index e;
    if (p.kind == SurfacePoint::Kind::Face) {
      // From inside a face the walk leaves through one of its two crossed edges:
      // `into` names which (the caller picks the side).
      e = into;
    } else {
      e = exit_halfedge(m, u, h, level);
    }
    if (e == kInvalid) {
      out.reason = StopReason::Stalled;
      return out;
    }
    const SurfacePoint q = SurfacePoint::on_edge(m, e, level_parameter(m, u, e, level));
    const Vec3 qp = q.position(m);
    const double seg = (qp - last).norm();
    if (length + seg > opt.max_length) {
      const double s = seg > 0 ? (opt.max_length - length) / seg : 0.0;
      const SurfacePoint cut = SurfacePoint::in_face(f, (1 - s) * p.bary_in(m, f) + s * q.bary_in(m, f));
      if (filter && !filter(cut.position(m), f)) {
        out.reason = StopReason::TooClose;
        return out;
      }
      out.points.push_back(cut);
      out.faces.push_back(f);
      out.reason = StopReason::MaxLength;
      return out;
    }
    if (filter) {
      // Unlike a gradient line, a stopped isoline ends at the edge it entered
      // this face by: extraction finds crossings by value and takes every
      // isoline segment to span its face from edge to edge.
      bool ok = true;
      if (opt.sample_step > 0 && seg > opt.sample_step) {
        const int n = int(std::ceil(seg / opt.sample_step));
        for (int k = 1; k < n && ok; ++k) ok = filter(last + (qp - last) * (double(k) / n), f);
      }
      if (ok) ok = filter(qp, f);
      if (!ok) {
        out.reason = StopReason::TooClose;
        return out;
      }
    }
    out.points.push_back(q);
    out.faces.push_back(f);
    length += seg;
    last = qp;
    if (m.canonical(e) == start_edge || m.canonical(e) == end_edge) {
      out.closed = true;
      out.reason = StopReason::Closed;
      return out;
    }
    const Index t = m.twin(e);
    if (t == kInvalid) {
      out.reason = StopReason::HitBoundary;
      return out;
    }
    p = q;
    h = t;
  }
  out.reason = StopReason::Stalled;
  return out;
}

// An edge point of face f's level crossing, for starting at a face point.
Index crossed_halfedge_of_face(const TriMesh& m, const VertexData<double>& u, Index f, double level, int which) {
  int k = 0;
  for (Index i = 0; i < 3; ++i) {
    const Index h = 3 * f + i;
    if (level_crosses(u[m.from(h)], u[m.to(h)], level) && k++ == which) return h;
  }
  return kInvalid;
}

}  // namespace

double level_parameter(const TriMesh& m, const VertexData<double>& u, Index h, double level) {
  const double a = u[m.from(h)], b = u[m.to(h)];
  const double t = (level - a) / (b - a);
  return std::clamp(t, kOffVertex, 1.0 - kOffVertex);
}

FlowLine trace_isoline_half(const TriMesh& m, const VertexData<double>& u, const SurfacePoint& start, double level,
                            Index into, const TraceOptions& opt, const PointFilter& filter) {
  HalfTrace ht = walk(m, u, start, level, into, kInvalid, opt, filter);
  FlowLine line;
  line.family = Family::Isoline;
  line.level = level;
  line.points = std::move(ht.points);
  line.faces = std::move(ht.faces);
  line.u.assign(line.points.size(), level);
  line.start_reason = StopReason::None;
  line.end_reason = ht.reason;
  return line;
}

FlowLine trace_isoline(const TriMesh& m, const VertexData<double>& u, const SurfacePoint& start, double level,
                       const TraceOptions& opt, const PointFilter& filter) {
  FlowLine line;
  line.family = Family::Isoline;
  line.level = level;
  // Start on an edge crossed by the level: from a face point, move to the
  // nearest of its face's two crossings (the seed moves a little along the line).
  SurfacePoint p = start;
  Index h0 = kInvalid;
  if (p.kind == SurfacePoint::Kind::Edge) {
    if (level_crosses(u[m.from(p.element)], u[m.to(p.element)], level)) h0 = p.element;
  } else if (p.kind == SurfacePoint::Kind::Face) {
    h0 = crossed_halfedge_of_face(m, u, p.element, level, 0);
  } else {
    // A vertex: any incident edge the level crosses (the vertex counts as above).
    m.for_each_outgoing(p.element, [&](Index h) {
      if (h0 == kInvalid && level_crosses(u[m.from(h)], u[m.to(h)], level)) h0 = h;
    });
  }
  if (h0 == kInvalid) {
    line.end_reason = line.start_reason = StopReason::Stalled;
    return line;
  }
  p = SurfacePoint::on_edge(m, h0, level_parameter(m, u, h0, level));
  const Index ce = m.canonical(h0);
  HalfTrace a = walk(m, u, p, level, h0, ce, opt, filter);
  if (a.closed) {
    line.points = std::move(a.points);
    line.faces = std::move(a.faces);
    line.closed = true;
    line.points.back() = line.points.front();  // exactly, not up to rounding of the crossing parameter
    line.start_reason = line.end_reason = StopReason::Closed;
  } else {
    const Index t0 = m.twin(h0);
    HalfTrace b;
    // The other half may go all the way round and meet the first half's end
    // (where a proximity stop cut it): the loop is then complete.
    const SurfacePoint& a_end = a.points.back();
    const Index a_end_edge =
        a.points.size() > 1 && a_end.kind == SurfacePoint::Kind::Edge ? a_end.element : kInvalid;
    if (t0 != kInvalid) b = walk(m, u, p, level, t0, kInvalid, opt, filter, a_end_edge);
    else {
      b.points.push_back(p);
      b.reason = StopReason::HitBoundary;
    }
    line.points.assign(b.points.rbegin(), b.points.rend());
    line.faces.assign(b.faces.rbegin(), b.faces.rend());
    line.points.insert(line.points.end(), a.points.begin() + 1, a.points.end());
    line.faces.insert(line.faces.end(), a.faces.begin(), a.faces.end());
    line.start_reason = b.reason;
    line.end_reason = a.reason;
    if (b.closed) {
      line.closed = true;
      line.points.back() = line.points.front();
      line.start_reason = line.end_reason = StopReason::Closed;
    }
  }
  line.u.assign(line.points.size(), level);
  return line;
}

}  // namespace hquad
