#pragma once
// Shortest paths along mesh edges (Dijkstra with Euclidean edge lengths):
// joining constraint points into curves, and approximate surface diameters.
#include <limits>
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

/// Edge-graph distance from `sources` to every vertex (infinity where unreachable,
/// or farther than `max_distance`: the search then only visits what is closer).
/// If `stop_at` is valid, the search ends once that vertex is settled.
std::vector<double> edge_distances(const TriMesh& mesh, const std::vector<Index>& sources,
                                   Index stop_at = kInvalid, std::vector<Index>* predecessor = nullptr,
                                   double max_distance = std::numeric_limits<double>::infinity());

/// Vertices of a shortest edge path from a to b, both included; empty when b
/// cannot be reached from a (different components).
std::vector<Index> shortest_edge_path(const TriMesh& mesh, Index a, Index b);

/// Ends of an approximate diameter of v's component: a double sweep (the
/// farthest vertex from v, then the farthest from that). Returns {first, second}.
std::pair<Index, Index> approximate_diameter(const TriMesh& mesh, Index v);

}  // namespace hquad
