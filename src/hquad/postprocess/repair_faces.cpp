#include "hquad/postprocess/repair_faces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/mesh/closest_point.h"
#include "hquad/postprocess/face_defect_judge.h"
#include "hquad/postprocess/face_edits.h"
#include "hquad/postprocess/input_triangle_grid.h"

namespace hquad {

namespace {

using repair_detail::Face;
using repair_detail::Judge;
using repair_detail::scan_defects;

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | std::uint64_t(b);
}

// f with o replaced by s (and the repeats that leaves dropped).
Face substituted(Face f, Index o, Index s) {
  face_edits::substitute(f, o, s);
  return f;
}

class Repairer {
 public:
  Repairer(const TriMesh& m, PolyMesh& mesh, std::vector<SurfacePoint>& points, std::vector<char>& flags,
           std::vector<char>* features, const RepairFacesOptions& o, std::shared_ptr<const InputTriangleGrid> grid)
      : m_(m), mesh_(mesh), points_(points), flags_(flags), features_(features), opt_(o),
        judge_(m, mesh, o, std::move(grid)) {
    for (std::size_t f = 0; f < mesh.num_faces(); ++f)
      faces_.emplace_back(mesh.face(f), mesh.face(f) + mesh.face_size(f));
    budget_ = std::size_t(std::max(0.0, o.work_per_face) * double(faces_.size() + m.num_faces()));
  }

  RepairFacesStats run() {
    RepairFacesStats st;
    st.work_budget = budget_;
    st.before = defects();
    if (st.before.inverted.empty() && st.before.degenerate.empty()) {
      st.after = st.before;
      return st;
    }
    // The verdicts of this scan, kept for the passes (see bad_faces()).
    judged_bad_.assign(faces_.size(), 0);
    for (Index f : st.before.degenerate) judged_bad_[f] = 1;
    for (Index f : st.before.inverted) judged_bad_[f] = 1;
    judged_faces_ = faces_;
    judged_pos_ = mesh_.positions;
    origin_.resize(faces_.size());
    for (Index f = 0; f < faces_.size(); ++f) origin_[f] = f;
    for (int pass = 0; pass < opt_.max_passes && !spent(); ++pass)
      if (!one_pass(st)) break;
    // Faces left bad: passes with moves along the edges as well (see
    // RepairFacesOptions::relocate_along_edges); none where all were repaired.
    if (opt_.relocate && opt_.relocate_along_edges && bads_left_ > 0) {
      along_edges_ = true;
      for (int pass = 0; pass < opt_.max_passes && !spent(); ++pass)
        if (!one_pass(st)) break;
    }
    if (st.splits + st.collapses > 0) rebuild();
    st.after = defects();
    st.work = work_;
    st.budget_spent = spent();
    return st;
  }

 private:
  FaceDefects defects() const {
    return scan_defects(judge_, mesh_.positions, faces_);
  }

  int bad(const Face& f) const {
    ++work_;
    return judge_.bad(mesh_.positions, f) ? 1 : 0;
  }
  bool spent() const { return work_ > budget_; }

  struct Op {
    bool valid = false;
    int gain = 0;          // bad faces removed (> 0 to apply)
    int odd = 0;           // change in the number of non-quads
    double cost = 0;       // geometric tie-break: moved distance or diagonal length
    bool split = false;
    bool relocate = false;
    Index i = 0, j = 0;    // split: corner positions; collapse: survivor i, removed j; relocation: vertex i
    SurfacePoint point;    // relocation: the new surface point
    Vec3 position = Vec3::Zero();  // relocation: its model position
    bool better(const Op& o) const {
      if (!o.valid) return true;
      if (gain != o.gain) return gain > o.gain;
      if (odd != o.odd) return odd < o.odd;
      return cost < o.cost;
    }
  };

