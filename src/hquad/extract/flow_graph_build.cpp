#include "hquad/extract/flow_graph_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <utility>
#include <vector>

#include "hquad/errors.h"

namespace hquad::flow_graph_internal {

Index GraphBuilder::new_node(const SurfacePoint& sp, NodeKind kind) {
  nodes_.push_back({sp, kind, false, true, false});
  return Index(nodes_.size() - 1);
}

bool GraphBuilder::on_boundary(const SurfacePoint& sp) const {
  if (sp.kind == SurfacePoint::Kind::Vertex) return m_.is_boundary_vertex(sp.element);
  if (sp.kind == SurfacePoint::Kind::Edge) return m_.twin(sp.element) == kInvalid;
  return false;
}

Index GraphBuilder::shared_node(const SurfacePoint& sp, NodeKind kind) {
  std::uint64_t tb;
  std::memcpy(&tb, &sp.t, sizeof tb);
  const auto key = std::make_tuple(int(sp.kind), sp.element, sp.kind == SurfacePoint::Kind::Edge ? tb : 0);
  auto it = shared_.find(key);
  if (it != shared_.end()) return it->second;
  // A point of the boundary is a boundary node whatever put it there (a line
  // end, a feature corner), so the boundary polyline passes through it.
  const bool boundary = on_boundary(sp);
  const Index n = new_node(sp, boundary ? NodeKind::Boundary : kind);
  shared_.emplace(key, n);
  if (boundary) {
    register_boundary(n);
    if (rims_built_ && opt_.splice_rim_corners) splice_into_rim(n);
  }
  if (kind == NodeKind::Flat) register_flat(n);
  if (feat_ && on_feature(sp)) register_feature(n);
  return n;
}

void GraphBuilder::register_boundary(Index n) {
  const SurfacePoint& sp = nodes_[n].sp;
  Index he;
  double t = 0;
  if (sp.kind == SurfacePoint::Kind::Vertex) he = m_.vertex_halfedge(sp.element);
  else {
    he = sp.element;
    t = sp.t;
  }
  const Index l = loop_of_he_[he];
  HQUAD_ASSERT(l != kInvalid, "boundary node off the boundary");
  loop_nodes_[l].push_back({double(index_in_loop_[he]) + t, n});
  loop_param_.emplace(n, loop_nodes_[l].back().first);
}

void GraphBuilder::splice_into_rim(Index n) {
  // The rim edge whose span along the loop holds n: its backward dart b -> a
  // (hole on its left) with n strictly between a and b.
  const SurfacePoint& sp = nodes_[n].sp;
  const Index he = sp.kind == SurfacePoint::Kind::Vertex ? m_.vertex_halfedge(sp.element) : sp.element;
  const Index l = loop_of_he_[he];
  const double nl = double(m_.boundary_loops()[l].size());
  const double p = loop_param_.at(n);
  // Only this loop's rim edges are looked at, so a splice costs the same
  // whatever the number of loops (issue 12). The spans are disjoint; should
  // two hold n (nodes at one parameter), the one with the first hole dart
  // is taken, as a scan of all darts would.
  Index best = kInvalid;
  for (const Index d : rim_darts_[l]) {
    const Index t = darts_[d].twin;  // d: a -> b forwards, t: b -> a with the hole on its left
    const double pa = loop_param_.at(darts_[d].tail), pb = loop_param_.at(darts_[t].tail);
    const double hi = pb > pa ? pb : pb + nl;  // the span may wrap past the loop's start
    const double q = p > pa ? p : p + nl;
    if (q > pa && q < hi && (best == kInvalid || t < darts_[best].twin)) best = d;
  }
  if (best == kInvalid) return;
  split_rim_edge(best, n);
  rim_darts_[l].push_back(Index(darts_.size()) - 1);  // n -> b, the other half
}

void GraphBuilder::split_rim_edge(Index d, Index n) {
  // d runs a -> b forwards along the loop (the inside of the surface on its
  // left); it becomes a -> n and its twin b -> n, and n gets the two darts
  // back: forwards (angle 0, at a vertex and at an edge point alike) and
  // backwards (a vertex's fan total, pi at an edge point), as
  // add_boundary_edges gives them.
  const Index t = darts_[d].twin;
  const Index x = Index(darts_.size()), y = x + 1;
  const SurfacePoint& sp = nodes_[n].sp;
  const double back = sp.kind == SurfacePoint::Kind::Vertex ? angles_.fan_total(sp.element) : kPi;
  darts_.push_back({n, d, back, true, true});
  darts_.push_back({n, t, 0.0, false, true});
  darts_[d].twin = x;
  darts_[t].twin = y;
}

void GraphBuilder::register_flat(Index n) {
  const SurfacePoint& sp = nodes_[n].sp;
  Index s, k;
  double t = 0;
  if (sp.kind == SurfacePoint::Kind::Vertex) {
    s = flat_id_[sp.element];
    k = flat_index_[sp.element];
  } else {
    const Index a = m_.from(sp.element), b = m_.to(sp.element);
    s = flat_id_[a];
    const Index ka = flat_index_[a], kb = flat_index_[b];
    const Index n_s = Index(flat_sets_[s].size());
    if (kb == (ka + 1) % n_s) {
      k = ka;
      t = sp.t;
    } else {
      k = kb;
      t = 1 - sp.t;
    }
  }
  flat_nodes_[s].push_back({double(k) + t, n});
}

Index GraphBuilder::end_node(const SurfacePoint& sp, StopReason why) {
  if (why != StopReason::ReachedExtremum && why != StopReason::HitBoundary) return kInvalid;
  if (sp.kind == SurfacePoint::Kind::Vertex) {
    const Index v = sp.element;
    if (m_.is_boundary_vertex(v)) return shared_node(sp, NodeKind::Boundary);
    if (critical_[v]) {
      const Index n = shared_node(sp, NodeKind::Critical);
      nodes_[n].kind = NodeKind::Critical;  // it may have been made as a feature node first
      nodes_[n].fan_center = critical_[v] == 1;
      return n;
    }
    if (flat_id_[v] != kInvalid && flat_ok_[flat_id_[v]]) return shared_node(sp, NodeKind::Flat);
    return kInvalid;
  }
  if (sp.kind == SurfacePoint::Kind::Edge) {
    const Index h = sp.element;
    if (m_.twin(h) == kInvalid) return shared_node(sp, NodeKind::Boundary);
    const Index a = m_.from(h), b = m_.to(h);
    if (flat_id_[a] != kInvalid && flat_id_[a] == flat_id_[b] && flat_ok_[flat_id_[a]] && on_flat_edge(a, b))
      return shared_node(sp, NodeKind::Flat);
  }
  return kInvalid;
}

bool GraphBuilder::on_flat_edge(Index a, Index b) const {
  const Index s = flat_id_[a];
  const Index n = Index(flat_sets_[s].size());
  const Index ka = flat_index_[a], kb = flat_index_[b];
  return kb == (ka + 1) % n || ka == (kb + 1) % n;
}

void GraphBuilder::order_flat_sets() {
  flat_index_.assign(m_.num_vertices(), kInvalid);
  flat_ok_.assign(flat_sets_.size(), 0);
  flat_cycle_.assign(flat_sets_.size(), 0);
  for (Index s = 0; s < flat_sets_.size(); ++s) {
    const auto& set = flat_sets_[s];
    if (set.size() < 2) continue;
    // A plateau on the boundary (a constrained boundary loop) is drawn by the boundary itself.
    if (std::any_of(set.begin(), set.end(), [&](Index v) { return m_.is_boundary_vertex(v); })) continue;
    auto nbrs = [&](Index v) {
      std::vector<Index> out;
      auto add = [&](Index w) {
        if (flat_id_[w] == s && u_[w] == u_[v] && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
      };
      m_.for_each_outgoing(v, [&](Index h) {
        add(m_.to(h));
        if (m_.ccw_rotate(h) == kInvalid) add(m_.from(TriMesh::prev(h)));
      });
      return out;
    };
    bool simple = true;
    Index start = set[0];
    int ends = 0;
    for (Index v : set) {
      const auto nb = nbrs(v);
      if (nb.size() > 2 || nb.empty()) simple = false;
      if (nb.size() == 1) {
        ++ends;
        start = v;
      }
    }
    if (!simple || (ends != 0 && ends != 2)) continue;
    std::vector<Index> order{start};
    Index prev = kInvalid, cur = start;
    while (order.size() < set.size()) {
      Index nxt = kInvalid;
      for (Index w : nbrs(cur))
        if (w != prev && (order.size() < 2 || w != order[order.size() - 2])) {
          nxt = w;
          break;
        }
      if (nxt == kInvalid || std::find(order.begin(), order.end(), nxt) != order.end()) break;
      order.push_back(nxt);
      prev = cur;
      cur = nxt;
    }
    if (order.size() != set.size()) continue;
    if (ends == 0) {
      const auto nb = nbrs(order.back());
      if (std::find(nb.begin(), nb.end(), order.front()) == nb.end()) continue;
    }
    flat_sets_[s] = order;
    for (Index k = 0; k < order.size(); ++k) flat_index_[order[k]] = k;
    flat_ok_[s] = 1;
    flat_cycle_[s] = ends == 0;
  }
}

void GraphBuilder::add_crossings() {
  const std::size_t ni = net_.isolines.size();
  // Isoline segments bucketed by face (CSR).
  std::vector<Index> start(m_.num_faces() + 1, 0);
  for (const FlowLine& l : net_.isolines)
    for (Index f : l.faces) ++start[f + 1];
  for (Index f = 0; f < m_.num_faces(); ++f) start[f + 1] += start[f];
  std::vector<std::pair<Index, Index>> seg(start.back());
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index i = 0; i < ni; ++i)
      for (Index j = 0; j < net_.isolines[i].faces.size(); ++j) seg[fill[net_.isolines[i].faces[j]]++] = {i, j};
  }
  grad_nodes_.resize(net_.gradient.size());
  iso_nodes_.resize(ni);
  // u rises strictly along a gradient line, so it meets each level set,
  // and each isoline, once: a second crossing of the same pair is an
  // isoline running over itself where it closed, and would double an edge.
  std::vector<Index> crossed_by(ni, kInvalid);
  for (Index gi = 0; gi < net_.gradient.size(); ++gi) {
    const FlowLine& g = net_.gradient[gi];
    for (Index k = 0; k < g.faces.size(); ++k) {
      const Index f = g.faces[k];
      const double ua = g.u[k], ub = g.u[k + 1];
      for (Index q = start[f]; q < start[f + 1]; ++q) {
        const auto [ii, j] = seg[q];
        const FlowLine& iso = net_.isolines[ii];
        const double c = iso.level;
        if ((ua >= c) == (ub >= c)) continue;
        if (crossed_by[ii] == gi) continue;
        crossed_by[ii] = gi;
        // Strictly inside both segments: a crossing never ties in order with
        // a node at a segment end (a feature node the line passes through).
        constexpr double inside = 1e-7;
        const double s = std::clamp((c - ua) / (ub - ua), inside, 1.0 - inside);
        const Vec3 b = (1 - s) * g.points[k].bary_in(m_, f) + s * g.points[k + 1].bary_in(m_, f);
        const SurfacePoint sp = SurfacePoint::in_face(f, b);
        const Vec3 p = sp.position(m_);
        const Vec3 A = iso.points[j].position(m_), B = iso.points[j + 1].position(m_);
        const double len2 = (B - A).squaredNorm();
        const double r = len2 > 0 ? std::clamp((p - A).dot(B - A) / len2, inside, 1.0 - inside) : 0.5;
        // A gradient segment running along a feature chain meets the
        // isoline where the isoline crosses the chain: at the isoline's own
        // feature node, so the chain, the gradient line and the isoline
        // share that node instead of overlapping.
        if (feat_ && along_chain(g.points[k], g.points[k + 1])) {
          const std::size_t end = on_segment(g.points[k], g.points[k + 1], iso.points[j]) ? j
                                  : on_segment(g.points[k], g.points[k + 1], iso.points[j + 1]) ? j + 1
                                                                                               : std::size_t(-1);
          if (end != std::size_t(-1)) {
            const Index n = shared_node(iso.points[end], NodeKind::Feature);
            grad_nodes_[gi].push_back({double(k) + s, n});
            iso_nodes_[ii].push_back({double(end), n});
            ++crossings_;
            continue;
          }
        }
        const Index n = new_node(sp, NodeKind::Crossing);
        grad_nodes_[gi].push_back({double(k) + s, n});
        iso_nodes_[ii].push_back({double(j) + r, n});
        iso_plus_.emplace(n, (B - A).dot(g2_[f]) > 0);
        ++crossings_;
      }
    }
  }
}

