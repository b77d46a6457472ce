#include "hquad/symmetry/merge_across_seam_edges.h"

#include <algorithm>
#include <map>
#include <utility>

#include "hquad/errors.h"

namespace hquad {
namespace {

struct SeamEdgeFaces {
  std::size_t faces[2] = {0, 0};
  int uses = 0;
};

// The first inner seam edge (in key order) whose two faces can be merged,
// merged; false when none is left. `skipped` collects edges that cannot be.
bool merge_one(std::vector<std::vector<Index>>& faces, std::vector<char>& removed, const std::vector<char>& seam,
               std::map<std::pair<Index, Index>, char>& skipped) {
  std::map<std::pair<Index, Index>, SeamEdgeFaces> edges;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (removed[f]) continue;
    const std::vector<Index>& c = faces[f];
    // A face in the plane is dropped by mirror_and_weld: its edges are no
    // inner edges of what is mirrored.
    if (std::all_of(c.begin(), c.end(), [&](Index v) { return seam[v] != 0; })) continue;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Index a = c[i], b = c[(i + 1) % c.size()];
      if (!seam[a] || !seam[b]) continue;
      SeamEdgeFaces& e = edges[std::minmax(a, b)];
      if (e.uses < 2) e.faces[e.uses] = f;
      ++e.uses;
    }
  }
  // A seam vertex with no seam edge on the boundary would be welded to its
  // copy at a point only (a pinch): the merge is for ends of an edge that
  // already lie on a seam stretch.
  std::vector<char> on_stretch(seam.size(), 0);
  for (const auto& [key, e] : edges)
    if (e.uses == 1) on_stretch[key.first] = on_stretch[key.second] = 1;
  for (const auto& [key, e] : edges) {
    if (e.uses != 2 || e.faces[0] == e.faces[1] || skipped.count(key)) continue;
    if (!on_stretch[key.first] || !on_stretch[key.second]) {
      skipped.emplace(key, 1);
      continue;
    }
    std::vector<Index>& f1 = faces[e.faces[0]];
    const std::vector<Index>& f2 = faces[e.faces[1]];
    // f1 runs a -> b, f2 b -> a (the mesh is oriented); rotate f1 to start
    // at b (so it ends at a) and f2 to start at a (so it ends at b).
    auto position = [](const std::vector<Index>& c, Index v) {
      return std::size_t(std::find(c.begin(), c.end(), v) - c.begin());
    };
    Index a = key.first, b = key.second;
    if (f1[(position(f1, a) + 1) % f1.size()] != b) std::swap(a, b);
    std::vector<Index> merged;
    merged.reserve(f1.size() + f2.size() - 2);
    for (std::size_t i = 0, s = position(f1, b); i < f1.size(); ++i) merged.push_back(f1[(s + i) % f1.size()]);
    for (std::size_t i = 1, s = position(f2, a); i + 1 < f2.size(); ++i) merged.push_back(f2[(s + i) % f2.size()]);
    std::vector<Index> sorted = merged;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      skipped.emplace(key, 1);
      continue;
    }
    f1 = std::move(merged);
    removed[e.faces[1]] = 1;
    return true;
  }
  return false;
}

}  // namespace

MergedSeamEdges merge_across_inner_seam_edges(PolyMesh& mesh, const std::vector<std::uint8_t>& on_planes,
                                              int plane_bit) {
  HQUAD_ASSERT(on_planes.size() == mesh.num_vertices(), "merge_across_inner_seam_edges: one flag per vertex");
  const std::uint8_t bit = std::uint8_t(1u << plane_bit);
  std::vector<char> seam(on_planes.size(), 0);
  for (std::size_t v = 0; v < seam.size(); ++v) seam[v] = (on_planes[v] & bit) != 0;
  std::vector<std::vector<Index>> faces(mesh.num_faces());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  std::vector<char> removed(faces.size(), 0);
  std::map<std::pair<Index, Index>, char> skipped;
  MergedSeamEdges out;
  // Each merge removes a face, so this ends; rebuilding the edge map each
  // time is cheap for the few edges a net has on its seam.
  while (merge_one(faces, removed, seam, skipped)) ++out.merged;
  out.left = Index(skipped.size());
  if (out.merged == 0) return out;  // the mesh is left as it is, byte for byte
  PolyMesh result;
  result.positions = std::move(mesh.positions);
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (!removed[f]) result.add_face(faces[f]);
  mesh = std::move(result);
  return out;
}

}  // namespace hquad
