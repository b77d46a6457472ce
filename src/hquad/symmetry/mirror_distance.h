#pragma once
// How far a surface is from being mirror symmetric: the largest distance
// from the mirror image of a vertex to the surface.
#include "hquad/mesh/tri_mesh.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad {

struct MirrorDistance {
  double max_distance = 0;   ///< model units
  double mean_distance = 0;  ///< model units, over the vertices
  Index worst_vertex = kInvalid;  ///< mesh vertex whose mirror image is farthest from the surface
};

/// Mirrors every vertex of `mesh` in `plane` (model coordinates) and
/// measures its distance to the nearest point of the surface, with a
/// uniform grid of the faces so the cost stays near linear.
MirrorDistance mirror_distance(const TriMesh& mesh, const SymmetryPlane& plane);

}  // namespace hquad
