#pragma once
// The second half of a symmetric remesh: the mesh made on the kept side,
// its vertices on the plane snapped exactly onto it, mirrored (faces
// reversed so the copy is oriented the same way round the whole surface)
// and welded to it along the seam by index.
#include <cstdint>
#include <vector>

#include "hquad/errors.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad {

/// mirror_and_weld's refusal of an edge between two seam vertices inside
/// the half: a net too coarse for the part (a finer one does not have it).
class InnerSeamEdgeError : public InternalError {
 public:
  using InternalError::InternalError;
};

struct MirroredMesh {
  PolyMesh mesh;
  /// Per vertex, the flags of the half (the copy of a vertex has its flags:
  /// the planes of one run are orthogonal, so mirroring in one keeps the
  /// points of the others on them).
  std::vector<std::uint8_t> on_planes;
  /// Per vertex of the half's extra per-vertex data, copied to the mirror.
  std::vector<char> straight_vertices;
  /// For each vertex: its mirror image's index (itself on the seam).
  std::vector<Index> mirror_of;
  Index seam_vertices = 0;
  /// Faces of the half with every corner on the seam, left out: they lie in
  /// the plane, on their own mirror image.
  Index faces_in_plane = 0;
};

/// Mirrors `half` in `plane` and welds the copy to it at the vertices with
/// bit `plane_bit` set in `on_planes`: those are projected onto the plane
/// (exactly for an axis plane) and shared by both copies. Faces whose
/// corners all lie on the seam are left out first (they lie in the plane,
/// on their own mirror image: an ear of the net at the cut), with the
/// vertices only they used; the half's vertices keep their order, the
/// copies of the others follow. `straight_vertices` (empty or one per vertex) is carried along.
/// Throws InnerSeamEdgeError when the result would not be a manifold along the
/// seam (an edge of the half between two seam vertices that is not on its
/// boundary would get four faces).
MirroredMesh mirror_and_weld(const PolyMesh& half, const std::vector<std::uint8_t>& on_planes,
                             const std::vector<char>& straight_vertices, const SymmetryPlane& plane, int plane_bit);

}  // namespace hquad
