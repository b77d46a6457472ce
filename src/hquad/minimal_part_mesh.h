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
  /// Where the collapses stop above target_vertices, go on with that bound
  /// raised to 90, 120 and 150 degrees in turn, each face facing the mean
  /// of its corners' input normals (not each of them: a thin part's rim
  /// normals stop every collapse across it) and a closed part keeping a
  /// quarter of the volume the 60 degree collapses left, so outwards. For a part given fewer vertices
  /// than a small target can spare (ogre at 300: 36 studs that stop at 8 to
  /// 13 vertices, 4 asked; the octopus's eyes at 23 to 29 for 8). Default off.
  bool relax_turn = false;
};

/// The triangles of input component `component` of `m` after the collapses,
/// as input vertex ids (a subset of the component's vertices), in a
/// deterministic order. Throws InternalError for a component out of range.
std::vector<Triangle> minimal_part_mesh(const TriMesh& m, Index component, const MinimalPartOptions& options = {});

struct QuadPairingOptions {
  /// Two triangles are joined only if their normals differ by at most this
  /// many degrees (in [0, 180)): a quad folded further has no one side
  /// facing out, and its corners leave the plane that judges it. Default 30:
  /// at 45 the octopus at 5000 gets quad fraction 0.882 (0.873 at 30), but
  /// the rounds' judge of folded faces sees the more folded quads, so other
  /// rounds win: at 2000, 2650 vertices instead of 2111 and an inverted face.
  double max_fold_deg = 30.0;
  /// ... and every corner of the quad lies within this many degrees of a
  /// right angle (in [0, 90)): the quad is convex and no corner is a
  /// sliver's. Default 60 (corners between 30 and 150 degrees).
  double max_corner_deviation_deg = 60.0;
};

/// The faces of `triangles` (consistently oriented, vertex ids of `m`, e.g.
/// a minimal_part_mesh) with pairs of triangles across an edge joined into
/// quads: a greedy matching, the best shaped pair first (smallest largest
/// corner deviation from 90 degrees, then smallest fold, then the edge's
/// vertex ids: one order on every machine), each triangle in one quad at
/// most. A quad keeps the triangles' orientation and corners (a, d, b, c
/// for a-b-c and b-a-d), so the topology and the vertices are those of the
/// triangles; unpaired triangles are kept. Faces come in the order of their
/// first triangle. Throws InternalError for a bound out of range.
std::vector<std::vector<Index>> pair_triangles_into_quads(const TriMesh& m, const std::vector<Triangle>& triangles,
                                                          const QuadPairingOptions& options = {});

}  // namespace hquad
