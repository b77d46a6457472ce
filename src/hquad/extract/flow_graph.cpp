#include "hquad/extract/flow_graph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "hquad/errors.h"
#include "hquad/mesh/union_find.h"
#include "hquad/trace/proximity_grid.h"

namespace hquad {

namespace {

constexpr double kPi = 3.14159265358979323846;

enum class NodeKind : std::uint8_t { Crossing, Critical, Boundary, Flat, Feature };

struct Node {
  SurfacePoint sp;
  NodeKind kind = NodeKind::Crossing;
  bool fan_center = false;  // a point extremum: faces around it become fans
  bool alive = true;
  bool corner = false;      // a feature corner: always an output vertex
};

struct Dart {
  Index tail = kInvalid;
  Index twin = kInvalid;
  double angle = 0;   // position in the CCW order around the tail node
  bool hole = false;  // runs along a boundary with the outside of the surface on its left
  bool alive = true;
  bool chain = false;  // runs along a feature chain
};

// Angles of directions in the tangent plane of a vertex or edge point, in a
// frame unfolded around the point, so darts can be put in CCW order.
class Angles {
 public:
  explicit Angles(const TriMesh& m) : m_(m) {}

  double at_vertex(Index v, Index face, const Vec3& d) {
    const Fan& fan = fan_of(v);
    for (std::size_t k = 0; k < fan.he.size(); ++k) {
      if (TriMesh::face_of(fan.he[k]) != face) continue;
      const Vec3 e = m_.position(m_.to(fan.he[k])) - m_.position(v);
      const double a = std::atan2(e.cross(d).dot(m_.face_normal(face)), e.dot(d));
      // Strictly inside the face's sector: a line never ties with a dart
      // running along a mesh edge (a boundary or feature chain).
      const double sector = fan.theta[k + 1] - fan.theta[k];
      return fan.theta[k] + std::clamp(a, 1e-6 * sector, (1 - 1e-6) * sector);
    }
    return 0.0;  // the face does not touch v: cannot happen for segments leaving v
  }

  // Angle of the edge from v towards its neighbour w.
  double edge_at_vertex(Index v, Index w) {
    const Fan& fan = fan_of(v);
    for (std::size_t k = 0; k < fan.he.size(); ++k)
      if (m_.to(fan.he[k]) == w) return fan.theta[k];
    return fan.theta.back();  // the incoming boundary edge closes an open fan
  }

  double fan_total(Index v) { return fan_of(v).theta.back(); }

  // At an edge point of canonical halfedge h: face(h) spans (0, pi), the twin
  // face (pi, 2 pi); the edge direction from(h)->to(h) is 0.
  double at_edge(Index h, Index face, const Vec3& d) const {
    const Vec3 x = (m_.position(m_.to(h)) - m_.position(m_.from(h))).normalized();
    // Strictly inside (0, pi) or (pi, 2 pi): lines cross the edge, they never
    // run along it like a boundary or feature chain dart (angles 0 and pi).
    constexpr double eps = 1e-6;
    double a = std::atan2(x.cross(d).dot(m_.face_normal(face)), x.dot(d));
    if (face == TriMesh::face_of(h)) {
      // Rounding can put a direction along the edge just outside the face's
      // half plane: fold it back to the nearer end (along or against h).
      if (a < 0) a = a > -kPi / 2 ? eps : kPi - eps;
      return std::clamp(a, eps, kPi - eps);
    }
    if (a > 0) a = a < kPi / 2 ? -eps : -kPi + eps;
    return std::clamp(a + 2 * kPi, kPi + eps, 2 * kPi - eps);
  }

