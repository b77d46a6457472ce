#pragma once
// Topology checks of a polygon mesh: the validator every output goes through
// before it is written (a failure is an internal error, never a broken file).
#include <string>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

struct MeshCheck {
  Index vertices = 0;              ///< referenced vertices
  Index edges = 0, faces = 0;
  Index boundary_edges = 0;        ///< edges used by one face
  Index boundary_loops = 0;
  Index nonmanifold_edges = 0;     ///< edges used by more than two faces
  Index inconsistent_edges = 0;    ///< edges used twice in the same direction
  Index repeated_vertex_faces = 0; ///< faces visiting a vertex twice
  Index nonmanifold_vertices = 0;  ///< vertices whose faces form more than one fan
  Index components = 0;
  std::vector<long> component_euler;  ///< V - E + F per connected component (by faces)
  std::vector<Index> faces_by_size;   ///< faces_by_size[k] = number of k-gons
  long euler_characteristic() const;
  /// Manifold, consistently oriented, no face repeating a vertex.
  bool manifold() const {
    return nonmanifold_edges == 0 && inconsistent_edges == 0 && repeated_vertex_faces == 0 && nonmanifold_vertices == 0;
  }
  bool closed() const { return boundary_edges == 0; }
};

/// Counts everything above.
MeshCheck check_mesh(const PolyMesh& mesh);

/// Vertices lying on the interior of an edge they are not an end of, within
/// relative_tolerance times the bounding-box diagonal (cracks a renderer or
/// solver would see; the independent evaluator's definition of a T-junction).
/// The straight-angle corners of hquad's non-conforming output are corners of
/// every face around them, so they are not counted.
std::size_t count_t_junctions(const PolyMesh& mesh, double relative_tolerance = 1e-6);

/// Number of distinct edges at each vertex.
std::vector<int> vertex_valences(const PolyMesh& mesh);

}  // namespace hquad
