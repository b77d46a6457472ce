#include "hquad/trace/seeding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "hquad/errors.h"
#include "hquad/trace/gradient_flow.h"
#include "hquad/trace/isoline_flow.h"
#include "hquad/trace/proximity_grid.h"
#include "hquad/trace/side_seed_walks.h"

namespace hquad {

namespace {

constexpr std::size_t kNoWalk = std::numeric_limits<std::size_t>::max();

struct Seed {
  double key;
  std::uint64_t order;
  SurfacePoint point;
  // A side seed: its place is the end of this walk's `side` (a seed whose
  // walk stopped short is dropped when popped; the orders of those that
  // remain compare as if it had never been queued).
  std::size_t walk = kNoWalk;
  int side = 0;
  bool operator<(const Seed& o) const {
    // Largest spacing first; among equals the oldest first, so propagation
    // spreads evenly from the initial lines.
    if (key != o.key) return key < o.key;
    return order > o.order;
  }
};

// Joins a backward half (which starts at the seed) and a forward half.
FlowLine join(FlowLine back, FlowLine fwd) {
  FlowLine l;
  l.family = fwd.family;
  l.level = fwd.level;
  l.points.assign(back.points.rbegin(), back.points.rend());
  l.u.assign(back.u.rbegin(), back.u.rend());
  l.faces.assign(back.faces.rbegin(), back.faces.rend());
  l.points.insert(l.points.end(), fwd.points.begin() + 1, fwd.points.end());
  l.u.insert(l.u.end(), fwd.u.begin() + 1, fwd.u.end());
  l.faces.insert(l.faces.end(), fwd.faces.begin(), fwd.faces.end());
  l.start_reason = back.end_reason;
  l.end_reason = fwd.end_reason;
  return l;
}

// Maximal CCW runs of outgoing halfedges of v whose far vertex satisfies pred.
template <class Pred>
std::vector<std::pair<Index, Index>> sectors(const TriMesh& m, Index v, Pred pred) {
  std::vector<Index> ring;
  m.for_each_outgoing(v, [&](Index h) { ring.push_back(h); });
  std::vector<std::pair<Index, Index>> out;
  const std::size_t n = ring.size();
  if (n == 0) return out;
  std::vector<char> ok(n);
  for (std::size_t i = 0; i < n; ++i) ok[i] = pred(m.to(ring[i]));
  const bool closed = !m.is_boundary_vertex(v);
  if (closed && std::all_of(ok.begin(), ok.end(), [](char c) { return c; })) return {{ring[0], ring[n - 1]}};
  // Start scanning after a "false" entry so runs that wrap around are kept whole.
  std::size_t s = 0;
  if (closed)
    while (ok[s]) ++s;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = (s + k) % n;
    if (!ok[i]) continue;
    const bool starts = closed ? !ok[(i + n - 1) % n] : (i == 0 || !ok[i - 1]);
    if (!starts) continue;
    std::size_t j = i;
    while (true) {
      const std::size_t nx = closed ? (j + 1) % n : j + 1;
      if ((!closed && nx >= n) || !ok[nx] || nx == i) break;
      j = nx;
    }
    out.emplace_back(ring[i], ring[j]);
  }
  return out;
}

// Proximity tests compare normals to tell the two sides of a thin part
// apart. Normals smoothed over each face's vertex rings keep slivers, whose
// own normals can point anywhere, from hiding lines from each other. Both
// families use the same ones, so they are computed once per placement.
FaceData<Vec3> smoothed_face_normals(const TriMesh& m) {
  std::vector<Vec3> vn(m.num_vertices(), Vec3::Zero());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3 a = m.face_vector_area(f);
    for (Index v : m.triangle(f)) vn[v] += a;
  }
  FaceData<Vec3> face_n(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const Vec3 n = vn[t[0]].normalized() + vn[t[1]].normalized() + vn[t[2]].normalized();
    face_n[f] = n.norm() > 0 ? Vec3(n.normalized()) : m.face_normal(f);
  }
  return face_n;
}