void GraphBuilder::add_line_ends() {
  for (Index gi = 0; gi < net_.gradient.size(); ++gi) {
    const FlowLine& g = net_.gradient[gi];
    // A line that crosses nothing adds no edge: its ends would only be
    // corners without a line on a boundary or plateau.
    if (grad_nodes_[gi].empty() && !(g.start_reason == StopReason::ReachedExtremum &&
                                     g.end_reason == StopReason::ReachedExtremum))
      continue;
    const Index a = end_node(g.points.front(), g.start_reason);
    const Index b = end_node(g.points.back(), g.end_reason);
    if (a != kInvalid) grad_nodes_[gi].push_back({-1.0, a});
    if (b != kInvalid && b != a) grad_nodes_[gi].push_back({double(g.points.size()), b});
    ends_ += (a != kInvalid) + (b != kInvalid);
  }
  for (Index ii = 0; ii < net_.isolines.size(); ++ii) {
    const FlowLine& l = net_.isolines[ii];
    if (l.closed || iso_nodes_[ii].empty()) continue;
    const Index a = end_node(l.points.front(), l.start_reason);
    const Index b = end_node(l.points.back(), l.end_reason);
    if (a != kInvalid) iso_nodes_[ii].push_back({-1.0, a});
    if (b != kInvalid && b != a) iso_nodes_[ii].push_back({double(l.points.size()), b});
    ends_ += (a != kInvalid) + (b != kInvalid);
  }
}

