#include "hquad/trace/gradient_flow.h"

#include <algorithm>
#include <cmath>

#include "hquad/errors.h"
#include "hquad/mesh/ring_signs.h"

namespace hquad {

namespace {

// A barycentric coordinate below this is on the face's boundary: the point is
// snapped onto the edge or vertex, so tiny slivers of a face never stall a line.
constexpr double kSnap = 1e-9;

// Gradients of the barycentric coordinates of face f, scaled by the face's
// longest edge so rates are comparable with kSnap whatever the model's units.
struct FaceFrame {
  Vec3 grad_bary[3];
  bool ok = false;
};

FaceFrame face_frame(const TriMesh& m, Index f) {
  FaceFrame fr;
  const Triangle& t = m.triangle(f);
  const Vec3 n2 = m.face_vector_area(f);  // 2A n
  const double a2 = n2.squaredNorm();
  if (!(a2 > 0)) return fr;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = m.position(t[(i + 2) % 3]) - m.position(t[(i + 1) % 3]);
    fr.grad_bary[i] = n2.cross(e) / a2;  // n x e / (2A)
  }
  fr.ok = true;
  return fr;
}

// Where the straight move a -> b (length seg, inside `face`) first fails
// `filter`: the filter is tested at b and every `sample_step` before it (at b
// only for 0). Returns 1 when every tested point passes (a itself passed
// before); otherwise s in [0, 1) with a + s (b - a) passing (or s = 0, the
// point a), found by bisection to 1/32 of the sampling interval. A line thus
// stops within about sample_step / 32 of where it comes too close, however
// long the input's triangles are (paper section 5.2: stop "when it gets
// closer than tau h1 to an existing flow").
double stop_parameter(const PointFilter& filter, const Vec3& a, const Vec3& b, Index face, double seg,
                      double sample_step) {
  const int n = sample_step > 0 && seg > sample_step ? int(std::ceil(seg / sample_step)) : 1;
  auto at = [&](double t) { return filter(t >= 1.0 ? b : Vec3(a + (b - a) * t), face); };
  for (int k = 1; k <= n; ++k) {
    if (at(double(k) / n)) continue;
    double lo = double(k - 1) / n, hi = double(k) / n;
    for (int i = 0; i < 5; ++i) {
      const double mid = 0.5 * (lo + hi);
      (at(mid) ? lo : hi) = mid;
    }
    return lo;
  }
  return 1.0;
}

struct Tracer {
  const TriMesh& m;
  const VertexData<double>& u;
  const FaceData<Vec3>& g1;
  const int sign;
  const TraceOptions& opt;
  const PointFilter& filter;
  GradientTraceStats* stats;
  FlowLine line;
  double length = 0;
  Vec3 last_pos;
  std::size_t steps = 0;
  std::size_t max_steps;
  double min_gradient = 0;
  double max_length = 0;

  Tracer(const TriMesh& mesh, const VertexData<double>& uu, const FaceData<Vec3>& g, int s, const TraceOptions& o,
         const PointFilter& fl, GradientTraceStats* st)
      : m(mesh), u(uu), g1(g), sign(s), opt(o), filter(fl), stats(st),
        max_steps(8 * std::size_t(mesh.num_faces()) + 64) {
    line.family = Family::Gradient;
    const double diag = mesh.bbox_diagonal() > 0 ? mesh.bbox_diagonal() : 1.0;
    min_gradient = o.min_gradient;
    max_length = 50.0 * diag;
  }

  double su(double x) const { return sign * x; }
  Vec3 dir(Index f) const {
    const Vec3& g = g1[f];
    return g.norm() > min_gradient ? Vec3(sign * g) : Vec3::Zero();
  }

  void start(const SurfacePoint& p) {
    line.points.push_back(p);
    line.u.push_back(p.interpolate(m, u));
    last_pos = p.position(m);
  }

