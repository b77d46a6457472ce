#include "hquad/postprocess/simplify_chain_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "hquad/postprocess/face_edits.h"
#include "hquad/postprocess/feature_edits.h"
#include "hquad/trace/proximity_grid.h"

namespace hquad {

namespace {

using Face = face_edits::Face;
using Edge = std::pair<Index, Index>;

Edge key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

bool has(const Face& f, Index v) { return std::find(f.begin(), f.end(), v) != f.end(); }

// The input curves output chain and boundary nodes lie on (feature chains
// and boundary loops, as vertex sequences), so dropping a node can be judged
// by how far the input curve strays from the edge replacing it.
class InputCurves {
 public:
  InputCurves(const TriMesh& m, const FeatureSkeleton* skeleton) : m_(m), at_(m.num_vertices()) {
    if (skeleton)
      for (const FeatureChain& c : skeleton->chains) add(c.vertices, c.closed);
    for (const auto& loop : m.boundary_loops()) {
      std::vector<Index> vs;
      for (Index h : loop) vs.push_back(m.from(h));
      add(vs, true);
    }
  }

  // Largest distance of the input curve through a, x, b (in that order)
  // from the segment a-b; infinity if no one curve holds all three.
  double deviation(const SurfacePoint& a, const SurfacePoint& x, const SurfacePoint& b) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [c, pa] : params(a))
      for (const auto& [cx, px] : params(x)) {
        if (cx != c) continue;
        for (const auto& [cb, pb] : params(b)) {
          if (cb != c) continue;
          best = std::min(best, span_deviation(c, pa, px, pb, a.position(m_), b.position(m_)));
        }
      }
    return best;
  }

 private:
  struct Curve {
    std::vector<Index> vertices;
    bool closed = false;
  };

  void add(const std::vector<Index>& vs, bool closed) {
    const Index c = Index(curves_.size());
    curves_.push_back({vs, closed});
    for (std::size_t i = 0; i < vs.size(); ++i) at_[vs[i]].push_back({c, double(i)});
  }

  // (curve, parameter) pairs of a point: a vertex's positions on curves, or
  // an edge point between two consecutive vertices of a curve.
  std::vector<std::pair<Index, double>> params(const SurfacePoint& p) const {
    std::vector<std::pair<Index, double>> out;
    if (p.kind == SurfacePoint::Kind::Vertex) return at_[p.element];
    if (p.kind != SurfacePoint::Kind::Edge) return out;
    const Index u = m_.from(p.element), w = m_.to(p.element);
    for (const auto& [c, iu] : at_[u])
      for (const auto& [cw, iw] : at_[w]) {
        if (cw != c) continue;
        const double n = double(curves_[c].vertices.size());
        if (iw == iu + 1 || (curves_[c].closed && iu == n - 1 && iw == 0)) out.push_back({c, iu + p.t});
        else if (iu == iw + 1 || (curves_[c].closed && iw == n - 1 && iu == 0)) out.push_back({c, iw + 1 - p.t});
      }
    for (auto& [c, t] : out)
      if (t >= double(curves_[c].vertices.size())) t -= double(curves_[c].vertices.size());
    return out;
  }

  double span_deviation(Index c, double pa, double px, double pb, const Vec3& a, const Vec3& b) const {
    const Curve& cv = curves_[c];
    const double n = double(cv.vertices.size());
    double lo = pa, hi = pb;
    if (cv.closed) {
      // The way round from a to b that passes x.
      auto ahead = [&](double from, double to) { return std::fmod(to - from + 2 * n, n); };
      if (!(ahead(pa, px) < ahead(pa, pb))) std::swap(lo, hi);
      hi = lo + ahead(lo, hi);
    } else {
      if (lo > hi) std::swap(lo, hi);
      if (!(px > lo && px < hi)) return std::numeric_limits<double>::infinity();
    }
    double worst = 0;
    for (double i = std::floor(lo) + 1; i < hi; i += 1)
      worst = std::max(worst, point_segment_distance(m_.position(cv.vertices[std::size_t(std::fmod(i, n))]), a, b));
    return worst;
  }

  const TriMesh& m_;
  std::vector<Curve> curves_;
  std::vector<std::vector<std::pair<Index, double>>> at_;
};

// One candidate: a short sequence of collapses (o into s) tried on a copy of
// the faces around it.
struct Trial {
  std::map<Index, Face> faces;  // face id -> corners after the moves (empty: removed)
  std::set<Edge> chain_removed, chain_added;
  std::vector<std::pair<Index, Index>> moves;
  double score = 0;
  double moved = 0;  // total distance moved, to prefer the gentlest of equal moves
};