std::pair<Index, Vec3> GraphBuilder::line_end_direction(const FlowLine& l, bool at_start) const {
  const std::size_t n = l.points.size();
  if (at_start) {
    const Vec3 p0 = l.points[0].position(m_);
    for (std::size_t i = 1; i < n; ++i) {
      const Vec3 d = l.points[i].position(m_) - p0;
      if (d.squaredNorm() > 0) return {l.faces[i - 1], d};
    }
    return {l.faces.empty() ? kInvalid : l.faces[0], Vec3::Zero()};
  }
  const Vec3 pn = l.points[n - 1].position(m_);
  for (std::size_t i = n - 1; i-- > 0;) {
    const Vec3 d = l.points[i].position(m_) - pn;
    if (d.squaredNorm() > 0) return {l.faces[i], d};
  }
  return {l.faces.empty() ? kInvalid : l.faces.back(), Vec3::Zero()};
}

std::pair<Index, Vec3> GraphBuilder::line_direction_at(const FlowLine& l, std::size_t i, bool forward) const {
  const std::size_t n = l.points.size();
  const Vec3 p = l.points[i].position(m_);
  if (forward) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = l.points[j].position(m_) - p;
      if (d.squaredNorm() > 0) return {l.faces[j - 1], d};
    }
    return {i < l.faces.size() ? l.faces[i] : kInvalid, Vec3::Zero()};
  }
  if (i == 0 && l.closed) i = n - 1;
  for (std::size_t j = i; j-- > 0;) {
    const Vec3 d = l.points[j].position(m_) - p;
    if (d.squaredNorm() > 0) return {l.faces[j], d};
  }
  return {i > 0 ? l.faces[i - 1] : kInvalid, Vec3::Zero()};
}

