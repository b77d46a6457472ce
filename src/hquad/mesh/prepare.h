#pragma once
// Mesh preparation: turns what a file holds into the clean, consistently
// oriented manifold TriMesh the pipeline needs, repairing what can be
// repaired without guessing and reporting every repair.
#include <string>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct PrepareOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are
  /// merged (STL files are triangle soups and depend on it). 0 disables
  /// welding. Default 1e-7.
  double weld_tolerance = 1e-7;
  /// Refuse an edge shared by more than two faces (TopologyError) instead of
  /// cutting it into manifold sheets. Default false: cut and report
  /// `non_manifold_edges_split`.
  bool strict = false;
};

/// What preparation changed, as counts.
struct RepairReport {
  Index welded = 0;            ///< vertices merged into another vertex
  Index degenerate_faces = 0;  ///< faces removed: repeated index after welding, or zero area
  Index unreferenced = 0;      ///< vertices used by no face, dropped
  Index flipped = 0;           ///< faces reversed to orient their component consistently
  Index split_vertices = 0;    ///< copies made to split non-manifold (pinched) vertices
  Index triangulated_polygons = 0;  ///< input polygons with more than 3 corners
  Index edge_splits = 0;       ///< neighbour edges split to close the gap a zero-area face left
  Index non_manifold_edges_split = 0;  ///< edges of more than two faces cut into manifold sheets
};

struct PreparedMesh {
  TriMesh mesh;  ///< recentred: model coordinates = position + mesh.origin()
  /// For each vertex of the input file (0-based, as read): its mesh vertex,
  /// or kInvalid when it was dropped (unreferenced). Welded vertices share one.
  std::vector<Index> input_to_mesh;
  /// For each mesh vertex: the input vertex it came from (the first one welded into it).
  std::vector<Index> mesh_to_input;
  RepairReport repairs;
};

/// Prepares `input` (any polygons; indices already range-checked or checked
/// here): recentres, welds, triangulates polygons, removes degenerate faces
/// (closing the gap a zero-area face leaves by splitting its neighbour),
/// drops unreferenced vertices, cuts edges shared by more than two faces into
/// manifold sheets (pair_halfedges; unless `options.strict`), orients each
/// component consistently (keeping the orientation of the larger part, by
/// area), splits non-manifold vertices, and builds the TriMesh.
/// Throws InputError (empty mesh, non-finite coordinate, bad index, nothing
/// left after repair) or TopologyError (non-manifold edge in strict mode or
/// one the cut cannot separate, non-orientable component) naming the input
/// vertex or edge; OptionError on a bad tolerance.
PreparedMesh prepare_mesh(const PolyMesh& input, const PrepareOptions& options = {});

}  // namespace hquad
