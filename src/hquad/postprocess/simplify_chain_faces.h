#pragma once
// Where a feature chain crosses the net of flow lines at an angle, it cuts
// the net's quads into a triangle and a pentagon (paper section 6.1 keeps
// both). This pass removes most such pairs by moving net vertices onto the
// chain: a vertex next to a chain node is collapsed into it (it moves along
// the surface onto the crease), and a chain node is collapsed into its
// neighbour along the chain where the chain stays straight. A move is made
// only if it raises the share of quads in the faces it touches, keeps every
// touched face well shaped and turned like the surface, and keeps the
// topology (link condition); every vertex stays a point of the input surface
// (survivors keep their own surface point) and every chain stays followed by
// output edges.
#include <vector>

#include "hquad/extract/output_features.h"
#include "hquad/mesh/features.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct ChainSimplifyOptions {
  /// A vertex moves at most this fraction of the mean length of its other
  /// edges (so a face changes shape, not size). Default 1: beyond it the
  /// shared meshes gain no more quads.
  double max_move = 1.0;
  /// A chain or boundary node that lines pass through slides along its
  /// chain at most this fraction of the mean length of its other edges: it
  /// drags the lines' ends along, so the quads there are sheared. Default 0.5.
  double max_slide = 0.5;
  /// A chain or boundary node is dropped only where the input curve between
  /// its two neighbours stays within this fraction of the bounding-box
  /// diagonal of the straight edge replacing its two edges. Default 0.0005
  /// (feature fidelity is judged at 0.002).
  double chain_deviation = 0.001;
  /// Every triangle and quad a move touches keeps all corner angles between
  /// asin(min_sine) and 180 degrees minus that. Default 0.3 (17.5 degrees).
  double min_sine = 0.3;
  /// No vertex ends up with more edges than this. Default 6.
  int max_valence = 6;
  /// The share of quads sought: a move that removes a face is worth this
  /// many quads. Default 0.85.
  double quad_weight = 0.85;
};

struct ChainSimplifyStats {
  std::size_t snaps = 0;          ///< vertices moved onto a chain node
  std::size_t slides = 0;         ///< chain nodes merged into a neighbour along the chain
  std::size_t faces_removed = 0;  ///< faces that vanished (mostly triangles along chains)
  long quads_gained = 0;          ///< quads after minus quads before
};

/// Edits `mesh` in place; `points`, `straight` and `features` follow the
/// vertices (removed vertices are dropped). `input` gives the surface
/// normals the touched faces must agree with, and with `skeleton` (the
/// chains the extraction followed) and its own boundary loops the curves a
/// dropped node must not stray from. Does nothing without chain edges.
ChainSimplifyStats simplify_chain_faces(const TriMesh& input, const FeatureSkeleton* skeleton, PolyMesh& mesh,
                                        std::vector<SurfacePoint>& points, std::vector<char>& straight,
                                        OutputFeatures& features, const ChainSimplifyOptions& options = {});

}  // namespace hquad
