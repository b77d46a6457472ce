#pragma once
// Edits of polygon faces held as vertex lists, shared by the passes that
// collapse output edges (zero-length edges, moves onto feature chains, the
// face repair): the same substitution and the same link condition, so a
// collapse keeps the mesh manifold whichever pass makes it.
#include <vector>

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

}  // namespace hquad::face_edits
