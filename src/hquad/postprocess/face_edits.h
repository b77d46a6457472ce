#pragma once
// Edits of polygon faces held as vertex lists, shared by the passes that
// collapse output edges (zero-length edges, moves onto feature chains, the
// face repair): the same substitution and the same link condition, so a
// collapse keeps the mesh manifold whichever pass makes it.
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"
#include "hquad/types.h"

namespace hquad::face_edits {

using Face = std::vector<Index>;

/// Replaces o by s in f and drops the repeats that leaves (a triangle on the
/// collapsed edge keeps two corners: the caller removes it).
void substitute(Face& f, Index o, Index s);

/// True if a and b are consecutive corners of f (either way round).
bool has_edge(const Face& f, Index a, Index b);

/// The distinct vertices joined to v by an edge of one of `faces`, sorted
/// (faces that do not hold v add nothing).
std::vector<Index> neighbours(const std::vector<const Face*>& faces, Index v);

/// The link condition for collapsing edge a-b, given the faces around a and
/// the faces around b: every face holding both holds them as an edge, and
/// the common neighbours of a and b are exactly the third corners of the
/// triangles on the edge.
bool link_condition(const std::vector<const Face*>& at_a, const std::vector<const Face*>& at_b, Index a, Index b);

/// Replaces `mesh` by the mesh of `faces` (empty ones skipped, corners
/// renumbered in place) with only the vertices they use, in order of first
/// use; `points` and `flags` follow. Returns each old vertex's new index
/// (kInvalid where no face uses it), for other per-vertex data to follow.
std::vector<Index> rebuild_mesh(std::vector<Face>& faces, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                                std::vector<char>& flags);

/// `values` per old vertex, renumbered by `id` (as rebuild_mesh returns) to
/// `count` vertices.
std::vector<char> renumbered(const std::vector<char>& values, const std::vector<Index>& id, std::size_t count);

}  // namespace hquad::face_edits