 private:
  struct Fan {
    std::vector<Index> he;
    std::vector<double> theta;  // theta[k] is the angle of he[k]; last entry is the total
  };
  const Fan& fan_of(Index v) {
    auto it = fans_.find(v);
    if (it != fans_.end()) return it->second;
    Fan f;
    double acc = 0;
    m_.for_each_outgoing(v, [&](Index h) {
      f.he.push_back(h);
      f.theta.push_back(acc);
      const Vec3 a = m_.position(m_.to(h)) - m_.position(v);
      const Vec3 b = m_.position(m_.from(TriMesh::prev(h))) - m_.position(v);
      acc += std::atan2(a.cross(b).norm(), a.dot(b));
    });
    f.theta.push_back(acc);
    // Closed fans are scaled to a full turn so angles are comparable across the cut.
    if (!m_.is_boundary_vertex(v) && acc > 0)
      for (double& t : f.theta) t *= 2 * kPi / acc;
    return fans_.emplace(v, std::move(f)).first->second;
  }
  const TriMesh& m_;
  std::map<Index, Fan> fans_;
};

class GraphBuilder {
 public:
  GraphBuilder(const TriMesh& m, const VertexData<double>& u, const FaceData<Vec3>& g2, const FlowNet& net,
               const CriticalSeeds& crit, const VertexData<double>& h, const ExtractOptions& opt,
               const FeatureSkeleton* features)
      : m_(m), u_(u), g2_(g2), net_(net), h_(h), opt_(opt), feat_(features), angles_(m) {
    critical_.assign(m.num_vertices(), 0);
    for (Index v : crit.minima) critical_[v] = 1;
    for (Index v : crit.maxima) critical_[v] = 1;
    for (Index v : crit.saddles) critical_[v] = 2;
    flat_id_.assign(m.num_vertices(), kInvalid);
    for (Index s = 0; s < crit.flat_extrema.size(); ++s)
      for (Index v : crit.flat_extrema[s]) flat_id_[v] = s;
    flat_sets_ = crit.flat_extrema;
    loop_of_he_.assign(m.num_halfedges(), kInvalid);
    index_in_loop_.assign(m.num_halfedges(), kInvalid);
    for (Index l = 0; l < m.boundary_loops().size(); ++l)
      for (Index k = 0; k < m.boundary_loops()[l].size(); ++k) {
        loop_of_he_[m.boundary_loops()[l][k]] = l;
        index_in_loop_[m.boundary_loops()[l][k]] = k;
      }
    loop_nodes_.resize(m.boundary_loops().size());
    flat_nodes_.resize(flat_sets_.size());
    order_flat_sets();
    if (feat_) index_features();
  }

  ExtractResult build() {
    ExtractResult r;
    add_crossings();
    if (feat_) add_feature_nodes();
    add_line_ends();
    add_line_edges();
    add_boundary_edges();
    add_flat_edges();
    if (feat_) add_feature_edges();
    check_twins("building");
    if (feat_) {
      contract_near_features(r.stats);
      check_twins("feature contraction");
    }
    cleanup(r.stats);
    if (feat_) drop_detached_parts(r.stats);
    check_twins("clean-up");
    trace_faces(r);
    return r;
  }

 private:
  // ---- nodes -----------------------------------------------------------------
  Index new_node(const SurfacePoint& sp, NodeKind kind) {
    nodes_.push_back({sp, kind, false, true, false});
    return Index(nodes_.size() - 1);
  }

  bool on_boundary(const SurfacePoint& sp) const {
    if (sp.kind == SurfacePoint::Kind::Vertex) return m_.is_boundary_vertex(sp.element);
    if (sp.kind == SurfacePoint::Kind::Edge) return m_.twin(sp.element) == kInvalid;
    return false;
  }

  // Nodes at vertices and edge points are shared by every line ending there.
  Index shared_node(const SurfacePoint& sp, NodeKind kind) {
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
    if (boundary) register_boundary(n);
    if (kind == NodeKind::Flat) register_flat(n);
    if (feat_ && on_feature(sp)) register_feature(n);
    return n;
  }

  void register_boundary(Index n) {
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
  }

