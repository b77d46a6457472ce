#include "hquad/mesh/edge_paths.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace hquad {

std::vector<double> edge_distances(const TriMesh& mesh, const std::vector<Index>& sources, Index stop_at,
                                   std::vector<Index>* predecessor, double max_distance) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(mesh.num_vertices(), inf);
  if (predecessor) predecessor->assign(mesh.num_vertices(), kInvalid);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (Index s : sources) {
    dist[s] = 0;
    queue.emplace(0.0, s);
  }
  auto relax = [&](Index v, Index w) {
    const double d = dist[v] + (mesh.position(w) - mesh.position(v)).norm();
    if (!(d <= max_distance)) return;
    // Ties go to the smaller predecessor so paths do not depend on heap order.
    if (d < dist[w] || (predecessor && d == dist[w] && v < (*predecessor)[w])) {
      const bool improved = d < dist[w];
      dist[w] = d;
      if (predecessor) (*predecessor)[w] = v;
      if (improved) queue.emplace(d, w);
    }
  };
  while (!queue.empty()) {
    const double d = queue.top().first;
    const Index v = queue.top().second;
    queue.pop();
    if (d > dist[v]) continue;
    if (v == stop_at) break;
    mesh.for_each_neighbour(v, [&](Index w) { relax(v, w); });
  }
  return dist;
}

std::vector<Index> shortest_edge_path(const TriMesh& mesh, Index a, Index b) {
  std::vector<Index> pred;
  const std::vector<double> dist = edge_distances(mesh, {a}, b, &pred);
  if (dist[b] == std::numeric_limits<double>::infinity()) return {};
  std::vector<Index> path{b};
  while (path.back() != a) path.push_back(pred[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

std::pair<Index, Index> approximate_diameter(const TriMesh& mesh, Index v) {
  auto farthest = [&](Index s) {
    const std::vector<double> d = edge_distances(mesh, {s});
    Index best = s;
    for (Index w = 0; w < mesh.num_vertices(); ++w)
      if (d[w] != std::numeric_limits<double>::infinity() && d[w] > d[best]) best = w;
    return best;
  };
  const Index a = farthest(v);
  return {a, farthest(a)};
}

}  // namespace hquad
