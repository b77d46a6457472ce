#include "hquad/vertex_floor.h"

#include <algorithm>
#include <cmath>

namespace hquad {

namespace {

// Heawood's bound: a triangulated closed surface of Euler characteristic
// chi has E = 3 (V - chi) edges, at most V (V - 1) / 2 of them.
std::size_t closed_bound(long chi) {
  const double v = std::ceil((7.0 + std::sqrt(std::max(0.0, 49.0 - 24.0 * double(chi)))) / 2.0);
  return std::size_t(std::max(4.0, v));
}

}  // namespace

std::size_t smallest_mesh_vertices(long chi, std::size_t boundary_loops) {
  if (boundary_loops == 0) return closed_bound(chi);
  // A rim is a loop of at least 3 edges, rims share no vertex; a fan on
  // each rim would close the surface with one vertex per rim.
  const long filled_chi = chi + long(boundary_loops);
  const std::size_t filled = closed_bound(filled_chi);
  const std::size_t rims = 3 * boundary_loops;
  return std::max({std::size_t(4), rims, filled > boundary_loops ? filled - boundary_loops : std::size_t(0)});
}

std::size_t smallest_mesh_vertices(const TriMesh::ComponentInfo& c) {
  return smallest_mesh_vertices(c.euler_characteristic, c.boundary_loops);
}

std::size_t vertex_floor(const TriMesh& m) {
  std::size_t n = 0;
  for (const TriMesh::ComponentInfo& c : m.components()) n += smallest_mesh_vertices(c);
  return n;
}

}  // namespace hquad