class FamilyPlacer {
 public:
  /// `face_n` (smoothed_face_normals) must outlive the placer.
  FamilyPlacer(const TriMesh& m, const VertexData<double>& u, const FaceData<Vec3>& g1,
               const VertexData<double>& h, const FaceData<Vec3>& face_n, Family family,
               const PlacementOptions& opt)
      : m_(m), u_(u), g1_(g1), h_(h), family_(family), opt_(opt), grid_(1.0), face_n_(face_n) {
    face_h_.resize(m.num_faces());
    std::vector<double> hs;
    for (Index f = 0; f < m.num_faces(); ++f) {
      const Triangle& t = m.triangle(f);
      face_h_[f] = (h[t[0]] + h[t[1]] + h[t[2]]) / 3.0;
    }
    hs.assign(h.begin(), h.end());
    std::nth_element(hs.begin(), hs.begin() + hs.size() / 2, hs.end());
    h_median_ = hs[hs.size() / 2];
    // Cells as wide as the largest stop distance: every query then scans at
    // most the 27 cells around its point, however much the spacing varies.
    const double h_max = *std::max_element(h.begin(), h.end());
    grid_ = ProximityGrid(std::max(1e-12, std::max(opt.tau, opt.growing_tau) * h_max));
    trace_opt_.sample_step = 0.25 * opt.tau * hs[hs.size() / 2];
    trace_opt_.min_gradient = flat_gradient_threshold(m, u);
  }

  std::vector<FlowLine> run(const CriticalSeeds& crit, const std::vector<FlowLine>* other_family,
                            PlacementStats* stats) {
    walks_.emplace(m_, u_, g1_, family_, trace_opt_.min_gradient);
    if (family_ == Family::Gradient) seed_critical(crit);
    else if (other_family) seed_from_gradient_lines(*other_family);
    seed_corners(crit);
    drain(stats);
    if (opt_.coverage_pass) cover_gaps(stats);
    walks_.reset();
    return std::move(lines_);
  }