  // Appends the point reached through `face`; false when the line had to stop
  // (proximity or length), with end_reason set.
  bool push(const SurfacePoint& p, Index face) {
    // u must strictly grow along the line: snapping onto a vertex in a sliver
    // could otherwise send the line back and forth forever.
    if (!(su(p.interpolate(m, u)) > su(line.u.back()))) {
      line.end_reason = StopReason::Stalled;
      return false;
    }
    Vec3 q = p.position(m);
    double seg = (q - last_pos).norm();
    if (length + seg > opt.max_length) {
      // Cut the segment where the length runs out: the end is a face point.
      const double s = seg > 0 ? (opt.max_length - length) / seg : 0.0;
      const Vec3 b0 = line.points.back().bary_in(m, face), b1 = p.bary_in(m, face);
      const SurfacePoint cut = SurfacePoint::in_face(face, (1 - s) * b0 + s * b1);
      if (filter && !filter(cut.position(m), face)) {
        line.end_reason = StopReason::TooClose;
        return false;
      }
      line.points.push_back(cut);
      line.u.push_back(cut.interpolate(m, u));
      line.faces.push_back(face);
      line.end_reason = StopReason::MaxLength;
      return false;
    }
    if (filter) {
      const double s = stop_parameter(filter, last_pos, q, face, seg, opt.sample_step);
      if (s < 1.0) {
        // The line ends where it comes too close, inside the face, not at the
        // segment's start: on a coarse input a segment can be longer than the
        // spacing, and dropping all of it would leave a gap of up to a whole
        // triangle between stopped lines and their neighbours.
        if (s > 0.0) {
          const Vec3 b0 = line.points.back().bary_in(m, face), b1 = p.bary_in(m, face);
          const SurfacePoint cut = SurfacePoint::in_face(face, (1 - s) * b0 + s * b1);
          const double uc = cut.interpolate(m, u);
          if (su(uc) > su(line.u.back()) && su(uc) < su(p.interpolate(m, u))) {
            line.points.push_back(cut);
            line.u.push_back(uc);
            line.faces.push_back(face);
            length += s * seg;
          }
        }
        line.end_reason = StopReason::TooClose;
        return false;
      }
    }
    line.points.push_back(p);
    line.u.push_back(p.interpolate(m, u));
    line.faces.push_back(face);
    length += seg;
    last_pos = q;
    if (length > max_length) {
      line.end_reason = StopReason::Stalled;
      return false;
    }
    return true;
  }

  // From barycentric b inside or on face f, move along dir(f) to the exit.
  // Returns the exit point (edge or vertex). `entered` is false when dir(f)
  // does not point into f from b.
  SurfacePoint cross_face(Index f, const Vec3& b, bool& entered) {
    entered = false;
    const FaceFrame fr = face_frame(m, f);
    const Vec3 d = dir(f);
    const double dn = d.norm();
    if (!fr.ok || !(dn > 0)) return {};
    const Vec3 dd = d / dn;
    double db[3];
    for (int i = 0; i < 3; ++i) db[i] = dd.dot(fr.grad_bary[i]);
    double tau = std::numeric_limits<double>::infinity();
    int hit = -1;
    for (int i = 0; i < 3; ++i) {
      if (db[i] >= 0) continue;
      const double ti = -b[i] / db[i];
      if (b[i] <= kSnap && db[i] < 0) {
        // Already on the side this coordinate measures and moving out: not entering f.
        if (ti <= kSnap) return {};
      }
      if (ti < tau) {
        tau = ti;
        hit = i;
      }
    }
    if (hit < 0 || !(tau > 0)) return {};
    Vec3 nb;
    for (int i = 0; i < 3; ++i) nb[i] = std::max(0.0, b[i] + tau * db[i]);
    nb[hit] = 0;
    nb /= nb.sum();
    entered = true;
    const Triangle& t = m.triangle(f);
    for (int i = 0; i < 3; ++i)
      if (nb[i] >= 1 - kSnap) return SurfacePoint::at_vertex(t[i]);
    // Exit on the edge opposite corner `hit`: halfedge from corner hit+1 to hit+2.
    const int a = (hit + 1) % 3, c = (hit + 2) % 3;
    const Index h = 3 * f + Index(a);
    return SurfacePoint::on_edge(m, h, nb[c] / (nb[a] + nb[c]));
  }

  // How fast dir(f) moves into face f across its halfedge h, per unit of
  // flow: positive entering, negative leaving, 0 where the face has no frame
  // or no flow (neither then).
  double flow_into_face(Index h) const {
    const Index f = TriMesh::face_of(h);
    const FaceFrame fr = face_frame(m, f);
    const Vec3 d = dir(f);
    const double dn = d.norm();
    if (!fr.ok || !(dn > 0)) return 0;
    const int opposite = int((h % 3 + 2) % 3);
    return (d / dn).dot(fr.grad_bary[opposite]);
  }

  // Does dir(f) enter face f from its halfedge h (point on that edge)?
  bool enters_from_edge(Index h) const { return flow_into_face(h) > kSnap; }

