#pragma once
// Before a part's output is mirrored: its vertices that lie on the cut but
// inside the output (not on its boundary) are made seam vertices or taken
// out. Such a vertex sits at a corner of the part, where the cut meets a
// sharp feature or the input's boundary, and the output's boundary cuts
// across that corner; left alone, its mirror image would land on it.
#include <cstdint>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

struct MendedSeamCorners {
  Index corners_cut = 0;         ///< faces shortened so the seam runs through the vertex
  Index vertices_dissolved = 0;  ///< two-face vertices taken out of their faces
  Index left = 0;                ///< inner vertices on the cut that neither pattern fitted
};

/// `on_planes` holds the seam flags of each vertex of `mesh` (bit k: on the
/// output's boundary on plane k), `inner_on_planes` the planes an inner
/// vertex lies on. For each inner vertex v on plane k:
/// - if v has exactly two faces, each with 4 or more corners, it is taken
///   out of both (a second node at the place of a corner's seam vertex; it
///   is left unused, and mirror_and_weld drops it);
/// - else if a face of v has two seam vertices u, w following v (or
///   preceding it) with u-w a boundary edge, u is taken out of that face
///   (the face is dropped if it was a triangle): the boundary then runs
///   u-v-w and v becomes a seam vertex (flag set).
/// Faces never shrink below 3 corners; vertices keep their numbering.
MendedSeamCorners mend_seam_corners(PolyMesh& mesh, std::vector<std::uint8_t>& on_planes,
                                    const std::vector<std::uint8_t>& inner_on_planes);

}  // namespace hquad
