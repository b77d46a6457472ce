#include "hquad/extract/flow_graph_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "hquad/errors.h"
#include "hquad/trace/proximity_grid.h"

namespace hquad::flow_graph_internal {

void GraphBuilder::index_features() {
  he_chain_.assign(m_.num_halfedges(), kInvalid);
  he_index_.assign(m_.num_halfedges(), kInvalid);
  he_forward_.assign(m_.num_halfedges(), 0);
  is_corner_.assign(m_.num_vertices(), 0);
  for (Index v : feat_->corners) is_corner_[v] = 1;
  chain_nodes_.resize(feat_->chains.size());
  for (Index c = 0; c < feat_->chains.size(); ++c) {
    const auto& cv = feat_->chains[c].vertices;
    const Index n = Index(cv.size());
    for (Index i = 0; i < n; ++i) vertex_feats_[cv[i]].push_back({c, double(i)});
    const Index edges = feat_->chains[c].closed ? n : n - 1;
    for (Index i = 0; i < edges; ++i) {
      const Index a = cv[i], b = cv[(i + 1) % n];
      Index h = kInvalid;
      m_.for_each_outgoing(a, [&](Index x) {
        if (m_.to(x) == b) h = x;
      });
      if (h == kInvalid) continue;  // not an edge: the skeleton is inconsistent; leave the chain gap
      for (Index x : {h, m_.twin(h)}) {
        if (x == kInvalid) continue;
        he_chain_[x] = c;
        he_index_[x] = i;
        he_forward_[x] = x == h;
      }
    }
  }
}

bool GraphBuilder::on_feature(const SurfacePoint& sp) const {
  if (sp.kind == SurfacePoint::Kind::Vertex) return vertex_feats_.count(sp.element) > 0;
  if (sp.kind == SurfacePoint::Kind::Edge) return he_chain_[sp.element] != kInvalid;
  return false;
}

void GraphBuilder::register_feature(Index n) {
  const SurfacePoint& sp = nodes_[n].sp;
  if (sp.kind == SurfacePoint::Kind::Vertex) {
    for (const auto& [c, param] : vertex_feats_.at(sp.element)) chain_nodes_[c].push_back({param, n});
    if (is_corner_[sp.element]) nodes_[n].corner = true;
    return;
  }
  const Index h = sp.element;
  const double t = he_forward_[h] ? sp.t : 1.0 - sp.t;
  chain_nodes_[he_chain_[h]].push_back({double(he_index_[h]) + t, n});
}

bool GraphBuilder::on_segment(const SurfacePoint& a, const SurfacePoint& b, const SurfacePoint& x) const {
  if (x.kind != SurfacePoint::Kind::Edge) return false;
  for (const SurfacePoint* p : {&a, &b})
    if (p->kind == SurfacePoint::Kind::Edge && p->element == x.element) return true;
  if (a.kind == SurfacePoint::Kind::Vertex && b.kind == SurfacePoint::Kind::Vertex) {
    const Index u = m_.from(x.element), w = m_.to(x.element);
    return (a.element == u && b.element == w) || (a.element == w && b.element == u);
  }
  const SurfacePoint* v = a.kind == SurfacePoint::Kind::Vertex ? &a : &b;
  const SurfacePoint* e = a.kind == SurfacePoint::Kind::Edge ? &a : &b;
  return v->kind == SurfacePoint::Kind::Vertex && e->kind == SurfacePoint::Kind::Edge && e->element == x.element &&
         (m_.from(x.element) == v->element || m_.to(x.element) == v->element);
}

bool GraphBuilder::along_chain(const SurfacePoint& p, const SurfacePoint& q) const {
  using K = SurfacePoint::Kind;
  if (p.kind == K::Vertex && q.kind == K::Vertex) {
    bool along = false;
    m_.for_each_outgoing(p.element, [&](Index h) { along = along || (m_.to(h) == q.element && he_chain_[h] != kInvalid); });
    if (!along)
      m_.for_each_outgoing(q.element, [&](Index h) { along = along || (m_.to(h) == p.element && he_chain_[h] != kInvalid); });
    return along;
  }
  if (p.kind == K::Edge && q.kind == K::Edge) return p.element == q.element && he_chain_[p.element] != kInvalid;
  if (p.kind == K::Vertex && q.kind == K::Edge) return along_chain(q, p);
  if (p.kind == K::Edge && q.kind == K::Vertex)
    return he_chain_[p.element] != kInvalid && (m_.from(p.element) == q.element || m_.to(p.element) == q.element);
  return false;
}

void GraphBuilder::add_feature_nodes() {
  for (int fam = 0; fam < 2; ++fam) {
    const auto& lines = fam == 0 ? net_.gradient : net_.isolines;
    auto& lists = fam == 0 ? grad_nodes_ : iso_nodes_;
    for (Index li = 0; li < lines.size(); ++li) {
      const FlowLine& l = lines[li];
      const std::size_t n = l.closed ? l.points.size() - 1 : l.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const SurfacePoint& p = l.points[i];
        if (!on_feature(p)) continue;
        lists[li].push_back({double(i), shared_node(p, NodeKind::Feature)});
      }
    }
  }
}