class Simplifier {
 public:
  Simplifier(const TriMesh& in, const FeatureSkeleton* skeleton, PolyMesh& m, std::vector<SurfacePoint>& pts,
             std::vector<char>& st, OutputFeatures& f, const ChainSimplifyOptions& o)
      : in_(in), curves_(in, skeleton), m_(m), points_(pts), straight_(st), feat_(f), opt_(o) {}

  ChainSimplifyStats run() {
    const std::size_t nv = m_.num_vertices();
    for (std::size_t f = 0; f < m_.num_faces(); ++f) faces_.emplace_back(m_.face(f), m_.face(f) + m_.face_size(f));
    inc_.assign(nv, {});
    for (Index f = 0; f < faces_.size(); ++f)
      for (Index v : faces_[f]) inc_[v].push_back(f);
    for (const auto& e : feat_.chain_edges) chain_.insert(key(e[0], e[1]));
    normal_.resize(nv);
    for (Index v = 0; v < nv; ++v) normal_[v] = surface_normal(in_, points_[v]);
    diag_ = in_.bbox_diagonal();
    boundary_.assign(nv, 0);
    {
      std::map<Edge, int> uses;
      for (const Face& f : faces_)
        for (std::size_t i = 0; i < f.size(); ++i) ++uses[key(f[i], f[(i + 1) % f.size()])];
      for (const auto& [e, c] : uses)
        if (c == 1) boundary_[e.first] = boundary_[e.second] = 1;
    }
    min_angle_ = std::asin(std::clamp(opt_.min_sine, 0.0, 1.0));

    for (int pass = 0; pass < 6; ++pass) {
      bool changed = false;
      for (Index p = 0; p < nv; ++p) {
        if ((feat_.vertices[p] == 0 && !boundary_[p]) || inc_[p].empty() || !near_odd_face(p)) continue;
        Trial best;
        for (const auto& seq : candidates(p)) {
          Trial t;
          if (!simulate(seq, t)) continue;
          if (t.score > best.score + 1e-9 || (std::abs(t.score - best.score) <= 1e-9 && t.score > 1e-9 && t.moved < best.moved))
            best = std::move(t);
        }
        if (best.score > 1e-9) {
          apply(best);
          changed = true;
        }
      }
      if (!changed) break;
    }
    if (st_.snaps + st_.slides > 0) rebuild();
    return st_;
  }

 private:
  bool near_odd_face(Index p) const {
    for (Index f : inc_[p])
      if (faces_[f].size() != 4 && has(faces_[f], p)) return true;
    return false;
  }

  std::vector<Index> neighbours(Index v) const {
    std::vector<const Face*> at;
    for (Index f : inc_[v]) at.push_back(&faces_[f]);
    return face_edits::neighbours(at, v);
  }

  bool is_chain(Index a, Index b) const { return chain_.count(key(a, b)) > 0; }

  std::vector<std::vector<std::pair<Index, Index>>> candidates(Index p) const {
    std::vector<std::vector<std::pair<Index, Index>>> out;
    const std::vector<Index> np = neighbours(p);
    // Neighbours along a chain or along the boundary (an edge of one face).
    std::map<Index, int> uses;
    for (Index f : inc_[p]) {
      const Face& fv = faces_[f];
      const std::size_t n = fv.size();
      for (std::size_t i = 0; i < n; ++i)
        if (fv[i] == p) {
          ++uses[fv[(i + 1) % n]];
          ++uses[fv[(i + n - 1) % n]];
        }
    }
    std::vector<Index> chain_nb;
    for (Index q : np)
      if (is_chain(p, q) || uses[q] == 1) chain_nb.push_back(q);
    for (Index b : np) {
      if (feat_.vertices[b] != 0 || boundary_[b]) continue;
      out.push_back({{b, p}});
      const std::vector<Index> nb = neighbours(b);
      for (Index q : chain_nb) {
        if (!std::binary_search(nb.begin(), nb.end(), q)) continue;
        out.push_back({{b, p}, {q, p}});
        out.push_back({{b, q}, {p, q}});
      }
    }
    for (Index q : chain_nb) out.push_back({{q, p}});
    return out;
  }

