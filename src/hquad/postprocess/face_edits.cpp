#include "hquad/postprocess/face_edits.h"

#include <algorithm>
#include <iterator>

namespace hquad::face_edits {

void substitute(Face& f, Index o, Index s) {
  Face out;
  for (Index v : f) {
    const Index w = v == o ? s : v;
    if (out.empty() || out.back() != w) out.push_back(w);
  }
  while (out.size() > 1 && out.back() == out.front()) out.pop_back();
  f = std::move(out);
}

bool has_edge(const Face& f, Index a, Index b) {
  const std::size_t n = f.size();
  for (std::size_t i = 0; i < n; ++i)
    if ((f[i] == a && f[(i + 1) % n] == b) || (f[i] == b && f[(i + 1) % n] == a)) return true;
  return false;
}

std::vector<Index> neighbours(const std::vector<const Face*>& faces, Index v) {
  std::vector<Index> out;
  for (const Face* f : faces) {
    const std::size_t n = f->size();
    for (std::size_t i = 0; i < n; ++i)
      if ((*f)[i] == v) {
        out.push_back((*f)[(i + 1) % n]);
        out.push_back((*f)[(i + n - 1) % n]);
      }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool link_condition(const std::vector<const Face*>& at_a, const std::vector<const Face*>& at_b, Index a, Index b) {
  std::vector<Index> thirds;
  for (const Face* f : at_a) {
    if (std::find(f->begin(), f->end(), b) == f->end() || std::find(f->begin(), f->end(), a) == f->end()) continue;
    if (!has_edge(*f, a, b)) return false;  // the face would touch itself
    if (f->size() == 3)
      for (Index v : *f)
        if (v != a && v != b) thirds.push_back(v);
  }
  const std::vector<Index> na = neighbours(at_a, a), nb = neighbours(at_b, b);
  std::vector<Index> common;
  std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
  std::sort(thirds.begin(), thirds.end());
  thirds.erase(std::unique(thirds.begin(), thirds.end()), thirds.end());
  return common == thirds;
}

std::vector<Index> rebuild_mesh(std::vector<Face>& faces, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                                std::vector<char>& flags) {
  std::vector<Index> id(mesh.num_vertices(), kInvalid);
  PolyMesh out;
  std::vector<SurfacePoint> pts;
  std::vector<char> fl;
  for (Face& f : faces) {
    if (f.empty()) continue;
    for (Index& v : f) {
      if (id[v] == kInvalid) {
        id[v] = Index(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        pts.push_back(points[v]);
        fl.push_back(flags[v]);
      }
      v = id[v];
    }
    out.add_face(f);
  }
  mesh = std::move(out);
  points = std::move(pts);
  flags = std::move(fl);
  return id;
}

std::vector<char> renumbered(const std::vector<char>& values, const std::vector<Index>& id, std::size_t count) {
  std::vector<char> out(count, 0);
  for (std::size_t v = 0; v < values.size() && v < id.size(); ++v)
    if (id[v] != kInvalid) out[id[v]] = values[v];
  return out;
}

}  // namespace hquad::face_edits