double GraphBuilder::chain_angle(Index c, Index node, double param, bool forward) {
  const auto& cv = feat_->chains[c].vertices;
  const Index n = Index(cv.size());
  const SurfacePoint& sp = nodes_[node].sp;
  if (sp.kind == SurfacePoint::Kind::Vertex) {
    const Index i = Index(std::lround(param)) % n;
    const Index w = forward ? cv[(i + 1) % n] : cv[(i + n - 1) % n];
    return angles_.edge_at_vertex(sp.element, w);
  }
  const Index h = sp.element;  // canonical halfedge of a chain edge cv[i] -> cv[i+1] (or reversed)
  const bool along = he_forward_[h] != 0;
  return (forward == along) ? 0.0 : kPi;
}

void GraphBuilder::add_feature_edges() {
  // Node pairs already joined, by a dart between them.
  std::map<std::pair<Index, Index>, Index> joined;
  for (Index d = 0; d < darts_.size(); ++d) {
    const Index a = darts_[d].tail, b = darts_[darts_[d].twin].tail;
    joined.emplace(std::make_pair(std::min(a, b), std::max(a, b)), d);
  }
  const double tol = opt_.feature_deviation * m_.bbox_diagonal();
  for (Index c = 0; c < feat_->chains.size(); ++c) {
    const FeatureChain& chain = feat_->chains[c];
    const auto& cv = chain.vertices;
    const Index n = Index(cv.size());
    if (n < 2) continue;
    const bool closed = chain.closed;
    if (!closed) {
      shared_node(SurfacePoint::at_vertex(cv.front()), NodeKind::Feature);
      shared_node(SurfacePoint::at_vertex(cv.back()), NodeKind::Feature);
    } else if (chain_nodes_[c].size() < 3) {
      for (int j = 0; j < 3; ++j) shared_node(SurfacePoint::at_vertex(cv[(std::size_t(j) * n) / 3]), NodeKind::Feature);
    }
    auto sort_list = [&] {
      auto& list = chain_nodes_[c];
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end(), [](auto& x, auto& y) { return x.second == y.second; }),
                 list.end());
    };
    sort_list();
    // Arc length at each chain vertex (one more entry closing a loop).
    std::vector<double> arc(n + 1, 0);
    for (Index i = 0; i + 1 <= n; ++i) {
      const Index a = cv[i], b = cv[(i + 1) % n];
      arc[i + 1] = arc[i] + (i + 1 < n || closed ? (m_.position(b) - m_.position(a)).norm() : 0.0);
    }
    // Extra nodes at chain vertices where the straight output edge between
    // two nodes would leave the chain, or where nodes are far apart.
    std::vector<Index> extra;
    const auto list = chain_nodes_[c];
    const std::size_t k = list.size();
    const std::size_t spans = closed ? k : (k == 0 ? 0 : k - 1);
    for (std::size_t s = 0; s < spans; ++s) {
      const double p0 = list[s].first;
      double p1 = list[(s + 1) % k].first;
      if (closed && (s + 1 == k || p1 <= p0)) p1 += n;
      refine_span(c, p0, nodes_[list[s].second].sp.position(m_), p1,
                  nodes_[list[(s + 1) % k].second].sp.position(m_), arc, tol, extra, 0);
    }
    for (Index j : extra) shared_node(SurfacePoint::at_vertex(cv[j % n]), NodeKind::Feature);
    sort_list();
    const auto& all = chain_nodes_[c];
    const std::size_t ka = all.size();
    if (ka < 2) continue;
    const std::size_t edges = closed ? ka : ka - 1;
    for (std::size_t s = 0; s < edges; ++s) {
      const auto& [pa, a] = all[s];
      const auto& [pb, b] = all[(s + 1) % ka];
      if (a == b) continue;
      const auto [it, fresh] = joined.emplace(std::make_pair(std::min(a, b), std::max(a, b)), Index(darts_.size()));
      if (!fresh) {
        // A line already runs from one chain node to the next: it is the
        // chain's output edge.
        darts_[it->second].chain = darts_[darts_[it->second].twin].chain = true;
        continue;
      }
      add_edge(a, chain_angle(c, a, pa, true), b, chain_angle(c, b, pb, false));
      darts_[darts_.size() - 1].chain = darts_[darts_.size() - 2].chain = true;
    }
  }
}