  bool one_pass(RepairFacesStats& st) {
    const std::size_t nv = mesh_.num_vertices();
    inc_.assign(nv, {});
    uses_.clear();
    for (Index f = 0; f < faces_.size(); ++f) {
      const Face& fv = faces_[f];
      for (std::size_t i = 0; i < fv.size(); ++i) {
        inc_[fv[i]].push_back(f);
        ++uses_[edge_key(fv[i], fv[(i + 1) % fv.size()])];
      }
    }
    boundary_.assign(nv, 0);
    for (const auto& [e, c] : uses_)
      if (c == 1) boundary_[Index(e >> 32)] = boundary_[Index(e & 0xffffffffu)] = 1;
    // Every face judged, as bad() would one by one (and counted as its work).
    const std::vector<Index> bads = bad_faces();
    work_ += faces_.size();
    // What an unchanged pass leaves (an upper bound after a pass that changed something).
    bads_left_ = bads.size();
    if (bads.empty()) return false;
    std::vector<char> touched(nv, 0);
    bool changed = false;
    for (Index f : bads) {
      if (spent()) break;  // the rest stays as it is; every operation applied so far is complete
      const Face& fv = faces_[f];
      if (fv.size() < 3) continue;
      bool skip = false;
      for (Index v : fv) skip = skip || touched[v];
      if (skip) continue;
      Op best;
      if (opt_.split) consider_splits(f, best);
      if (opt_.collapse) consider_collapses(f, best, touched);
      if (opt_.relocate) consider_relocations(f, best, touched);
      if (!best.valid || best.gain <= 0) continue;
      if (best.relocate) {
        for (Index g : inc_[best.i])
          for (Index v : faces_[g]) touched[v] = 1;
        mesh_.positions[best.i] = best.position;
        points_[best.i] = best.point;
        ++st.relocations;
      } else if (best.split) {
        for (Index v : fv) touched[v] = 1;
        apply_split(f, best.i, best.j);
        ++st.splits;
      } else {
        for (Index g : inc_[best.i])
          for (Index v : faces_[g]) touched[v] = 1;
        for (Index g : inc_[best.j])
          for (Index v : faces_[g]) touched[v] = 1;
        apply_collapse(best.i, best.j);
        ++st.collapses;
      }
      changed = true;
    }
    // Faces collapsed away go, and their origins with them.
    std::size_t kept = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (faces_[f].size() >= 3) {
        if (kept != f) faces_[kept] = std::move(faces_[f]);
        origin_[kept++] = origin_[f];
      }
    faces_.resize(kept);
    origin_.resize(kept);
    return changed;
  }

