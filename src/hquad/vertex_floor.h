#pragma once
// The fewest vertices a valid output of an input can have: every input
// component is written (issue 12), each at least as its smallest valid
// mesh, so a target below their sum cannot be met and the run says so
// instead of missing it silently.
#include <cstddef>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

/// A lower bound on the vertices of a valid mesh of a component with
/// Euler characteristic `chi` and `boundary_loops` rims, as hquad writes
/// one: at least 4 (a minimal part mesh stops at the tetrahedron); a closed
/// surface at least ceil((7 + sqrt(49 - 24 chi)) / 2) (Heawood's bound for
/// a triangulation: 7 for a torus); each rim at least 3 vertices of its
/// own; and with its rims filled the closed bound again.
std::size_t smallest_mesh_vertices(long chi, std::size_t boundary_loops);

/// smallest_mesh_vertices of one component of a mesh.
std::size_t smallest_mesh_vertices(const TriMesh::ComponentInfo& c);

/// smallest_mesh_vertices summed over the components of `m`.
std::size_t vertex_floor(const TriMesh& m);

}  // namespace hquad