double GraphBuilder::chain_span_deviation(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1) const {
  const auto& cv = feat_->chains[c].vertices;
  const Index n = Index(cv.size());
  if (feat_->chains[c].closed && p1 <= p0) p1 += n;
  double worst = 0;
  for (Index j = Index(std::floor(p0)) + 1; double(j) < p1; ++j)
    worst = std::max(worst, point_segment_distance(m_.position(cv[j % n]), x0, x1));
  return worst;
}

void GraphBuilder::refine_span(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1,
                               const std::vector<double>& arc, double tol, std::vector<Index>& out, int depth) {
  const auto& cv = feat_->chains[c].vertices;
  const Index n = Index(cv.size());
  const Index j0 = Index(std::floor(p0)) + 1, j1 = Index(std::ceil(p1)) - 1;
  if (j1 < j0 || depth > 40) return;
  Index best = kInvalid;
  double best_dist = tol;
  for (Index j = j0; j <= j1; ++j) {
    const double dist = point_segment_distance(m_.position(cv[j % n]), x0, x1);
    if (dist > best_dist) {
      best_dist = dist;
      best = j;
    }
  }
  if (best == kInvalid) {
    auto arc_at = [&](double p) {
      const double total = arc[n];
      double base = 0;
      if (p >= n) {
        p -= n;
        base = total;
      }
      const Index i = std::min<Index>(n - 1, Index(p));
      return base + arc[i] + (p - i) * (arc[i + 1] - arc[i]);
    };
    const double a0 = arc_at(p0), a1 = arc_at(p1);
    const double gap = opt_.feature_gap * h_[cv[j0 % n]];
    if (a1 - a0 <= gap) return;
    // The chain vertex nearest the middle of the span.
    const double mid = 0.5 * (a0 + a1);
    double best_off = std::numeric_limits<double>::infinity();
    for (Index j = j0; j <= j1; ++j) {
      const double off = std::abs(arc_at(double(j)) - mid);
      if (off < best_off) {
        best_off = off;
        best = j;
      }
    }
  }
  out.push_back(best);
  const Vec3 xb = m_.position(cv[best % n]);
  refine_span(c, p0, x0, double(best), xb, arc, tol, out, depth + 1);
  refine_span(c, double(best), xb, p1, x1, arc, tol, out, depth + 1);
}

int GraphBuilder::keep_priority(Index node) const {
  const Node& nd = nodes_[node];
  if (nd.corner) return 4;
  if (nd.kind == NodeKind::Boundary) return 3;
  if (nd.kind == NodeKind::Critical || nd.kind == NodeKind::Flat) return 2;
  if (nd.kind == NodeKind::Feature) return 1;
  return 0;
}

bool GraphBuilder::contract(Index dab, std::vector<std::vector<Index>>& at) {
  const Index dba = darts_[dab].twin;
  const Index a = darts_[dab].tail, b = darts_[dba].tail;
  auto rotation = [&](Index node) {
    auto& list = at[node];
    list.erase(std::remove_if(list.begin(), list.end(), [&](Index d) { return !darts_[d].alive || darts_[d].tail != node; }),
               list.end());
    std::sort(list.begin(), list.end(),
              [&](Index x, Index y) { return rotation_less(x, y); });
    return list;
  };
  const std::vector<Index> ra = rotation(a), rb = rotation(b);
  const std::size_t pa = std::find(ra.begin(), ra.end(), dab) - ra.begin();
  const std::size_t pb = std::find(rb.begin(), rb.end(), dba) - rb.begin();
  HQUAD_ASSERT(pa < ra.size() && pb < rb.size(), "feature contraction lost a dart");
  auto head = [&](Index d) { return darts_[darts_[d].twin].tail; };
  auto next_to = [](const std::vector<Index>& r, std::size_t p, Index x, const auto& hd) {
    const std::size_t n = r.size();
    return hd(r[(p + 1) % n]) == x || hd(r[(p + n - 1) % n]) == x;
  };
  const std::size_t nb = rb.size(), na = ra.size();
  for (std::size_t k = 0; k < nb; ++k) {
    const Index d = rb[k];
    if (d == dba) continue;
    const Index x = head(d);
    if (x == a) {
      // A second edge between a and b: fine when the two bound an empty
      // digon (it becomes an empty loop, removed with the 1-gons).
      const bool beside_b = rb[(pb + 1) % nb] == d || rb[(pb + nb - 1) % nb] == d;
      const Index t = darts_[d].twin;
      const bool beside_a = ra[(pa + 1) % na] == t || ra[(pa + na - 1) % na] == t;
      if (!(beside_a && beside_b)) return false;
      continue;
    }
    const bool shared = std::any_of(ra.begin(), ra.end(), [&](Index e) { return head(e) == x; });
    if (shared && !(next_to(rb, pb, x, head) && next_to(ra, pa, x, head))) return false;
  }
  std::vector<Index> order(ra.begin(), ra.begin() + long(pa));
  for (std::size_t k = 1; k < rb.size(); ++k) order.push_back(rb[(pb + k) % rb.size()]);
  order.insert(order.end(), ra.begin() + long(pa) + 1, ra.end());
  for (std::size_t k = 0; k < order.size(); ++k) {
    darts_[order[k]].tail = a;
    darts_[order[k]].angle = double(k);
  }
  darts_[dab].alive = darts_[dba].alive = false;
  nodes_[b].alive = false;
  at[a] = order;
  at[b].clear();
  merged_into_[b] = a;
  return true;
}