 private:
  // Any face whose centroid is farther than h from every line gets a seed,
  // so no region is left empty however the propagation went. One face per
  // cell of a grid a third of the spacing wide (the first in face order) is
  // enough to find every gap.
  void cover_gaps(PlacementStats* stats) {
    const Index nf = m_.num_faces();
    const double cell = std::max(1e-12, h_median_ / 3.0);
    // Only the cell keys are kept for every face; the centroids are computed
    // again, by the same expression, for the few faces asked about (a
    // per-face array of them was 48 MB of fresh memory per pass at 1M).
    std::vector<std::uint64_t> key(nf);
    tbb::parallel_for(tbb::blocked_range<Index>(0, nf, 4096), [&](const tbb::blocked_range<Index>& r) {
      for (Index f = r.begin(); f != r.end(); ++f) {
        const Vec3 c = centroid(f);
        key[f] = (std::uint64_t(std::int64_t(std::floor(c.x() / cell)) & 0x1fffff)) |
                 (std::uint64_t(std::int64_t(std::floor(c.y() / cell)) & 0x1fffff) << 21) |
                 (std::uint64_t(std::int64_t(std::floor(c.z() / cell)) & 0x1fffff) << 42);
      }
    });
    const std::vector<Index> first = first_of_each_key(key);
    // The proximity queries (most of the pass; it places a line only where
    // propagation left a gap) run in parallel on the grid as it is now. Lines
    // are only ever added, so a face found covered stays covered; one found
    // uncovered is asked again, in order, only if lines were added since.
    std::vector<char> covered(first.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, first.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          const Index f = first[k];
                          covered[k] = grid_.any_within(centroid(f), face_n_[f], face_h_[f]);
                        }
                      });
    const std::size_t lines_before = lines_.size();
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (covered[k]) continue;
      const Index f = first[k];
      if (lines_.size() != lines_before && grid_.any_within(centroid(f), face_n_[f], face_h_[f])) continue;
      push(SurfacePoint::in_face(f, Vec3::Constant(1.0 / 3)), face_h_[f]);
      drain(stats);
    }
  }

  Vec3 centroid(Index f) const {
    const Triangle& t = m_.triangle(f);
    return (m_.position(t[0]) + m_.position(t[1]) + m_.position(t[2])) / 3.0;
  }

  // The indices whose key no earlier index has, in increasing order (an
  // open-addressing set at most half full). It grows with the distinct keys,
  // not the faces: a cell a third of the spacing wide holds many faces of a
  // fine mesh, and a table sized for every face was 36 MB per pass at 1M.
  static std::vector<Index> first_of_each_key(const std::vector<std::uint64_t>& key) {
    std::vector<std::uint64_t> table(64);
    std::vector<char> used(64, 0);
    std::size_t count = 0;
    auto slot = [&](std::uint64_t k) {
      const std::size_t mask = table.size() - 1;
      std::size_t s = std::size_t((k * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
      while (used[s] && table[s] != k) s = (s + 1) & mask;
      return s;
    };
    std::vector<Index> first;
    for (Index i = 0; i < Index(key.size()); ++i) {
      std::size_t s = slot(key[i]);
      if (used[s]) continue;
      if (2 * (count + 1) > table.size()) {
        std::vector<std::uint64_t> old_table(2 * table.size());
        std::vector<char> old_used(2 * table.size(), 0);
        old_table.swap(table);
        old_used.swap(used);
        for (std::size_t j = 0; j < old_table.size(); ++j)
          if (old_used[j]) {
            const std::size_t t = slot(old_table[j]);
            used[t] = 1;
            table[t] = old_table[j];
          }
        s = slot(key[i]);
      }
      used[s] = 1;
      table[s] = key[i];
      ++count;
      first.push_back(i);
    }
    return first;
  }

  double h_at(const SurfacePoint& p) const { return p.interpolate(m_, h_); }

  Vec3 normal_at(const SurfacePoint& p) const {
    switch (p.kind) {
      case SurfacePoint::Kind::Face:
        return face_n_[p.element];
      case SurfacePoint::Kind::Edge: {
        Vec3 n = face_n_[TriMesh::face_of(p.element)];
        if (m_.twin(p.element) != kInvalid) n += face_n_[TriMesh::face_of(m_.twin(p.element))];
        return n.normalized();
      }
      case SurfacePoint::Kind::Vertex: {
        Vec3 n = Vec3::Zero();
        m_.for_each_outgoing(p.element, [&](Index h) { n += m_.face_vector_area(TriMesh::face_of(h)); });
        return n.normalized();
      }
    }
    return Vec3::UnitZ();
  }

  PointFilter filter(double h_seed) const {
    if (!(opt_.growing_tau > opt_.tau))
      return [this](const Vec3& p, Index face) {
        return !grid_.any_within(p, face_n_[face], opt_.tau * face_h_[face]);
      };
    return [this, h_seed](const Vec3& p, Index face) {
      const double h = face_h_[face];
      double t = opt_.tau;
      if (h > h_seed) {
        const double s = std::min(1.0, (h / h_seed - 1.0) / 0.25);
        t += (opt_.growing_tau - opt_.tau) * s * s * (3.0 - 2.0 * s);
      }
      return !grid_.any_within(p, face_n_[face], t * h);
    };
  }

  void push(const SurfacePoint& p, double key) { queue_.push({key, order_++, p, kNoWalk, 0}); }

  bool anchored(StopReason r) const {
    return r == StopReason::ReachedExtremum || r == StopReason::HitBoundary || r == StopReason::Closed;
  }

  // Keeps a line if long enough (or anchored at both ends), adds it to the
  // grid and seeds both its sides.
  void accept(FlowLine line, double h_seed, PlacementStats* stats) {
    if (line.points.size() < 2) {
      if (stats) ++stats->lines_dropped[int(family_)];
      return;
    }
    const double len = line.length(m_);
    const bool both_anchored = anchored(line.start_reason) && anchored(line.end_reason);
    if (len < opt_.min_length * h_seed && !(both_anchored && len > 0)) {
      if (stats) ++stats->lines_dropped[int(family_)];
      return;
    }
    const Index id = Index(lines_.size());
    for (std::size_t i = 0; i + 1 < line.points.size(); ++i)
      grid_.add_segment(line.points[i].position(m_), line.points[i + 1].position(m_), face_n_[line.faces[i]],
                        id);
    seed_sides(line);
    lines_.push_back(std::move(line));
  }

  // Seeds at the local spacing on both sides of `line`, along the orthogonal
  // flow: every seed_step * h of arc length, at an edge point. Their walks go
  // to the helper (side_seed_walks.h); each seed is queued now with its key
  // and order and gets its place when it is popped.
  void seed_sides(const FlowLine& line) {
    double since = 0;
    double next_at = 0;
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      if (i > 0) since += (line.points[i].position(m_) - line.points[i - 1].position(m_)).norm();
      if (since < next_at) continue;
      const SurfacePoint& q = line.points[i];
      if (q.kind != SurfacePoint::Kind::Edge) continue;
      const double h = h_at(q);
      next_at = since + opt_.seed_step * h;
      const std::size_t walk = walks_->add(q, line.u[i], h);
      for (int side = 0; side < 2; ++side) queue_.push({h, order_++, q, walk, side});
    }
    walks_->start();
  }

  FlowLine trace_full(const SurfacePoint& s, double h_seed) {
    const PointFilter f = filter(h_seed);
    if (family_ == Family::Isoline) return trace_isoline(m_, u_, s, s.interpolate(m_, u_), trace_opt_, f);
    FlowLine back = trace_gradient(m_, u_, g1_, s, -1, trace_opt_, f);
    FlowLine fwd = trace_gradient(m_, u_, g1_, s, +1, trace_opt_, f);
    return join(std::move(back), std::move(fwd));
  }

  void drain(PlacementStats* stats) {
    while (!queue_.empty()) {
      Seed s = queue_.top();
      queue_.pop();
      if (s.walk != kNoWalk) {
        const auto ends = walks_->ends(s.walk);
        if (!ends[s.side]) continue;
        s.point = *ends[s.side];
      }
      if (stats) ++stats->seeds_popped[int(family_)];
      const double h = h_at(s.point);
      if (grid_.any_within(s.point.position(m_), normal_at(s.point), opt_.seed_factor * h)) {
        if (stats) ++stats->seeds_rejected[int(family_)];
        continue;
      }
      accept(trace_full(s.point, h), h, stats);
    }
  }

  void seed_critical(const CriticalSeeds& crit) {
    // Lines leaving one critical vertex all start at the same point: near it
    // they must not stop each other, but farther out they must, or two of them
    // could merge onto one path and cross the net without a node.
    // `free_factor` > 0 (saddles): the free disk is measured in the stop
    // distance of the face the point is in, the radius the proximity query
    // uses. A point at distance r from the vertex is never farther than r from
    // a sibling line (they all start at the vertex), so with a free radius of
    // tau * h[v] a sibling stopped the line as soon as it left the disk
    // wherever h grows away from the vertex (the critical factor, curvature),
    // and the line was dropped as too short.
    auto from_vertex = [&](Index v, int sign, std::pair<Index, Index> sector, double free_factor = 0.0) {
      const Vec3 centre = m_.position(v);
      const double free_radius = opt_.tau * h_[v];
      const PointFilter f = [this, centre, free_radius, free_factor](const Vec3& p, Index face) {
        const double stop = opt_.tau * face_h_[face];
        const double r = (p - centre).norm();
        if (r < free_radius || r < free_factor * stop) return true;
        return !grid_.any_within(p, face_n_[face], stop);
      };
      FlowLine l =
          trace_gradient(m_, u_, g1_, SurfacePoint::at_vertex(v), sign, trace_opt_, f, nullptr, sector);
      l.start_reason = StopReason::ReachedExtremum;
      if (sign < 0) {  // store gradient lines by increasing u
        std::reverse(l.points.begin(), l.points.end());
        std::reverse(l.u.begin(), l.u.end());
        std::reverse(l.faces.begin(), l.faces.end());
        std::swap(l.start_reason, l.end_reason);
      }
      accept(std::move(l), h_[v], nullptr);
    };
    auto flush = [](Index) {};
    // Separatrices first (paper section 5.2: the saddle's seeds "prevent the
    // tracing of other flow lines through the saddle"): traced after the
    // extrema's lines, one could be stopped at once by a line from an
    // extremum running close to its path and dropped as too short.
    for (Index v : crit.saddles) {
      const auto up = sectors(m_, v, [&](Index w) { return u_[w] > u_[v]; });
      const auto down = sectors(m_, v, [&](Index w) { return u_[w] < u_[v]; });
      // A saddle of multiplicity m sends out k = 2 (m + 1) lines, about 2 pi / k
      // apart: at distance r from it neighbours are min(r, 2 r sin(pi / k))
      // apart, which is below tau h at r = tau h from k = 6 (a monkey saddle)
      // on, so they stopped each other at the edge of the free disk and were
      // dropped as too short. Keep them free until they are 1.25 tau h apart.
      const double k = double(std::max<std::size_t>(4, up.size() + down.size()));
      const double free_factor = 1.25 / std::min(1.0, 2.0 * std::sin(3.14159265358979323846 / k));
      for (auto sec : up) from_vertex(v, +1, sec, free_factor);
      for (auto sec : down) from_vertex(v, -1, sec, free_factor);
      flush(v);
    }
    for (Index v : crit.minima) {
      from_vertex(v, +1, {kInvalid, kInvalid});
      flush(v);
    }
    for (Index v : crit.maxima) {
      from_vertex(v, -1, {kInvalid, kInvalid});
      flush(v);
    }
    for (const auto& set : crit.flat_extrema) {
      if (set.empty()) continue;
      // Leave the plateau from a few of its vertices into every side (a loop has two).
      const std::size_t step = std::max<std::size_t>(1, set.size() / 4);
      for (std::size_t k = 0; k < set.size(); k += step) {
        const Index v = set[k];
        auto not_in_set = [&](Index w) { return u_[w] != u_[v]; };
        bool any_up = false;
        m_.for_each_outgoing(v, [&](Index h) { any_up = any_up || u_[m_.to(h)] > u_[v]; });
        for (auto sec : sectors(m_, v, not_in_set)) from_vertex(v, any_up ? +1 : -1, sec);
        flush(v);
      }
    }
  }

  // Feature corners (paper section 5.2): a line of each family through every
  // corner, before any other seed, so corners are proper crossings.
  void seed_corners(const CriticalSeeds& crit) {
    constexpr double kFirst = std::numeric_limits<double>::max();
    for (Index v : crit.corners) {
      if (m_.vertex_halfedge(v) == kInvalid) continue;
      if (family_ == Family::Gradient) {
        push(SurfacePoint::at_vertex(v), kFirst);
        continue;
      }
      // An isoline never passes through a vertex: start a hair away from v
      // on an edge going downhill, where the level u(v) crosses.
      Index down = kInvalid;
      m_.for_each_outgoing(v, [&](Index h) {
        if (down == kInvalid && u_[m_.to(h)] < u_[v]) down = h;
      });
      if (down != kInvalid)
        push(SurfacePoint::on_edge(m_, down, level_parameter(m_, u_, down, u_[v])), kFirst);
    }
  }

  void seed_from_gradient_lines(const std::vector<FlowLine>& gradient) {
    // Start from the middle of the longest gradient line: propagation then
    // spreads isolines evenly from there.
    std::size_t best = gradient.size();
    double best_len = -1;
    for (std::size_t i = 0; i < gradient.size(); ++i) {
      const double l = gradient[i].length(m_);
      if (l > best_len) {
        best_len = l;
        best = i;
      }
    }
    if (best == gradient.size()) return;
    const FlowLine& g = gradient[best];
    const double mid = 0.5 * (g.u.front() + g.u.back());
    for (std::size_t i = 0; i + 1 < g.points.size(); ++i)
      if (g.u[i] <= mid && g.u[i + 1] >= mid && g.points[i].kind == SurfacePoint::Kind::Edge) {
        push(g.points[i], h_at(g.points[i]));
        break;
      }
  }

  const TriMesh& m_;
  const VertexData<double>& u_;
  const FaceData<Vec3>& g1_;
  const VertexData<double>& h_;
  Family family_;
  const PlacementOptions& opt_;
  ProximityGrid grid_;
  TraceOptions trace_opt_;
  FaceData<double> face_h_;
  const FaceData<Vec3>& face_n_;
  std::priority_queue<Seed> queue_;
  std::optional<SideSeedWalks> walks_;  // during run()
  std::uint64_t order_ = 0;
  double h_median_ = 0;
  std::vector<FlowLine> lines_;
};

}  // namespace