  void register_flat(Index n) {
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

  // Classifies where a line ends; kInvalid when the end is loose (dangling).
  Index end_node(const SurfacePoint& sp, StopReason why) {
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

  // ---- flat extremal sets as polylines -------------------------------------
  bool on_flat_edge(Index a, Index b) const {
    const Index s = flat_id_[a];
    const Index n = Index(flat_sets_[s].size());
    const Index ka = flat_index_[a], kb = flat_index_[b];
    return kb == (ka + 1) % n || ka == (kb + 1) % n;
  }

  // Orders each plateau along its edges when it is a simple cycle or path;
  // other shapes are left out (their line ends become loose).
  void order_flat_sets() {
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

  // ---- crossings -------------------------------------------------------------
  struct Crossing {
    Index node;
    double iso_param;
    bool iso_forward_is_plus;
  };

  void add_crossings() {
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

  // ---- line ends -----------------------------------------------------------
  void add_line_ends() {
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

  // The direction a line leaves its end node (param -1: the start; else the end).
  std::pair<Index, Vec3> line_end_direction(const FlowLine& l, bool at_start) const {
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

  // The direction a line leaves its point i, forwards or backwards (a closed
  // line wraps around).
  std::pair<Index, Vec3> line_direction_at(const FlowLine& l, std::size_t i, bool forward) const {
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

  double angle_of(Index node, Index face, const Vec3& d) {
    const SurfacePoint& sp = nodes_[node].sp;
    if (sp.kind == SurfacePoint::Kind::Vertex) return angles_.at_vertex(sp.element, face, d);
    if (sp.kind == SurfacePoint::Kind::Edge) return angles_.at_edge(sp.element, face, d);
    return 0.0;
  }

  void add_edge(Index a, double angle_a, Index b, double angle_b, bool hole_ab = false, bool hole_ba = false) {
    const Index d0 = Index(darts_.size());
    darts_.push_back({a, d0 + 1, angle_a, hole_ab, true});
    darts_.push_back({b, d0, angle_b, hole_ba, true});
  }

  void add_line_edges() {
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
        for (std::size_t i = 0; i + 1 < k; ++i) {
          if (list[i].second == list[i + 1].second) continue;  // a line end that is also a feature node
          add_edge(list[i].second, dart_angle(list[i].second, list[i].first, true), list[i + 1].second,
                   dart_angle(list[i + 1].second, list[i + 1].first, false));
        }
        if (l.closed && k >= 2 && list[k - 1].second != list[0].second)
          add_edge(list[k - 1].second, dart_angle(list[k - 1].second, list[k - 1].first, true), list[0].second,
                   dart_angle(list[0].second, list[0].first, false));
      }
    }
  }

  // ---- boundary loops ------------------------------------------------------
  void add_boundary_edges() {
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
        add_edge(a, 0.0, b, bwd_angle(b), false, true);
      }
    }
  }

  // ---- extremal plateaus ---------------------------------------------------
  void add_flat_edges() {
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

  // ---- feature chains (paper sections 5.4 and 6.1) ---------------------------
  void index_features() {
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

  bool on_feature(const SurfacePoint& sp) const {
    if (sp.kind == SurfacePoint::Kind::Vertex) return vertex_feats_.count(sp.element) > 0;
    if (sp.kind == SurfacePoint::Kind::Edge) return he_chain_[sp.element] != kInvalid;
    return false;
  }

  void register_feature(Index n) {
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

  // True when edge point x lies on the mesh edge of the segment a -> b (which runs along an edge).
  bool on_segment(const SurfacePoint& a, const SurfacePoint& b, const SurfacePoint& x) const {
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

  // True when the segment p -> q runs along a feature edge.
  bool along_chain(const SurfacePoint& p, const SurfacePoint& q) const {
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

  // Every point where a line meets a chain becomes a node of the line, also
  // where it runs along the chain (those chain edges are drawn by the line
  // itself): a chain node a line passed without stopping would break the
  // embedding.
  void add_feature_nodes() {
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

  // Direction along a chain from a node at chain parameter `param`, as an angle at the node.
  double chain_angle(Index c, Index node, double param, bool forward) {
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

  void add_feature_edges() {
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

  // Largest distance of the chain's vertices strictly inside the span
  // (p0, p1) from the segment x0 -> x1 (a loop's span may wrap).
  double chain_span_deviation(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1) const {
    const auto& cv = feat_->chains[c].vertices;
    const Index n = Index(cv.size());
    if (feat_->chains[c].closed && p1 <= p0) p1 += n;
    double worst = 0;
    for (Index j = Index(std::floor(p0)) + 1; double(j) < p1; ++j)
      worst = std::max(worst, point_segment_distance(m_.position(cv[j % n]), x0, x1));
    return worst;
  }

  // Splits the chain span (p0, p1) at its vertex farthest from the segment
  // x0 -> x1 while that is farther than tol, and where the span is longer than
  // the boundary gap. Parameters may exceed the chain length on a loop.
  void refine_span(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1, const std::vector<double>& arc,
                   double tol, std::vector<Index>& out, int depth) {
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

  double h_at(Index node) const { return nodes_[node].sp.interpolate(m_, h_); }

  // How much a node must stay where it is when two are merged.
  int keep_priority(Index node) const {
    const Node& nd = nodes_[node];
    if (nd.corner) return 4;
    if (nd.kind == NodeKind::Boundary) return 3;
    if (nd.kind == NodeKind::Critical || nd.kind == NodeKind::Flat) return 2;
    if (nd.kind == NodeKind::Feature) return 1;
    return 0;
  }

  // Contracts the edge of dart `dab` into its tail a: b's other darts join a's
  // rotation where the edge was, in b's order, so the embedding is kept.
  // Refused (false) when a and b share a neighbour x without a, b, x being a
  // triangle face: the two edges to x would become parallel around a region
  // with more inside, and no collapse could remove them.
  bool contract(Index dab, std::vector<std::vector<Index>>& at) {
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

  Index representative(Index n) const {
    while (merged_into_[n] != kInvalid) n = merged_into_[n];
    return n;
  }

  Index dart_between(const std::vector<std::vector<Index>>& at, Index a, Index b) const {
    for (Index d : at[a])
      if (darts_[d].alive && darts_[d].tail == a && darts_[darts_[d].twin].tail == b) return d;
    return kInvalid;
  }

  void contract_near_features(ExtractStats& st) {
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

  // ---- clean-up ----------------------------------------------------------------
  // Pieces of the graph joined to nothing else (a feature loop or a chain no
  // line crosses, an isoline ring that only crosses chains) would make faces
  // with holes. Per input component only the largest piece stays, with every
  // piece that holds a boundary loop (a hole no line reaches is a real hole).
  void drop_detached_parts(ExtractStats& st) {
    std::vector<Index> parent(nodes_.size());
    for (Index n = 0; n < nodes_.size(); ++n) parent[n] = n;
    auto find = [&](Index x) { return find_root(parent, x); };
    for (const Dart& d : darts_)
      if (d.alive) parent[find(d.tail)] = find(darts_[d.twin].tail);
    std::vector<std::size_t> size(nodes_.size(), 0);
    std::vector<char> boundary(nodes_.size(), 0);
    std::vector<Index> comp(nodes_.size(), kInvalid);
    for (const Dart& d : darts_) {
      if (!d.alive) continue;
      const Index r = find(d.tail);
      ++size[r];
      if (nodes_[d.tail].kind == NodeKind::Boundary) boundary[r] = 1;
    }
    std::map<Index, Index> largest;  // input component -> root of its largest piece
    for (const Dart& d : darts_) {
      if (!d.alive) continue;
      const Index r = find(d.tail);
      const Index c = hquad::component_of(m_, nodes_[d.tail].sp);
      comp[r] = c;
      auto it = largest.find(c);
      if (it == largest.end() || size[r] > size[it->second] || (size[r] == size[it->second] && r < it->second))
        largest[c] = r;
    }
    for (Index d = 0; d < darts_.size(); ++d) {
      if (!darts_[d].alive) continue;
      const Index r = find(darts_[d].tail);
      if (boundary[r] || largest[comp[r]] == r) continue;
      darts_[d].alive = false;
      ++st.removed_dangling;
    }
  }


  std::vector<std::vector<Index>> darts_at() const {
    std::vector<std::vector<Index>> at(nodes_.size());
    for (Index d = 0; d < darts_.size(); ++d)
      if (darts_[d].alive) at[darts_[d].tail].push_back(d);
    return at;
  }

  void check_twins(const char* where) const {
    for (Index d = 0; d < darts_.size(); ++d) {
      if (!darts_[d].alive) continue;
      const Index t = darts_[d].twin;
      HQUAD_ASSERT(t < darts_.size() && darts_[t].alive && darts_[t].twin == d && t != d,
                   std::string("graph darts lost their twins after ") + where);
    }
  }

  // CCW order of darts at a node. Darts leaving in the same direction (two
  // edges along one mesh edge, before their digon is collapsed) are ordered by
  // edge id at the node with the smaller id and the other way at the other
  // end, so the digon between them is a face and not a twist.
  long tie_key(Index d) const {
    const long edge = long(d / 2);
    return darts_[d].tail < darts_[darts_[d].twin].tail ? edge : -edge;
  }
  bool rotation_less(Index a, Index b) const {
    if (darts_[a].angle != darts_[b].angle) return darts_[a].angle < darts_[b].angle;
    return tie_key(a) < tie_key(b);
  }

  void kill_edge(Index d) {
    darts_[d].alive = false;
    darts_[darts_[d].twin].alive = false;
  }

  void cleanup(ExtractStats& st) {
    bool changed = true;
    while (changed) {
      changed = false;
      auto at = darts_at();
      for (Index n = 0; n < nodes_.size(); ++n) {
        if (!nodes_[n].alive) continue;
        // Earlier steps of this sweep may have killed darts listed here.
        at[n].erase(std::remove_if(at[n].begin(), at[n].end(), [&](Index d) { return !darts_[d].alive; }),
                    at[n].end());
        const std::size_t deg = at[n].size();
        // Boundary, plateau and extremum nodes stay (an extremum with one line is
        // the centre of its fan); a saddle left with one line is a spike: remove it.
        const bool pinned = nodes_[n].kind != NodeKind::Crossing &&
                            !(nodes_[n].kind == NodeKind::Critical && !nodes_[n].fan_center);
        // A feature node left at the loose end of a chain (towards a dart) is
        // a spike like any other; corners stay.
        const bool loose_feature = nodes_[n].kind == NodeKind::Feature && !nodes_[n].corner;
        if (deg == 0) {
          nodes_[n].alive = false;
          continue;
        }
        if (deg == 1 && (!pinned || loose_feature)) {
          kill_edge(at[n][0]);
          nodes_[n].alive = false;
          ++st.removed_dangling;
          changed = true;
          continue;
        }
        if (deg == 2 && !pinned) {
          // A crossing on which only one line remains: not a corner, merge its two edges.
          const Index x = at[n][0], y = at[n][1];
          const double ax = darts_[x].angle, ay = darts_[y].angle;
          if (std::abs(std::abs(ax - ay) - 2.0) > 1e-9) continue;  // an L corner of two line ends: keep
          const Index ox = darts_[x].twin, oy = darts_[y].twin;
          if (ox == y) continue;
          darts_[ox].twin = oy;
          darts_[oy].twin = ox;
          darts_[x].alive = darts_[y].alive = false;
          nodes_[n].alive = false;
          ++st.merged_degree2;
          changed = true;
        }
      }
    }
  }

  // ---- faces -------------------------------------------------------------------
  void trace_faces(ExtractResult& r) {
    std::vector<std::vector<Index>> faces;
    for (int pass = 0; pass < 64; ++pass) {
      // Collapsing small faces can leave dangling or pass-through nodes behind.
      if (pass > 0) cleanup(r.stats);
      auto at = darts_at();
      std::vector<Index> pos(darts_.size(), kInvalid);
      for (auto& list : at) {
        std::sort(list.begin(), list.end(), [&](Index a, Index b) { return rotation_less(a, b); });
        for (Index i = 0; i < list.size(); ++i) pos[list[i]] = i;
      }
      auto next = [&](Index d) {
        const Index t = darts_[d].twin;
        const auto& rot = at[darts_[t].tail];
        return rot[(pos[t] + rot.size() - 1) % rot.size()];
      };
      faces.clear();
      std::vector<std::vector<Index>> small;
      std::vector<Index> slivers;
      std::vector<char> used(darts_.size(), 0);
      for (Index d0 = 0; d0 < darts_.size(); ++d0) {
        if (!darts_[d0].alive || used[d0]) continue;
        std::vector<Index> face;
        Index d = d0;
        bool hole = true;
        while (!used[d]) {
          used[d] = 1;
          face.push_back(d);
          hole = hole && darts_[d].hole;
          d = next(d);
        }
        HQUAD_ASSERT(d == d0, "face walk entered another face");
        if (hole) continue;
        if (face.size() <= 2) small.push_back(std::move(face));
        else if (feat_ && sliver_edge(face) != kInvalid) slivers.push_back(sliver_edge(face));
        else faces.push_back(std::move(face));
      }
      check_twins("face repair");
      if (small.empty() && slivers.empty()) break;
      // A face that is a chain and one other edge lying along it (a line bent
      // onto the chain by a contraction) has no area: drop that edge, so the
      // face beyond it takes the chain as its side.
      for (Index d : slivers) {
        if (!darts_[d].alive) continue;
        kill_edge(d);
        ++r.stats.removed_digons;
      }
      // 1-gons and 2-gons are collapsed so their neighbours share one edge;
      // a repair touching a dart another repair changed waits for the next pass.
      std::vector<char> touched(darts_.size(), 0);
      for (const auto& face : small) {
        bool clash = false;
        for (Index d : face) clash = clash || touched[d] || touched[darts_[d].twin] || !darts_[d].alive;
        if (clash) continue;
        for (Index d : face) touched[d] = touched[darts_[d].twin] = 1;
        if (face.size() == 1) {
          kill_edge(face[0]);
        } else {
          const Index o1 = darts_[face[0]].twin, o2 = darts_[face[1]].twin;
          if (o1 == face[1]) {
            kill_edge(face[0]);
          } else {
            darts_[o1].twin = o2;
            darts_[o2].twin = o1;
            darts_[o1].hole = darts_[o1].hole || darts_[face[1]].hole;
            darts_[o1].chain = darts_[o2].chain = darts_[o1].chain || darts_[o2].chain;
            darts_[o2].hole = darts_[o2].hole || darts_[face[0]].hole;
            darts_[face[0]].alive = darts_[face[1]].alive = false;
          }
        }
        ++r.stats.removed_digons;
      }
    }
    emit(faces, r);
  }

  // The one edge of a face that is not along a feature chain, when every node
  // of the face lies within a tenth of the spacing of it; else kInvalid.
  Index sliver_edge(const std::vector<Index>& face) const {
    Index odd = kInvalid;
    for (Index d : face) {
      if (darts_[d].chain) continue;
      if (odd != kInvalid) return kInvalid;
      odd = d;
    }
    if (odd == kInvalid || darts_[odd].hole) return kInvalid;
    const Index tw = darts_[odd].twin;
    if (std::find(face.begin(), face.end(), tw) != face.end()) return kInvalid;  // a bridge
    const Index na = darts_[odd].tail, nb = darts_[tw].tail;
    const Vec3 a = nodes_[na].sp.position(m_), b = nodes_[nb].sp.position(m_);
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double limit = 0.1 * std::min(h_at(na), h_at(nb));
    for (Index d : face) {
      const Vec3 p = nodes_[darts_[d].tail].sp.position(m_);
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - p).norm() > limit) return kInvalid;
    }
    return odd;
  }

  // A face that visits a node twice (a ring of lines joined to the rest at one
  // node, or by one line traversed both ways) is, as a polygon, not simple.
  // Adding one chord from the middle of the inner part to the middle of the
  // outer part makes two simple polygons and keeps V - E + F.
  std::vector<std::vector<Index>> split_face(const std::vector<Index>& face, int depth = 0) {
    const std::size_t n = face.size();
    if (depth < 16 && n >= 4) {
      std::map<Index, std::size_t> first;
      for (std::size_t k = 0; k < n; ++k) {
        const Index node = tail_of(face[k]);
        auto it = first.find(node);
        if (it == first.end()) {
          first.emplace(node, k);
          continue;
        }
        const std::size_t i = it->second;  // darts i .. k-1: the inner part, back to the node
        const std::size_t inner = k - i, outer = n - inner;
        if (inner < 2 || outer < 2) continue;
        const std::size_t x = i + inner / 2;         // dart leaving the middle of the inner part
        const std::size_t y = (k + outer / 2) % n;   // dart leaving the middle of the outer part
        if (tail_of(face[x]) == tail_of(face[y])) continue;
        chords_.push_back({tail_of(face[x]), tail_of(face[y])});
        const Index chord = Index(chords_.size() - 1);
        std::vector<Index> f1, f2;
        for (std::size_t j = i; j != x; j = (j + 1) % n) f1.push_back(face[j]);
        f1.push_back(chord_dart(chord, true));  // X -> Y
        for (std::size_t j = y; j != i; j = (j + 1) % n) f1.push_back(face[j]);
        for (std::size_t j = x; j != y; j = (j + 1) % n) f2.push_back(face[j]);
        f2.push_back(chord_dart(chord, false));  // Y -> X
        ++split_faces_;
        std::vector<std::vector<Index>> out;
        for (auto* f : {&f1, &f2})
          for (auto& g : split_face(*f, depth + 1)) out.push_back(std::move(g));
        return out;
      }
    }
    return {face};
  }

  Index twin_of(Index d) const {
    if (d < darts_.size()) return darts_[d].twin;
    const Index rel = d - Index(darts_.size());
    return Index(darts_.size()) + (rel ^ 1u);
  }

  // Chord darts live after the graph's darts: id = darts_.size() + 2 * chord (+1 for Y->X).
  Index chord_dart(Index chord, bool forward) const { return Index(darts_.size()) + 2 * chord + (forward ? 0 : 1); }
  Index tail_of(Index d) const {
    if (d < darts_.size()) return darts_[d].tail;
    const Index c = (d - Index(darts_.size())) / 2;
    return (d - Index(darts_.size())) % 2 == 0 ? chords_[c].first : chords_[c].second;
  }

  void emit(const std::vector<std::vector<Index>>& faces_in, ExtractResult& r) {
    std::vector<std::vector<Index>> faces;
    for (const auto& f : faces_in)
      for (auto& g : split_face(f)) faces.push_back(std::move(g));
    std::vector<Index> out_id(nodes_.size(), kInvalid);
    auto vid = [&](Index n) {
      if (out_id[n] == kInvalid) {
        out_id[n] = Index(r.mesh.positions.size());
        r.mesh.positions.push_back(nodes_[n].sp.position(m_) + m_.origin());
        r.vertex_points.push_back(nodes_[n].sp);
      }
      return out_id[n];
    };
    auto at = darts_at();
    std::vector<Index> poly;
    for (const auto& face : faces) {
      poly.clear();
      for (Index d : face) poly.push_back(tail_of(d));
      // Fan around a point extremum that the face touches once (paper section 6.2).
      std::size_t centre = poly.size();
      int centres = 0;
      for (std::size_t i = 0; i < poly.size(); ++i)
        if (nodes_[poly[i]].fan_center) {
          centre = i;
          ++centres;
        }
      if (centres == 1 && poly.size() > 3) {
        std::rotate(poly.begin(), poly.begin() + long(centre), poly.end());
        // A fan triangle must face the way the surface does at the extremum;
        // where the ring is not star-shaped from it, keep the polygon whole.
        const SurfacePoint& c = nodes_[poly[0]].sp;
        Vec3 n = Vec3::Zero();
        if (c.kind == SurfacePoint::Kind::Vertex)
          m_.for_each_outgoing(c.element, [&](Index h) { n += m_.face_vector_area(TriMesh::face_of(h)); });
        const Vec3 pc = c.position(m_);
        bool star = n.squaredNorm() > 0;
        for (std::size_t i = 1; i + 1 < poly.size() && star; ++i)
          star = (nodes_[poly[i]].sp.position(m_) - pc).cross(nodes_[poly[i + 1]].sp.position(m_) - pc).dot(n) > 0;
        if (star) {
          for (std::size_t i = 1; i + 1 < poly.size(); ++i)
            r.mesh.add_face({vid(poly[0]), vid(poly[i]), vid(poly[i + 1])});
          ++r.stats.fans;
          continue;
        }
      }
      std::vector<Index> ids;
      for (Index n : poly) ids.push_back(vid(n));
      r.mesh.add_face(ids);
    }
    r.straight_vertices.assign(r.mesh.positions.size(), 0);
    for (Index n = 0; n < nodes_.size(); ++n) {
      // A T-junction: a crossing one line passes and one ends at, or a point of a
      // boundary or plateau that a single line reaches. An L corner: a crossing
      // where both lines end.
      // A feature node where no line crosses is a straight point of the chain.
      const NodeKind k = nodes_[n].kind;
      const bool l_corner = k == NodeKind::Crossing && at[n].size() == 2;
      const bool t_junction = (at[n].size() == 3 && (k == NodeKind::Crossing || k == NodeKind::Boundary ||
                                                      k == NodeKind::Flat || k == NodeKind::Feature)) ||
                              (at[n].size() == 2 && k == NodeKind::Feature && !nodes_[n].corner);
      if (out_id[n] != kInvalid && (l_corner || t_junction)) {
        r.straight_vertices[out_id[n]] = 1;
        ++r.stats.t_junctions;
      }
    }
    if (feat_) {
      r.features.vertices.assign(r.mesh.positions.size(), 0);
      for (Index n = 0; n < nodes_.size(); ++n)
        if (out_id[n] != kInvalid && on_feature(nodes_[n].sp)) {
          ++r.stats.feature_nodes;
          r.features.vertices[out_id[n]] = nodes_[n].corner ? 2 : 1;
        }
      for (const Dart& d : darts_) {
        if (!d.alive || !d.chain) continue;
        const Index a = out_id[d.tail], b = out_id[darts_[d.twin].tail];
        if (a != kInvalid && b != kInvalid && a < b) r.features.chain_edges.push_back({a, b});
      }
      tidy_features(r.features);
    }
    r.stats.crossings = crossings_;
    r.stats.split_faces = split_faces_;
    r.stats.line_ends = ends_;
  }

  const TriMesh& m_;
  const VertexData<double>& u_;
  const FaceData<Vec3>& g2_;
  const FlowNet& net_;
  const VertexData<double>& h_;
  const ExtractOptions& opt_;
  const FeatureSkeleton* feat_;
  Angles angles_;
  std::vector<Node> nodes_;
  std::vector<Dart> darts_;
  std::map<std::tuple<int, Index, std::uint64_t>, Index> shared_;
  std::vector<char> critical_;
  std::vector<Index> flat_id_, flat_index_;
  std::vector<std::vector<Index>> flat_sets_;
  std::vector<char> flat_ok_, flat_cycle_;
  std::vector<Index> loop_of_he_, index_in_loop_;
  std::vector<std::vector<std::pair<double, Index>>> loop_nodes_, flat_nodes_;
  std::vector<std::vector<std::pair<double, Index>>> grad_nodes_, iso_nodes_;
  std::map<Index, bool> iso_plus_;
  std::vector<std::pair<Index, Index>> chords_;
  std::size_t split_faces_ = 0;
  std::size_t crossings_ = 0, ends_ = 0;
  // Feature chains: per halfedge its chain, edge index and direction; per vertex its (chain, parameter) pairs.
  std::vector<Index> he_chain_, he_index_;
  std::vector<char> he_forward_, is_corner_;
  std::unordered_map<Index, std::vector<std::pair<Index, double>>> vertex_feats_;
  std::vector<std::vector<std::pair<double, Index>>> chain_nodes_;
  std::vector<Index> merged_into_;
};

}  // namespace

ExtractResult extract_mesh(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g2,
                           const FlowNet& net, const CriticalSeeds& critical, const VertexData<double>& h,
                           const ExtractOptions& options, const FeatureSkeleton* features) {
  GraphBuilder b(mesh, u, g2, net, critical, h, options, features);
  return b.build();
}

}  // namespace hquad