Index GraphBuilder::representative(Index n) const {
  while (merged_into_[n] != kInvalid) n = merged_into_[n];
  return n;
}

Index GraphBuilder::dart_between(const std::vector<std::vector<Index>>& at, Index a, Index b) const {
  for (Index d : at[a])
    if (darts_[d].alive && darts_[d].tail == a && darts_[darts_[d].twin].tail == b) return d;
  return kInvalid;
}

void GraphBuilder::contract_near_features(ExtractStats& st) {
  merged_into_.assign(nodes_.size(), kInvalid);
  auto at = darts_at();
  // Chain nodes closer than a fraction of h become one (a line crossing a
  // chain at a corner, or an isoline zig-zagging across a chain it follows).
  for (Index c = 0; c < feat_->chains.size(); ++c) {
    const auto& list = chain_nodes_[c];
    for (std::size_t s = 0; s + 1 < list.size() + (feat_->chains[c].closed ? 1 : 0); ++s) {
      const Index a = representative(list[s].second), b = representative(list[(s + 1) % list.size()].second);
      if (a == b || !nodes_[a].alive || !nodes_[b].alive) continue;
      const double limit = opt_.feature_merge * std::min(h_at(a), h_at(b));
      if ((nodes_[a].sp.position(m_) - nodes_[b].sp.position(m_)).norm() >= limit) continue;
      const int qa = keep_priority(a), qb = keep_priority(b);
      if (qa == 4 && qb == 4) continue;  // two corners both stay
      const Index keep = qb > qa ? b : a, drop = keep == a ? b : a;
      // The node beyond the dropped one must still be reachable by a
      // straight edge that follows the chain (the extra nodes refine_span
      // added are there because it would not).
      {
        const std::size_t ls = list.size();
        const bool closed = feat_->chains[c].closed;
        const bool forward = keep == a;  // the dropped node is after the kept one
        const std::size_t si = forward ? s + 2 : s + ls - 1;
        if (closed || (forward ? s + 2 < ls : s >= 1)) {
          const auto& other = list[si % ls];
          const Index on = representative(other.second);
          const double pk = forward ? list[s].first : list[(s + 1) % ls].first;
          const Vec3 xk = nodes_[keep].sp.position(m_), xo = nodes_[on].sp.position(m_);
          const double dev = forward ? chain_span_deviation(c, pk, xk, other.first, xo)
                                     : chain_span_deviation(c, other.first, xo, pk, xk);
          if (dev > opt_.feature_deviation * m_.bbox_diagonal()) continue;
        }
      }
      const Index d = dart_between(at, keep, drop);
      if (d == kInvalid || !contract(d, at)) continue;
      ++st.feature_contractions;
    }
  }
  // A crossing next to a feature node, closer than a fraction of h: its
  // lines are bent into the feature node instead of leaving a sliver.
  for (Index n = 0; n < nodes_.size(); ++n) {
    if (!nodes_[n].alive || nodes_[n].kind != NodeKind::Crossing) continue;
    const Vec3 p = nodes_[n].sp.position(m_);
    Index best = kInvalid;
    double best_dist = std::numeric_limits<double>::infinity();
    for (Index d : at[n]) {
      if (!darts_[d].alive || darts_[d].tail != n) continue;
      const Index x = darts_[darts_[d].twin].tail;
      if (x == n || !nodes_[x].alive || !on_feature(nodes_[x].sp)) continue;
      const double dist = (nodes_[x].sp.position(m_) - p).norm();
      if (dist < opt_.feature_contract * h_at(x) && dist < best_dist) {
        best_dist = dist;
        best = darts_[d].twin;
      }
    }
    if (best == kInvalid || !contract(best, at)) continue;
    ++st.feature_contractions;
  }
}

}  // namespace hquad::flow_graph_internal
