#pragma once
// Removes edges of (near) zero length from an extracted polygon mesh. Where
// two nodes of the flow-line graph land a rounding error apart (a line
// crossing a chain next to a chain vertex, an isoline kept a hair off a
// vertex), the graph is right but the polygon mesh has an edge nobody can
// see and faces of zero area. Collapsing such an edge keeps every vertex on
// the input surface (the survivor is one of the two) and, under the link
// condition, keeps the topology.
#include <vector>

#include "hquad/extract/output_features.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct CollapseStats {
  std::size_t collapsed = 0;  ///< edges collapsed
  std::size_t refused = 0;    ///< short edges kept because collapsing them would change the topology
};

/// Collapses every edge shorter than `min_length` (model units) whose
/// collapse keeps the mesh manifold: the two ends' common neighbours are
/// exactly the third corners of the triangles on the edge, no face holds both
/// ends apart from along the edge, and a boundary vertex is never merged
/// into the interior. The survivor is a boundary vertex before an interior
/// one, then a feature corner, then a chain node, then an input vertex, else
/// the lower index. `points`, `flags` and `features` (per vertex; `features`
/// may be null) follow the vertices; unreferenced vertices are removed.
CollapseStats collapse_short_edges(PolyMesh& mesh, std::vector<SurfacePoint>& points, std::vector<char>& flags,
                                   double min_length, OutputFeatures* features = nullptr);

}  // namespace hquad
