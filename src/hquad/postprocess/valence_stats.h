#pragma once
// The structure of a polygon mesh as a modeller reads it: how many interior
// vertices have a valence other than 4, and the histogram of valences.
// Counted as the independent evaluator (qmeval) counts them, so the report
// and the evaluator agree: a vertex is interior when some face uses it, no
// boundary edge (one face side) ends at it, no non-manifold edge (three or
// more face sides) ends at it and its faces form one edge-connected fan;
// its valence is the number of distinct edges at it.
#include <cstddef>
#include <map>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

struct ValenceStats {
  std::size_t interior_vertices = 0;
  /// Interior vertices whose valence is not 4.
  std::size_t irregular_vertices = 0;
  /// Valence -> number of interior vertices with it.
  std::map<std::size_t, std::size_t> histogram;
};

/// Valence statistics of `mesh` (faces of any size; a face side from a
/// vertex to itself is no edge). Never throws on a valid PolyMesh.
ValenceStats valence_stats(const PolyMesh& mesh);

}  // namespace hquad
