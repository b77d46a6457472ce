#pragma once
// Cuts a triangle mesh along a plane and keeps the part on the positive
// side, with the cut as boundary: the half a symmetric remesh works on.
#include <cstdint>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad {

struct CutOptions {
  /// A vertex closer to the plane than this fraction of a crossing edge's
  /// length (along the edge) is moved onto the plane instead of cutting the
  /// edge next to it: a cut that close would leave a sliver triangle, whose
  /// cotan weights spoil the field. The vertex moves by at most this fraction
  /// of the edge, along the plane normal. Default 0.1.
  double snap_fraction = 0.1;
};

struct CutMesh {
  PolyMesh mesh;  ///< triangles of the kept side, model coordinates
  /// Per vertex: bit k set when it lies on plane k (of the planes cut so
  /// far, by the `plane_bit` each cut was given), exactly for axis planes.
  std::vector<std::uint8_t> on_planes;
  /// Per vertex: the vertex of the mesh that was cut it comes from, or
  /// kInvalid for a vertex made where the plane crosses an edge.
  std::vector<Index> source;
  Index new_vertices = 0;      ///< made on crossing edges
  Index snapped_vertices = 0;  ///< moved onto the plane (CutOptions::snap_fraction)
};

/// Cuts `mesh` (triangles only) by `plane` and keeps the side the normal
/// points to. `on_planes` (empty or one entry per vertex) carries the flags
/// of earlier cuts; the vertices on this plane get bit `plane_bit`.
/// Throws OptionError when the plane misses the mesh (every vertex on one
/// side, or none strictly on the kept side) and InternalError for a face
/// that is not a triangle.
CutMesh cut_by_plane(const PolyMesh& mesh, const std::vector<std::uint8_t>& on_planes, const SymmetryPlane& plane,
                     int plane_bit, const CutOptions& options = {});

}  // namespace hquad
