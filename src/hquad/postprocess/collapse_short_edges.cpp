#include "hquad/postprocess/collapse_short_edges.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "hquad/postprocess/face_edits.h"
#include "hquad/postprocess/feature_edits.h"

namespace hquad {

namespace {

using Faces = std::vector<std::vector<Index>>;

std::pair<Index, Index> key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

class Collapser {
 public:
  Collapser(PolyMesh& m, std::vector<SurfacePoint>& p, std::vector<char>& fl, double min_length, OutputFeatures* feat)
      : m_(m), points_(p), flags_(fl), min_(min_length), feat_(feat) {
    for (std::size_t f = 0; f < m.num_faces(); ++f) faces_.emplace_back(m.face(f), m.face(f) + m.face_size(f));
  }

  CollapseStats run() {
    CollapseStats st;
    for (int pass = 0; pass < 8; ++pass) {
      const std::size_t before = st.collapsed;
      one_pass(st);
      if (st.collapsed == before) break;
    }
    if (st.collapsed > 0) rebuild();
    return st;
  }

 private:
  void one_pass(CollapseStats& st) {
    const std::size_t nv = m_.num_vertices();
    std::vector<std::vector<Index>> inc(nv);
    std::map<std::pair<Index, Index>, int> uses;
    for (Index f = 0; f < faces_.size(); ++f) {
      const auto& fv = faces_[f];
      for (std::size_t i = 0; i < fv.size(); ++i) {
        inc[fv[i]].push_back(f);
        ++uses[key(fv[i], fv[(i + 1) % fv.size()])];
      }
    }
    std::vector<char> boundary(nv, 0);
    for (const auto& [e, c] : uses)
      if (c == 1) boundary[e.first] = boundary[e.second] = 1;
    std::vector<std::pair<double, std::pair<Index, Index>>> shorts;
    for (const auto& [e, c] : uses) {
      const double len = (m_.positions[e.first] - m_.positions[e.second]).norm();
      if (len < min_) shorts.push_back({len, e});
    }
    std::sort(shorts.begin(), shorts.end());
    std::vector<char> touched(nv, 0);
    for (const auto& [len, e] : shorts) {
      const auto [a, b] = e;
      if (touched[a] || touched[b]) continue;
      if (!collapsible(a, b, inc, uses, boundary)) {
        ++st.refused;
        continue;
      }
      // The survivor: a boundary vertex over an interior one, then a feature
      // corner over a chain node over a plain vertex, then an input vertex.
      auto rank = [&](Index v) {
        const int f = feat_ && v < feat_->vertices.size() ? feat_->vertices[v] : 0;
        return std::make_tuple(int(boundary[v]), f, int(points_[v].kind == SurfacePoint::Kind::Vertex));
      };
      Index s = a, o = b;
      if (rank(b) > rank(a)) std::swap(s, o);
      for (Index f : inc[a])
        for (Index v : faces_[f]) touched[v] = 1;
      for (Index f : inc[b])
        for (Index v : faces_[f]) touched[v] = 1;
      for (Index f : inc[o]) face_edits::substitute(faces_[f], o, s);
      flags_[s] = flags_[s] || flags_[o];
      if (feat_) rename_feature_vertex(*feat_, o, s);
      ++st.collapsed;
    }
    faces_.erase(std::remove_if(faces_.begin(), faces_.end(), [](const auto& f) { return f.size() < 3; }),
                 faces_.end());
  }

  bool collapsible(Index a, Index b, const std::vector<std::vector<Index>>& inc,
                   const std::map<std::pair<Index, Index>, int>& uses, const std::vector<char>& boundary) const {
    // Merging two boundary vertices across the interior would pinch the surface.
    if (boundary[a] && boundary[b] && uses.at(key(a, b)) != 1) return false;
    return face_edits::link_condition(faces_at(inc[a]), faces_at(inc[b]), a, b);
  }

  std::vector<const face_edits::Face*> faces_at(const std::vector<Index>& ids) const {
    std::vector<const face_edits::Face*> out;
    for (Index f : ids) out.push_back(&faces_[f]);
    return out;
  }

  void rebuild() {
    const std::vector<Index> id = face_edits::rebuild_mesh(faces_, m_, points_, flags_);
    if (feat_) renumber_features(*feat_, id, m_.num_vertices());
  }

  PolyMesh& m_;
  std::vector<SurfacePoint>& points_;
  std::vector<char>& flags_;
  double min_;
  OutputFeatures* feat_;
  Faces faces_;
};

}  // namespace

CollapseStats collapse_short_edges(PolyMesh& mesh, std::vector<SurfacePoint>& points, std::vector<char>& flags,
                                   double min_length, OutputFeatures* features) {
  if (points.size() != mesh.num_vertices() || flags.size() != mesh.num_vertices() || !(min_length > 0)) return {};
  if (features && features->vertices.size() != mesh.num_vertices()) features = nullptr;
  return Collapser(mesh, points, flags, min_length, features).run();
}

}  // namespace hquad
