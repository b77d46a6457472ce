#include "hquad/postprocess/valence_stats.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace hquad {

ValenceStats valence_stats(const PolyMesh& mesh) {
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<char> used(nv, 0), excluded(nv, 0);
  std::vector<std::uint64_t> sides;  // undirected edge keys, one per face side
  sides.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) {
      used[fv[i]] = 1;
      const Index a = fv[i], b = fv[(i + 1) % n];
      if (a == b) continue;
      sides.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  }
  std::sort(sides.begin(), sides.end());
  std::vector<std::size_t> valence(nv, 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j] == sides[i]) ++j;
    const Index a = Index(sides[i] >> 32), b = Index(sides[i] & 0xffffffffu);
    ++valence[a];
    ++valence[b];
    // One side: a boundary edge; three or more: a non-manifold one. Either
    // way its ends are not interior vertices.
    if (j - i != 2) excluded[a] = excluded[b] = 1;
    i = j;
  }
  // A vertex whose faces form more than one fan (two cones touching at a
  // tip) is not interior either: the corners around it are joined when they
  // share a neighbour, and must end up as one group.
  std::vector<std::size_t> start(nv + 1, 0);
  for (Index v : mesh.face_vertices) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::pair<Index, Index>> ring(mesh.face_vertices.size());  // (previous, next) per corner
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) ring[fill[fv[i]]++] = {fv[(i + n - 1) % n], fv[(i + 1) % n]};
  }
  std::vector<std::pair<Index, std::size_t>> keyed;
  std::vector<std::size_t> parent;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t deg = start[v + 1] - start[v];
    if (deg < 2 || excluded[v]) continue;
    keyed.clear();
    for (std::size_t c = 0; c < deg; ++c)
      for (Index w : {ring[start[v] + c].first, ring[start[v] + c].second})
        if (w != v) keyed.push_back({w, c});
    std::sort(keyed.begin(), keyed.end());
    parent.resize(deg);
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    std::size_t fans = deg;
    for (std::size_t k = 1; k < keyed.size(); ++k)
      if (keyed[k].first == keyed[k - 1].first) {
        const std::size_t ra = find(keyed[k].second), rb = find(keyed[k - 1].second);
        if (ra != rb) {
          parent[ra] = rb;
          --fans;
        }
      }
    if (fans > 1) excluded[v] = 1;
  }
  ValenceStats s;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v] || excluded[v]) continue;
    ++s.interior_vertices;
    ++s.histogram[valence[v]];
    s.irregular_vertices += valence[v] != 4;
  }
  return s;
}

}  // namespace hquad