  // Tries the moves on copies of the faces they touch; false if one is not allowed.
  bool simulate(const std::vector<std::pair<Index, Index>>& seq, Trial& t) const {
    std::set<Index> involved;
    for (const auto& [o, s] : seq) involved.insert({o, s});
    for (Index v : involved)
      for (Index f : inc_[v])
        if (!faces_[f].empty() && has(faces_[f], v)) t.faces.emplace(f, faces_[f]);
    std::set<Edge> chain;
    for (const Edge& e : chain_)
      if (involved.count(e.first) || involved.count(e.second)) chain.insert(e);
    const std::set<Edge> chain_before = chain;
    long q0 = 0, f0 = 0;
    for (const auto& [id, f] : t.faces) {
      ++f0;
      q0 += f.size() == 4;
    }
    std::set<Index> survivors;
    for (const auto& [o, s] : seq) {
      if (!collapse_allowed(o, s, t, chain)) return false;
      t.moved += (m_.positions[o] - m_.positions[s]).norm();
      for (auto& [id, f] : t.faces)
        if (has(f, o)) {
          face_edits::substitute(f, o, s);
          if (f.size() < 3) f.clear();
        }
      std::set<Edge> renamed;
      for (const Edge& e : chain)
        renamed.insert(key(e.first == o ? s : e.first, e.second == o ? s : e.second));
      for (auto it = renamed.begin(); it != renamed.end();)
        it = it->first == it->second ? renamed.erase(it) : std::next(it);
      chain = std::move(renamed);
      survivors.erase(o);
      survivors.insert(s);
      t.moves.push_back({o, s});
    }
    long q1 = 0, f1 = 0;
    for (const auto& [id, f] : t.faces)
      if (!f.empty()) {
        ++f1;
        q1 += f.size() == 4;
      }
    t.score = double(q1 - q0) - opt_.quad_weight * double(f1 - f0);
    if (t.score <= 1e-9) return false;
    for (Index s : survivors) {
      std::set<Index> nb;
      for (const auto& [id, f] : t.faces) {
        const std::size_t n = f.size();
        for (std::size_t i = 0; i < n; ++i)
          if (f[i] == s) {
            nb.insert(f[(i + 1) % n]);
            nb.insert(f[(i + n - 1) % n]);
          }
      }
      if (int(nb.size()) > opt_.max_valence) return false;
    }
    for (const auto& [id, f] : t.faces) {
      if (f.empty()) continue;
      bool touched = false;
      for (Index s : survivors) touched = touched || has(f, s);
      if (touched && !well_shaped(f)) return false;
    }
    for (const Edge& e : chain_before)
      if (!chain.count(e)) t.chain_removed.insert(e);
    for (const Edge& e : chain)
      if (!chain_before.count(e)) t.chain_added.insert(e);
    return true;
  }

  bool collapse_allowed(Index o, Index s, const Trial& t, const std::set<Edge>& chain) const {
    if (o == s || feat_.vertices[o] == 2) return false;
    // Edges of the current faces around o and s with their use counts.
    std::map<Edge, int> uses;
    std::vector<const Face*> at_o, at_s;
    for (const auto& [id, f] : t.faces) {
      if (f.empty()) continue;
      const bool ho = has(f, o), hs = has(f, s);
      if (!ho && !hs) continue;
      if (ho) at_o.push_back(&f);
      if (hs) at_s.push_back(&f);
      for (std::size_t i = 0; i < f.size(); ++i) ++uses[key(f[i], f[(i + 1) % f.size()])];
    }
    const auto os = uses.find(key(o, s));
    if (os == uses.end()) return false;
    auto on_boundary = [&](Index v) {
      for (const auto& [e, c] : uses)
        if (c == 1 && (e.first == v || e.second == v)) return true;
      return false;
    };
    // A boundary vertex only slides along the boundary, like a chain node
    // along its chain (so the boundary keeps its shape); a vertex of the net
    // moves onto a chain node only (moved onto a boundary, its faces could
    // span a hole next to it).
    const bool o_boundary = on_boundary(o);
    if (o_boundary && os->second != 1) return false;
    if (feat_.vertices[o] == 0 && !o_boundary) {
      if (feat_.vertices[s] == 0) return false;
    } else {
      // A chain node slides only along the line it follows (its chain, or
      // the boundary, whose edges the extraction does not list as chain
      // edges), which must stay straight enough.
      std::vector<Index> other;
      for (const Edge& e : chain)
        if (e.first == o || e.second == o) other.push_back(e.first == o ? e.second : e.first);
      for (const auto& [e, c] : uses)
        if (c == 1 && (e.first == o || e.second == o)) other.push_back(e.first == o ? e.second : e.first);
      std::sort(other.begin(), other.end());
      other.erase(std::unique(other.begin(), other.end()), other.end());
      if (!std::binary_search(other.begin(), other.end(), s)) return false;
      if (other.size() != 2) return false;
      const Index r = other[0] == s ? other[1] : other[0];
      if (!(curves_.deviation(points_[s], points_[o], points_[r]) <= opt_.chain_deviation * diag_)) return false;
    }
    // How far o moves, against the size of the faces around it. A chain node
    // with no line through it (only its two chain edges) moves no line: its
    // faces just lose a corner.
    double sum = 0;
    int count = 0, lines = 0;
    for (const auto& [e, c] : uses)
      if ((e.first == o || e.second == o) && e != key(o, s)) {
        sum += (m_.positions[e.first] - m_.positions[e.second]).norm();
        ++count;
        lines += !chain.count(e) && c != 1;
      }
    if (count == 0) return false;
    const bool snap = feat_.vertices[o] == 0 && !o_boundary;
    if ((snap || lines > 0) && (m_.positions[o] - m_.positions[s]).norm() > (snap ? opt_.max_move : opt_.max_slide) * sum / count)
      return false;
    return face_edits::link_condition(at_o, at_s, o, s);
  }

