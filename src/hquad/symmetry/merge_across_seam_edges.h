#pragma once
// Before a part's output is mirrored: an edge inside it whose two ends both
// lie on the seam would get four faces once mirrored (mirror_and_weld
// refuses it). Where the plane grazes the surface (a part nearly tangent to
// the plane, octopus about y at 200 vertices) a net at any spacing can have
// one; the two faces on such an edge are merged into one across it, which
// keeps the part's topology and orientation and makes the edge's ends
// boundary (seam) vertices only.
#include <cstdint>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

struct MergedSeamEdges {
  Index merged = 0;  ///< inner seam edges removed by merging their two faces
  Index left = 0;    ///< inner seam edges whose faces could not be merged (they share another corner)
};

/// For the seam of plane `plane_bit` (bit `plane_bit` of `on_planes`, one
/// flag set per vertex of `mesh`): each edge between two seam vertices used
/// by two faces, neither of which has all its corners on the seam (those
/// lie in the plane and mirror_and_weld drops them), is removed by merging
/// its two faces into one polygon (the first face's corners from the edge's
/// end round to its start, then the second's). Left as it is, and counted
/// in `left`: an edge whose faces share a corner besides its two ends (the
/// merged face would repeat a vertex), and one with an end that has no
/// seam edge on the boundary (merged, that end would be welded to its
/// mirror copy at a point only). Edges are taken in the
/// order of their (smaller, larger) vertex pair, so the result depends on
/// the mesh alone. Vertex numbering is kept; the merged face takes the
/// place of the first of the two, the second is removed.
MergedSeamEdges merge_across_inner_seam_edges(PolyMesh& mesh, const std::vector<std::uint8_t>& on_planes,
                                              int plane_bit);

}  // namespace hquad