  // Does dir(f) leave face f through its halfedge h?
  bool leaves_through_edge(Index h) const { return flow_into_face(h) < -kSnap; }

  // Does the flow cross the interior edge of halfedge h from one face into
  // the other (rather than meet on it or part from it)? A line running along
  // such an edge would be crossed by the lines through it.
  bool flow_crosses_edge(Index h) const {
    const Index th = m.twin(h);
    if (th == kInvalid) return false;
    return (leaves_through_edge(h) && enters_from_edge(th)) || (leaves_through_edge(th) && enters_from_edge(h));
  }

  enum class StepKind { None, Face, Edge };
  struct VertexStep {
    StepKind kind = StepKind::None;
    Index halfedge = kInvalid;  // Face: the outgoing halfedge starting the corner; Edge: the edge to follow
    double rate = 0;
  };

  // The steepest way out of vertex v: through a face corner whose gradient
  // points inside the corner, or along an edge (paper Fig. 4b). With a
  // sector [first, last], only its edges and the corners of their faces count.
  VertexStep best_step(Index v, std::pair<Index, Index> allowed) const {
    VertexStep best;
    const bool sector = allowed.first != kInvalid;
    // The walk starts at the sector's first halfedge: starting at the vertex's
    // own first halfedge, a sector that wraps past it (e.g. [n-2, 1] of an
    // n-ring) ended at `last` before `first` was ever reached, and the line
    // never left (a saddle lost one of its separatrices).
    const Index start = sector ? allowed.first : m.vertex_halfedge(v);
    if (start == kInvalid) return best;
    HQUAD_ASSERT(m.from(start) == v && (!sector || (allowed.second != kInvalid && m.from(allowed.second) == v)),
                 "trace_gradient: allowed_first must be outgoing halfedges of the start vertex");
    const Vec3 pv = m.position(v);
    // An edge to or from a boundary vertex that the flow crosses is taken
    // only when no other way out is left (`crossed`): near a hole's
    // stagnation point a line slid along it into the rim while its
    // neighbour crossed that edge on its way to the rim, and the net's
    // lines crossed there without a node (nefertiti with 38 holes: a
    // non-manifold rim in every round).
    VertexStep crossed;
    auto consider_edge = [&](Index he, Index w) {
      // A line never runs along the boundary: where the flow leaves the
      // surface the line ends (it would otherwise double the boundary polyline).
      if (m.twin(he) == kInvalid) return;
      const double len = (m.position(w) - pv).norm();
      if (!(len > 0)) return;
      const double rate = su(u[w] - u[v]) / len;
      if (!(rate > best.rate)) return;
      if ((m.is_boundary_vertex(v) || m.is_boundary_vertex(w)) && flow_crosses_edge(he)) {
        if (rate > crossed.rate) crossed = {StepKind::Edge, he, rate};
        return;
      }
      best = {StepKind::Edge, he, rate};
    };
    // The corner of v in the face of h (h leaves v).
    auto consider_corner = [&](Index h) {
      const Index f = TriMesh::face_of(h);
      const FaceFrame fr = face_frame(m, f);
      const Vec3 d = dir(f);
      const double dn = d.norm();
      if (!fr.ok || !(dn > 0)) return;
      const int ci = int(h % 3);  // corner of v in f
      const double r1 = (d / dn).dot(fr.grad_bary[(ci + 1) % 3]);
      const double r2 = (d / dn).dot(fr.grad_bary[(ci + 2) % 3]);
      if (r1 > kSnap && r2 > kSnap && dn > best.rate) best = {StepKind::Face, h, dn};
    };
    Index h = start;
    do {
      consider_edge(h, m.to(h));
      consider_corner(h);
      if (sector && h == allowed.second) break;
      h = m.ccw_rotate(h);
    } while (h != kInvalid && h != start);
    // In a sector of a critical vertex on the boundary (a saddle where a
    // hole's rim turns the flow) with no way out but such an edge, the
    // separatrix is the rim itself, already an edge of the net: no line.
    if (best.kind == StepKind::None && sector && m.is_boundary_vertex(v)) return best;
    return best.kind == StepKind::None ? crossed : best;
  }

  // Crosses face f from p (a point of f) along the gradient; p becomes the
  // exit point. False when the line ended.
  bool step_through(Index f, SurfacePoint& p) {
    bool entered = false;
    const SurfacePoint q = cross_face(f, p.bary_in(m, f), entered);
    if (!entered) {
      line.end_reason = StopReason::Stalled;
      return false;
    }
    if (stats) ++stats->face_steps;
    if (!push(q, f)) return false;
    p = q;
    return true;
  }

