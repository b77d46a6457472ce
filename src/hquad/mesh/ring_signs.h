#pragma once
// How a scalar field behaves on the ring of one vertex: the piecewise-linear
// classification of a vertex (extremum, regular point, saddle) that seeding
// and tracing both need for a single vertex.
#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct RingSigns {
  /// Changes between above and below v along its neighbours in rotation
  /// order, skipping neighbours tied with v; round the ring for an interior
  /// vertex, along the open fan for a boundary one.
  int changes = 0;
  bool ties = false;      ///< some neighbour has exactly v's value
  bool any = false;       ///< some neighbour differs from v
};

RingSigns ring_signs(const TriMesh& m, const VertexData<double>& u, Index v);

/// v is a saddle: no neighbour ties with it and its neighbours change
/// between above and below at least 4 times round an interior vertex (index
/// 1 - changes / 2 < 0), or at least twice along a boundary vertex's fan.
bool is_saddle_vertex(const TriMesh& m, const VertexData<double>& u, Index v);

}  // namespace hquad