double GraphBuilder::angle_of(Index node, Index face, const Vec3& d) {
  const SurfacePoint& sp = nodes_[node].sp;
  if (sp.kind == SurfacePoint::Kind::Vertex) return angles_.at_vertex(sp.element, face, d);
  if (sp.kind == SurfacePoint::Kind::Edge) return angles_.at_edge(sp.element, face, d);
  return 0.0;
}

void GraphBuilder::add_edge(Index a, double angle_a, Index b, double angle_b, bool hole_ab, bool hole_ba) {
  const Index d0 = Index(darts_.size());
  darts_.push_back({a, d0 + 1, angle_a, hole_ab, true});
  darts_.push_back({b, d0, angle_b, hole_ba, true});
}

void GraphBuilder::add_line_edges() {
  for (int fam = 0; fam < 2; ++fam) {
    const auto& lines = fam == 0 ? net_.gradient : net_.isolines;
    auto& lists = fam == 0 ? grad_nodes_ : iso_nodes_;
    for (Index li = 0; li < lines.size(); ++li) {
      auto& list = lists[li];
      std::sort(list.begin(), list.end());
      // One node met twice in a row (a line end that is also a feature
      // node, a crossing shared with a chain) is one stop of the line.
      list.erase(std::unique(list.begin(), list.end(), [](auto& x, auto& y) { return x.second == y.second; }),
                 list.end());
      const FlowLine& l = lines[li];
      if (l.closed)
        while (list.size() > 1 && list.back().second == list.front().second) list.pop_back();
      // Angle of the dart leaving node n along the line, forwards or backwards.
      auto dart_angle = [&](Index n, double param, bool forward) {
        if (nodes_[n].kind == NodeKind::Crossing) {
          if (fam == 0) return forward ? 0.0 : 2.0;
          const bool plus = iso_plus_.at(n);
          return (forward == plus) ? 1.0 : 3.0;
        }
        if (param < 0 || param >= double(l.points.size())) {
          const auto [face, d] = line_end_direction(l, param < 0);
          return face == kInvalid ? 0.0 : angle_of(n, face, d);
        }
        // A node the line passes through: a feature node at one of its
        // points, or inside segment k where the segment runs along a chain.
        const std::size_t k = std::size_t(param);
        if (double(k) != param && k + 1 < l.points.size()) {
          const Vec3 d = l.points[k + 1].position(m_) - l.points[k].position(m_);
          return angle_of(n, l.faces[k], forward ? d : Vec3(-d));
        }
        const auto [face, d] = line_direction_at(l, k, forward);
        return face == kInvalid ? 0.0 : angle_of(n, face, d);
      };
      const std::size_t k = list.size();
      // A closed isoline crossed by fewer than three lines (typically a small
      // loop close to an extremum) cannot bound proper polygons: leave it out,
      // so the fan is built on the next isoline out.
      if (fam == 1 && l.closed && k < 3) continue;
      const std::size_t first_dart = darts_.size();
      for (std::size_t i = 0; i + 1 < k; ++i) {
        if (list[i].second == list[i + 1].second) continue;  // a line end that is also a feature node
        add_edge(list[i].second, dart_angle(list[i].second, list[i].first, true), list[i + 1].second,
                 dart_angle(list[i + 1].second, list[i + 1].first, false));
      }
      if (l.closed && k >= 2 && list[k - 1].second != list[0].second)
        add_edge(list[k - 1].second, dart_angle(list[k - 1].second, list[k - 1].first, true), list[0].second,
                 dart_angle(list[0].second, list[0].first, false));
      if (fam == 1 && l.closed)
        for (std::size_t d = first_dart; d < darts_.size(); ++d) darts_[d].ring = li;
    }
  }
}