FlowNet place_flow_lines(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1,
                         const VertexData<double>& h1, const VertexData<double>& h2,
                         const CriticalSeeds& critical, const PlacementOptions& options,
                         PlacementStats* stats) {
  HQUAD_ASSERT(
      u.size() == mesh.num_vertices() && h1.size() == mesh.num_vertices() && h2.size() == mesh.num_vertices(),
      "place_flow_lines: per-vertex data of the wrong size");
  FlowNet net;
  // The isolines' placer (smoothed normals, per-face spacing, the grid's
  // size) needs nothing of the gradient lines: it is set up on another core
  // while they are placed.
  const FaceData<Vec3> face_n = smoothed_face_normals(mesh);
  std::optional<FamilyPlacer> iso;
  tbb::task_group setup;
  setup.run([&] { iso.emplace(mesh, u, g1, h2, face_n, Family::Isoline, options); });
  try {
    FamilyPlacer gradient(mesh, u, g1, h1, face_n, Family::Gradient, options);
    net.gradient = gradient.run(critical, nullptr, stats);
  } catch (...) {
    try {
      setup.wait();
    } catch (...) {
    }
    throw;
  }
  setup.wait();
  net.isolines = iso->run(critical, &net.gradient, stats);
  return net;
}

}  // namespace hquad
