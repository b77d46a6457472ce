#pragma once
// A minimal mesh of one input component: its triangles collapsed onto its own
// vertices (half-edge collapses in the order of the quadric error of
// Garland and Heckbert, 1997), for a part far smaller than the net's spacing
// or one no net fits. Every vertex is an input vertex (on the surface), the
// faces keep the input's orientation, the topology and the boundary loops
// are the part's, and no collapse is taken that turns a face far from its
// normal or against the input's normal at one of its corners, leaves a face
// of no area or two faces on the same three vertices:
// a closed part keeps a volume (never the flat pair of back-to-back
// triangles a net wrapped round it can leave).
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct MinimalPartOptions {
  /// Vertices to stop at (at least 4, the tetrahedron). Collapses stop
  /// earlier where none is allowed (a part of few triangles keeps them).
  /// Default 8.
  Index target_vertices = 8;
  /// A collapse is refused when it turns a face's normal by more than this
  /// many degrees (finite, in (0, 180)): beyond a right angle a face would
  /// face inwards. Default 60.
  double max_normal_turn_deg = 60.0;
};

/// The triangles of input component `component` of `m` after the collapses,
/// as input vertex ids (a subset of the component's vertices), in a
/// deterministic order. Throws InternalError for a component out of range.
std::vector<Triangle> minimal_part_mesh(const TriMesh& m, Index component, const MinimalPartOptions& options = {});

}  // namespace hquad