  // The bad faces, in increasing order. A face's verdict depends only on its
  // corners and their positions (the judge's input grid and tolerances are
  // fixed), so a face that a pass left as it was, corners unmoved, keeps the
  // verdict it had when last judged; only the faces around the pass's edits
  // are judged again (on all cores). A pass used to judge every face again:
  // on nefertiti at 5,000 vertices most of the repair's time.
  std::vector<Index> bad_faces() {
    const std::size_t n = faces_.size();
    std::vector<char> verdict(n, 2);  // 2: to judge
    const auto same_position = [this](Index v) {
      return v < judged_pos_.size() && std::memcmp(mesh_.positions[v].data(), judged_pos_[v].data(), sizeof(Vec3)) == 0;
    };
    std::vector<Index> todo;
    for (Index f = 0; f < n; ++f) {
      const Index o = origin_[f];
      if (o != kInvalid && faces_[f] == judged_faces_[o] &&
          std::all_of(faces_[f].begin(), faces_[f].end(), same_position))
        verdict[f] = judged_bad_[o];
      else
        todo.push_back(f);
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k)
        verdict[todo[k]] = judge_.bad(mesh_.positions, faces_[todo[k]]) ? 1 : 0;
    });
    judged_faces_ = faces_;
    judged_pos_ = mesh_.positions;
    judged_bad_ = verdict;
    for (Index f = 0; f < n; ++f) origin_[f] = f;
    std::vector<Index> bads;
    for (Index f = 0; f < n; ++f)
      if (verdict[f]) bads.push_back(f);
    return bads;
  }

  static Face arc(const Face& f, std::size_t i, std::size_t j) {
    Face out;
    for (std::size_t k = i;; k = (k + 1) % f.size()) {
      out.push_back(f[k]);
      if (k == j) break;
    }
    return out;
  }

  void consider_splits(Index f, Op& best) const {
    const Face& fv = faces_[f];
    const std::size_t n = fv.size();
    if (n < 4) return;
    {
      Face s = fv;
      std::sort(s.begin(), s.end());
      if (std::adjacent_find(s.begin(), s.end()) != s.end()) return;
    }
    const int before = bad(fv);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;
        if (uses_.count(edge_key(fv[i], fv[j]))) continue;  // the diagonal is an edge already
        const Face a = arc(fv, i, j), b = arc(fv, j, i);
        Op op;
        op.valid = true;
        op.split = true;
        op.i = Index(i);
        op.j = Index(j);
        op.gain = before - bad(a) - bad(b);
        op.odd = int(a.size() != 4) + int(b.size() != 4) - int(n != 4);
        op.cost = (mesh_.positions[fv[i]] - mesh_.positions[fv[j]]).norm();
        if (op.better(best)) best = op;
      }
  }

  void consider_collapses(Index f, Op& best, const std::vector<char>& touched) const {
    const Face& fv = faces_[f];
    const std::size_t n = fv.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Index a = fv[k], b = fv[(k + 1) % n];
      if (a == b || !collapsible(a, b)) continue;
      bool near = false;
      for (Index g : inc_[a])
        for (Index v : faces_[g]) near = near || touched[v];
      for (Index g : inc_[b])
        for (Index v : faces_[g]) near = near || touched[v];
      if (near) continue;
      for (int side = 0; side < 2; ++side) {
        const Index s = side ? b : a, o = side ? a : b;
        // A boundary vertex stays where it is; a feature corner too, and a
        // chain node only merges into another node of the features.
        if (boundary_[o] && !boundary_[s]) continue;
        if (features_ && ((*features_)[o] == 2 || ((*features_)[o] == 1 && (*features_)[s] == 0))) continue;
        std::vector<Index> aff = inc_[a];
        aff.insert(aff.end(), inc_[b].begin(), inc_[b].end());
        std::sort(aff.begin(), aff.end());
        aff.erase(std::unique(aff.begin(), aff.end()), aff.end());
        int before = 0, after = 0, odd = 0;
        // How far the removed vertex is from what is left (fans of the new faces).
        double deviation = std::numeric_limits<double>::infinity();
        const Vec3& po = mesh_.positions[o];
        for (Index g : aff) {
          before += bad(faces_[g]);
          const Face h = substituted(faces_[g], o, s);
          odd -= int(faces_[g].size() != 4);
          if (h.size() >= 3) {
            after += bad(h);
            odd += int(h.size() != 4);
            for (std::size_t i = 1; i + 1 < h.size(); ++i) {
              ++work_;
              const Vec3 &x = mesh_.positions[h[0]], &y = mesh_.positions[h[i]], &z = mesh_.positions[h[i + 1]];
              const Vec3 w = closest_point_on_triangle(po, x, y, z);
              deviation = std::min(deviation, (w[0] * x + w[1] * y + w[2] * z - po).norm());
            }
          }
        }
        if (!(deviation <= opt_.max_collapse_deviation * judge_.diagonal())) continue;
        Op op;
        op.valid = true;
        op.split = false;
        op.i = s;
        op.j = o;
        op.gain = before - after;
        op.odd = odd;
        op.cost = (mesh_.positions[a] - mesh_.positions[b]).norm();
        if (op.better(best)) best = op;
      }
    }
  }

  // Whether v may move: not on the boundary, not on a feature, not flagged
  // (ends of stopped lines keep their place on the line they stop at).
  bool movable(Index v) const {
    if (boundary_[v] || flags_[v]) return false;
    if (features_ && (*features_)[v] != 0) return false;
    return true;
  }

  // The smallest corner angle (radians) of f; corners with a zero edge count as 0.
  double min_angle(const Face& f) const {
    const std::size_t n = f.size();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = mesh_.positions[f[i]];
      const Vec3 a = mesh_.positions[f[(i + n - 1) % n]] - p, b = mesh_.positions[f[(i + 1) % n]] - p;
      const double c = a.cross(b).norm(), d = a.dot(b);
      best = std::min(best, c == 0 && d == 0 ? 0.0 : std::atan2(c, d));
    }
    return best;
  }

  // An input triangle holding v's surface point (or, when that point is not
  // where v is, the triangle closest to v).
  Index start_face(Index v) const {
    const SurfacePoint& sp = points_[v];
    const Vec3 p = mesh_.positions[v] - m_.origin();
    Index f = kInvalid;
    bool ok = false;
    switch (sp.kind) {
      case SurfacePoint::Kind::Face:
        ok = sp.element < m_.num_faces();
        f = sp.element;
        break;
      case SurfacePoint::Kind::Edge:
        ok = sp.element < m_.num_halfedges();
        f = ok ? TriMesh::face_of(sp.element) : kInvalid;
        break;
      case SurfacePoint::Kind::Vertex:
        ok = sp.element < m_.num_vertices() && m_.vertex_halfedge(sp.element) != kInvalid;
        f = ok ? TriMesh::face_of(m_.vertex_halfedge(sp.element)) : kInvalid;
        break;
    }
    if (ok && (sp.position(m_) - p).norm() <= 1e-7 * std::max(judge_.diagonal(), 1e-300)) return f;
    return judge_.closest_triangle(mesh_.positions[v], 0.0);
  }

  // The point of the input surface closest to q (model coordinates) among
  // the triangles reached from v's own by a walk that stays within |q - v|
  // of q (so the far sheet of a thin part is not reached through the air)
  // and facing the same side as v's triangle.
  bool project(Index v, const Vec3& q_model, SurfacePoint& sp, Vec3& out) const {
    const Index start = start_face(v);
    if (start == kInvalid) return false;
    const Vec3 q = q_model - m_.origin();
    const Vec3 p = mesh_.positions[v] - m_.origin();
    const double r = (q - p).norm() * (1 + 1e-9) + 1e-12 * judge_.diagonal();
    const Vec3 n0 = m_.face_vector_area(start);
    std::vector<Index> queue{start};
    std::unordered_set<Index> seen{start};
    double best_d = std::numeric_limits<double>::infinity();
    Index best = kInvalid;
    Vec3 best_w = Vec3::Zero();
    constexpr std::size_t kMaxFaces = 20000;
    for (std::size_t k = 0; k < queue.size() && k < kMaxFaces; ++k) {
      ++work_;
      const Index g = queue[k];
      const auto& t = m_.triangle(g);
      const Vec3 &a = m_.position(t[0]), &b = m_.position(t[1]), &c = m_.position(t[2]);
      const Vec3 w = closest_point_on_triangle(q, a, b, c);
      const double d = (w[0] * a + w[1] * b + w[2] * c - q).norm();
      if (d > r && g != start) continue;
      if (d < best_d && m_.face_vector_area(g).dot(n0) > 0) {
        best_d = d;
        best = g;
        best_w = w;
      }
      for (int e = 0; e < 3; ++e) {
        const Index h = m_.twin(3 * g + Index(e));
        if (h == kInvalid) continue;
        const Index nf = TriMesh::face_of(h);
        if (seen.insert(nf).second) queue.push_back(nf);
      }
    }
    if (best == kInvalid) return false;
    best_w = best_w.cwiseMax(0.0);
    best_w /= best_w.sum();
    sp = SurfacePoint::in_face(best, best_w);
    out = sp.position(m_) + m_.origin();
    return true;
  }

  std::vector<const Face*> faces_at(Index v) const {
    std::vector<const Face*> out;
    for (Index f : inc_[v]) out.push_back(&faces_[f]);
    return out;
  }

  std::vector<Index> neighbours(Index v) const { return face_edits::neighbours(faces_at(v), v); }

  // Moving a corner of the bad face f towards the mean of its neighbours or
  // towards f's centre (the whole way, half, a quarter), onto the surface.
  // Kept only when no touched face turns bad and no corner angle falls below
  // the bound (or below what it was).
  void consider_relocations(Index f, Op& best, const std::vector<char>& touched) {
    const Face fv = faces_[f];
    Vec3 centre = Vec3::Zero();
    for (Index v : fv) centre += mesh_.positions[v];
    centre /= double(fv.size());
    const double min_ang = opt_.min_corner_angle_deg * 3.14159265358979323846 / 180.0;
    for (Index v : fv) {
      if (!movable(v)) continue;
      bool near = false;
      for (Index g : inc_[v])
        for (Index w : faces_[g]) near = near || touched[w];
      if (near) continue;
      const std::vector<Index> nb = neighbours(v);
      if (nb.empty()) continue;
      Vec3 mean = Vec3::Zero();
      for (Index w : nb) mean += mesh_.positions[w];
      mean /= double(nb.size());
      const Vec3 p0 = mesh_.positions[v];
      const std::vector<Index>& aff = inc_[v];
      std::vector<char> bad0(aff.size());
      std::vector<double> ang0(aff.size());
      std::vector<Index> ring;
      for (Index g : aff)
        for (Index w : faces_[g]) ring.insert(ring.end(), inc_[w].begin(), inc_[w].end());
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
      int before = 0;
      for (std::size_t k = 0; k < aff.size(); ++k) {
        bad0[k] = char(bad(faces_[aff[k]]));
        before += bad0[k];
        ang0[k] = min_angle(faces_[aff[k]]);
      }
      std::vector<std::pair<Vec3, double>> targets;
      for (const Vec3& target : {mean, centre})
        for (double t : {1.0, 0.5, 0.25}) targets.emplace_back(target, t);
      if (along_edges_)
        for (Index w : nb)
          for (double t : {0.5, 0.25}) targets.emplace_back(mesh_.positions[w], t);
      for (const auto& [target, t] : targets) {
        {
          SurfacePoint sp;
          Vec3 np = Vec3::Zero();
          if (!project(v, p0 + t * (target - p0), sp, np)) continue;
          if ((np - p0).norm() <= opt_.degenerate_length * judge_.diagonal()) continue;
          mesh_.positions[v] = np;
          int after = 0;
          bool worse = false;
          for (std::size_t k = 0; k < aff.size() && !worse; ++k) {
            const Face& g = faces_[aff[k]];
            const int b = bad(g);
            after += b;
            worse = (b && !bad0[k]) || min_angle(g) < std::min(min_ang, ang0[k]);
          }
          // How far the old place (a point of the surface) is from the
          // output around it (the faces sharing a vertex with v's faces): a
          // tip or ridge the vertex held up must not be cut off.
          double deviation = std::numeric_limits<double>::infinity();
          for (Index gi : ring) {
            const Face& g = faces_[gi];
            for (std::size_t i = 1; i + 1 < g.size(); ++i) {
              ++work_;
              const Vec3 &x = mesh_.positions[g[0]], &y = mesh_.positions[g[i]], &z = mesh_.positions[g[i + 1]];
              const Vec3 w = closest_point_on_triangle(p0, x, y, z);
              deviation = std::min(deviation, (w[0] * x + w[1] * y + w[2] * z - p0).norm());
            }
          }
          mesh_.positions[v] = p0;
          worse = worse || !(deviation <= opt_.max_collapse_deviation * judge_.diagonal());
          if (worse || before - after <= 0) continue;
          Op op;
          op.valid = true;
          op.relocate = true;
          op.i = v;
          op.point = sp;
          op.position = np;
          op.gain = before - after;
          op.odd = 0;
          op.cost = (np - p0).norm();
          if (op.better(best)) best = op;
        }
      }
    }
  }

  // The link condition of collapse_short_edges: the two ends' common
  // neighbours are exactly the third corners of the triangles on the edge,
  // and no face holds both ends apart from along the edge.
  bool collapsible(Index a, Index b) const {
    const auto it = uses_.find(edge_key(a, b));
    if (it == uses_.end()) return false;
    if (boundary_[a] && boundary_[b] && it->second != 1) return false;
    return face_edits::link_condition(faces_at(a), faces_at(b), a, b);
  }

  void apply_split(Index f, Index i, Index j) {
    const Face fv = faces_[f];
    faces_[f] = arc(fv, i, j);
    faces_.push_back(arc(fv, j, i));
    origin_.push_back(kInvalid);  // a new face: judged at the next pass
  }

  void apply_collapse(Index s, Index o) {
    for (Index g : inc_[o]) {
      faces_[g] = substituted(faces_[g], o, s);
      if (faces_[g].size() < 3) faces_[g].clear();
    }
    flags_[s] = flags_[s] || flags_[o];
    if (features_) (*features_)[s] = std::max((*features_)[s], (*features_)[o]);
  }

  void rebuild() {
    const std::vector<Index> id = face_edits::rebuild_mesh(faces_, mesh_, points_, flags_);
    if (features_) *features_ = face_edits::renumbered(*features_, id, mesh_.num_vertices());
  }

  const TriMesh& m_;
  PolyMesh& mesh_;
  std::vector<SurfacePoint>& points_;
  std::vector<char>& flags_;
  std::vector<char>* features_;
  RepairFacesOptions opt_;
  Judge judge_;
  std::vector<Face> faces_;
  std::vector<std::vector<Index>> inc_;
  std::unordered_map<std::uint64_t, int> uses_;
  std::vector<char> boundary_;
  std::size_t budget_ = 0;
  std::size_t bads_left_ = 0;  // bad faces the last pass found
  bool along_edges_ = false;   // the passes after the first ones (relocate_along_edges)
  // The last verdicts (bad_faces()): the faces and positions as judged, each
  // face's verdict, and per face now the index it was judged under
  // (kInvalid for a face made since).
  std::vector<Face> judged_faces_;
  std::vector<Vec3> judged_pos_;
  std::vector<char> judged_bad_;
  std::vector<Index> origin_;
  mutable std::size_t work_ = 0;  // counted in const queries too (bad, project)
};

}  // namespace

RepairFacesStats repair_faces(const TriMesh& m, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                              std::vector<char>& flags, const RepairFacesOptions& options,
                              std::vector<char>* feature_vertices, std::shared_ptr<const InputTriangleGrid> grid) {
  if (points.size() != mesh.num_vertices() || flags.size() != mesh.num_vertices() || m.num_faces() == 0) return {};
  if (feature_vertices && feature_vertices->size() != mesh.num_vertices()) feature_vertices = nullptr;
  RepairFacesStats st = Repairer(m, mesh, points, flags, feature_vertices, options, std::move(grid)).run();
  if (options.on_repaired) options.on_repaired(st);
  return st;
}

}  // namespace hquad