  // Turned like the surface, and corners neither slivers nor (for triangles
  // and quads) straight; larger polygons may keep straight corners (the ends
  // of stopped lines) but no reflex ones.
  bool well_shaped(const Face& f) const {
    const std::size_t n = f.size();
    // A large polygon is far from flat wherever the surface bends under it:
    // dropping or moving one of its corners changes how it covers the surface.
    if (n > 6) return false;
    Vec3 newell = Vec3::Zero(), surf = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      newell += m_.positions[f[i]].cross(m_.positions[f[(i + 1) % n]]);
      surf += normal_[f[i]];
    }
    if (!(newell.norm() > 0) || newell.dot(surf) <= 0) return false;
    const Vec3 nn = newell.normalized();
    const double kPi = 3.14159265358979323846;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = m_.positions[f[i]];
      const Vec3 a = m_.positions[f[(i + 1) % n]] - p, b = m_.positions[f[(i + n - 1) % n]] - p;
      if (!(a.norm() > 0) || !(b.norm() > 0)) return false;
      const double angle = std::atan2(a.cross(b).dot(nn), a.dot(b));  // interior angle, negative if reflex
      if (n <= 4) {
        if (angle < min_angle_ || angle > kPi - min_angle_) return false;
      } else if (angle >= 0 ? angle < min_angle_ : angle > -kPi + 10 * kPi / 180) {
        return false;
      }
    }
    return true;
  }

  void apply(const Trial& t) {
    for (const auto& [id, f] : t.faces) {
      const Face& before = faces_[id];
      if (f.empty()) ++st_.faces_removed;
      st_.quads_gained += long(f.size() == 4) - long(before.size() == 4);
      faces_[id] = f;
      for (Index v : f) inc_[v].push_back(id);
    }
    for (const auto& [o, s] : t.moves) {
      (feat_.vertices[o] == 0 && !boundary_[o] ? st_.snaps : st_.slides) += 1;
      straight_[s] = straight_[s] || straight_[o];
      inc_[o].clear();
    }
    for (const Edge& e : t.chain_removed) chain_.erase(e);
    for (const Edge& e : t.chain_added) chain_.insert(e);
    std::set<Index> touched;
    for (const auto& [id, f] : t.faces) touched.insert(f.begin(), f.end());
    for (Index v : touched) {
      auto& list = inc_[v];
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      list.erase(std::remove_if(list.begin(), list.end(), [&](Index f) { return !has(faces_[f], v); }), list.end());
    }
  }

  void rebuild() {
    const std::vector<Index> id = face_edits::rebuild_mesh(faces_, m_, points_, straight_);
    feat_.chain_edges.clear();
    for (const Edge& e : chain_) feat_.chain_edges.push_back({e.first, e.second});
    renumber_features(feat_, id, m_.num_vertices());
  }

  const TriMesh& in_;
  InputCurves curves_;
  PolyMesh& m_;
  std::vector<SurfacePoint>& points_;
  std::vector<char>& straight_;
  OutputFeatures& feat_;
  const ChainSimplifyOptions& opt_;
  std::vector<Face> faces_;
  std::vector<std::vector<Index>> inc_;
  std::set<Edge> chain_;
  std::vector<Vec3> normal_;
  std::vector<char> boundary_;  // on the boundary at the start (moves keep it there)
  double diag_ = 1, min_angle_ = 0;
  ChainSimplifyStats st_;
};

}  // namespace

ChainSimplifyStats simplify_chain_faces(const TriMesh& input, const FeatureSkeleton* skeleton, PolyMesh& mesh,
                                        std::vector<SurfacePoint>& points, std::vector<char>& straight,
                                        OutputFeatures& features, const ChainSimplifyOptions& options) {
  const std::size_t nv = mesh.num_vertices();
  if (features.empty() || features.vertices.size() != nv || points.size() != nv || straight.size() != nv) return {};
  return Simplifier(input, skeleton, mesh, points, straight, features, options).run();
}

}  // namespace hquad