void GraphBuilder::add_boundary_edges() {
  for (Index l = 0; l < m_.boundary_loops().size(); ++l) {
    const auto& loop = m_.boundary_loops()[l];
    const Index n = Index(loop.size());
    auto& list = loop_nodes_[l];
    // Arc length along the loop at each vertex, to spot long node-free stretches.
    std::vector<double> arc(n + 1, 0);
    for (Index k = 0; k < n; ++k)
      arc[k + 1] = arc[k] + (m_.position(m_.to(loop[k])) - m_.position(m_.from(loop[k]))).norm();
    auto arc_at = [&](double param) {
      const Index k = std::min<Index>(n - 1, Index(param));
      return arc[k] + (param - k) * (arc[k + 1] - arc[k]);
    };
    std::sort(list.begin(), list.end());
    std::vector<std::pair<double, Index>> extra;
    if (list.size() < 3) {
      // A loop that no line reaches still needs corners: three evenly spaced vertices.
      for (int j = 0; j < 3; ++j) {
        const Index k = Index((std::size_t(j) * n) / 3);
        extra.push_back({double(k), kInvalid});
      }
    }
    if (!list.empty()) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const double p0 = list[i].first;
        const double p1 = i + 1 < list.size() ? list[i + 1].first : list[0].first + n;
        const double a0 = arc_at(p0), a1 = (p1 >= n ? arc[n] + arc_at(p1 - n) : arc_at(p1));
        const Index v = m_.from(loop[std::min<Index>(n - 1, Index(p0))]);
        const double gap = opt_.boundary_gap * h_[v];
        if (a1 - a0 <= gap) continue;
        const int pieces = int(std::ceil((a1 - a0) / gap));
        for (int j = 1; j < pieces; ++j) {
          const double target = a0 + (a1 - a0) * j / pieces;
          // The loop vertex nearest the target arc length.
          const double t = target >= arc[n] ? target - arc[n] : target;
          const Index k = Index(std::upper_bound(arc.begin(), arc.end(), t) - arc.begin()) - 1;
          extra.push_back({double(std::min<Index>(k, n - 1)), kInvalid});
        }
      }
    }
    for (auto& e : extra) {
      const Index v = m_.from(loop[Index(e.first)]);
      const Index node = shared_node(SurfacePoint::at_vertex(v), NodeKind::Boundary);  // registers itself
      (void)node;
    }
    auto& all = loop_nodes_[l];
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end(), [](auto& a, auto& b) { return a.second == b.second; }), all.end());
    const std::size_t k = all.size();
    if (k < 2) continue;
    // Along the boundary the forward direction is angle 0 at vertex and
    // edge nodes alike (a vertex's fan starts at its outgoing boundary edge).
    auto bwd_angle = [&](Index node) {
      const SurfacePoint& sp = nodes_[node].sp;
      return sp.kind == SurfacePoint::Kind::Vertex ? angles_.fan_total(sp.element) : kPi;
    };
    for (std::size_t i = 0; i < k; ++i) {
      const Index a = all[i].second, b = all[(i + 1) % k].second;
      rim_darts_[l].push_back(Index(darts_.size()));
      add_edge(a, 0.0, b, bwd_angle(b), false, true);
    }
  }
  rims_built_ = true;
}