  void run(const SurfacePoint& s, std::pair<Index, Index> allowed) {
    start(s);
    SurfacePoint p = s;
    Index face_hint = kInvalid;  // for face points: the face they lie in
    if (p.kind == SurfacePoint::Kind::Face) face_hint = p.element;
    while (true) {
      if (++steps > max_steps) {
        line.end_reason = StopReason::Stalled;
        return;
      }
      if (p.kind == SurfacePoint::Kind::Face) {
        if (!step_through(face_hint, p)) return;
        continue;
      }
      if (p.kind == SurfacePoint::Kind::Vertex) {
        const Index v = p.element;
        if (stats) ++stats->vertex_passes;
        // A line that runs into a saddle is one of its separatrices (a saddle
        // connection): it ends there. Continuing through the saddle it would
        // follow one of that saddle's own separatrices, which could then not
        // be traced, and the saddle would be a plain point of the line instead
        // of a node with a line in each sector (paper section 5.2).
        if (line.points.size() > 1 && is_saddle_vertex(m, u, v)) {
          line.end_reason = StopReason::ReachedExtremum;
          return;
        }
        const VertexStep st = best_step(v, allowed);
        allowed = {kInvalid, kInvalid};
        if (st.kind == StepKind::None) {
          line.end_reason = m.is_boundary_vertex(v) ? StopReason::HitBoundary : StopReason::ReachedExtremum;
          // A boundary vertex whose neighbours are all lower (higher) is an extremum too.
          if (m.is_boundary_vertex(v)) {
            bool all = true;
            m.for_each_outgoing(v, [&](Index h) { all = all && su(u[m.to(h)] - u[v]) <= 0; });
            if (all) line.end_reason = StopReason::ReachedExtremum;
          }
          return;
        }
        if (st.kind == StepKind::Edge) {
          const Index h = st.halfedge;
          const Index w = m.from(h) == v ? m.to(h) : m.from(h);
          if (stats) ++stats->edge_slides;
          if (!push(SurfacePoint::at_vertex(w), TriMesh::face_of(h))) return;
          p = SurfacePoint::at_vertex(w);
          continue;
        }
        if (!step_through(TriMesh::face_of(st.halfedge), p)) return;
        continue;
      }
      // Edge point: enter the face the gradient points into; else slide.
      const Index h = p.element;
      const Index th = m.twin(h);
      Index enter = kInvalid;
      if (enters_from_edge(h)) enter = h;
      else if (th != kInvalid && enters_from_edge(th)) enter = th;
      if (enter != kInvalid) {
        if (!step_through(TriMesh::face_of(enter), p)) return;
        continue;
      }
      // Neither face can be entered. If the gradient of the face we came from
      // points out through the boundary, the line ends there; otherwise the
      // field converges on this edge: follow it towards larger u (Fig. 4c).
      if (th == kInvalid) {
        line.end_reason = StopReason::HitBoundary;
        return;
      }
      const Index a = m.from(h), b = m.to(h);
      const double ua = su(u[a]), ub = su(u[b]);
      if (ua == ub) {
        line.end_reason = StopReason::ReachedExtremum;  // a flat edge: an extremal set
        return;
      }
      const Index w = ua > ub ? a : b;
      if (su(u[w]) <= su(line.u.back())) {
        line.end_reason = StopReason::ReachedExtremum;
        return;
      }
      if (stats) ++stats->edge_slides;
      if (!push(SurfacePoint::at_vertex(w), TriMesh::face_of(h))) return;
      p = SurfacePoint::at_vertex(w);
    }
  }
};

}  // namespace

double flat_gradient_threshold(const TriMesh& mesh, const VertexData<double>& u) {
  if (u.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(u.begin(), u.end());
  const double diag = mesh.bbox_diagonal() > 0 ? mesh.bbox_diagonal() : 1.0;
  return 1e-7 * (*hi - *lo) / diag;
}

FlowLine trace_gradient(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1,
                        const SurfacePoint& start, int sign, const TraceOptions& options, const PointFilter& filter,
                        GradientTraceStats* stats, std::pair<Index, Index> allowed_first) {
  HQUAD_ASSERT(sign == 1 || sign == -1, "trace_gradient: sign must be +1 or -1");
  Tracer t(mesh, u, g1, sign, options, filter, stats);
  t.run(start, allowed_first);
  return std::move(t.line);
}

}  // namespace hquad
