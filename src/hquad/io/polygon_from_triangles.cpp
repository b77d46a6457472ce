// A polygon back from its triangulation (the record glTF output keeps, see
// gltf_internal.h): the boundary cycle of the triangulated disk.
#include <algorithm>
#include <utility>
#include <vector>

#include "hquad/io/gltf_internal.h"

namespace hquad::io_internal {

bool polygon_from_triangles(const Triangle* triangles, std::size_t n, std::vector<Index>& out) {
  out.clear();
  if (n < 3) return false;
  if (n == 3) {
    out.assign(triangles[0].begin(), triangles[0].end());
    return true;
  }
  // Interior edges appear once in each direction; the boundary once.
  std::vector<std::pair<Index, Index>> edges;
  edges.reserve(3 * (n - 2));
  for (std::size_t t = 0; t < n - 2; ++t)
    for (int k = 0; k < 3; ++k) edges.emplace_back(triangles[t][k], triangles[t][(k + 1) % 3]);
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  std::vector<std::pair<Index, Index>> boundary;
  for (const auto& e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(e.second, e.first))) boundary.push_back(e);
  if (boundary.size() != n) return false;
  // One outgoing boundary edge per corner, or the cycle is ambiguous.
  for (std::size_t i = 1; i < n; ++i)
    if (boundary[i].first == boundary[i - 1].first) return false;
  const Index start = triangles[0][0];
  Index v = start;
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = std::lower_bound(boundary.begin(), boundary.end(), std::make_pair(v, Index{0}));
    if (it == boundary.end() || it->first != v) return false;
    out.push_back(v);
    v = it->second;
    if (v == start && i + 1 < n) return false;
  }
  return v == start;
}

}  // namespace hquad::io_internal