void GraphBuilder::add_flat_edges() {
  for (Index s = 0; s < flat_sets_.size(); ++s) {
    if (!flat_ok_[s]) continue;
    const auto& order = flat_sets_[s];
    const Index n = Index(order.size());
    auto& list = flat_nodes_[s];
    // Corners: both ends of an open plateau, and three vertices of a closed one at least.
    if (!flat_cycle_[s]) {
      shared_node(SurfacePoint::at_vertex(order.front()), NodeKind::Flat);
      shared_node(SurfacePoint::at_vertex(order.back()), NodeKind::Flat);
    } else if (list.size() < 3) {
      for (int j = 0; j < 3; ++j) shared_node(SurfacePoint::at_vertex(order[(std::size_t(j) * n) / 3]), NodeKind::Flat);
    }
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end(), [](auto& a, auto& b) { return a.second == b.second; }),
               list.end());
    const std::size_t k = list.size();
    if (k < 2) continue;
    // Direction from a node towards the next plateau vertex (forward) or the previous one.
    auto angle = [&](Index node, double param, bool forward) {
      const SurfacePoint& sp = nodes_[node].sp;
      const Index idx = Index(param);
      if (sp.kind == SurfacePoint::Kind::Vertex) {
        const Index v = sp.element;
        const Index w = forward ? order[(idx + 1) % n] : order[(idx + n - 1) % n];
        return angles_.edge_at_vertex(v, w);
      }
      const Index h = sp.element;  // canonical; the plateau edge is order[idx] -> order[idx+1]
      const bool along = m_.from(h) == order[idx];
      return (forward == along) ? 0.0 : kPi;
    };
    const std::size_t edges = flat_cycle_[s] ? k : k - 1;
    for (std::size_t i = 0; i < edges; ++i) {
      const auto& a = list[i];
      const auto& b = list[(i + 1) % k];
      add_edge(a.second, angle(a.second, a.first, true), b.second, angle(b.second, b.first, false));
    }
  }
}

}  // namespace hquad::flow_graph_internal
