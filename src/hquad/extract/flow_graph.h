#pragma once
// Output mesh extraction (paper section 6): the crossings of gradient lines
// and isolines, together with line ends on boundaries, extrema, saddles and
// extremal plateaus, form a graph embedded on the surface. Its faces, traced
// with a rotation system, are the output polygons; faces around a point
// extremum become a triangle fan.
#include <string>
#include <vector>

#include "hquad/extract/output_features.h"
#include "hquad/mesh/features.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/seeding.h"

namespace hquad {

struct ExtractOptions {
  /// On boundaries, extra output vertices are added at input boundary vertices
  /// where consecutive nodes are farther apart than this many times the local
  /// spacing, so output boundaries follow input boundaries. Default 1.5.
  double boundary_gap = 1.5;
  /// Feature chains get extra output vertices at input vertices wherever the
  /// output edge would stray farther than this fraction of the bounding-box
  /// diagonal from the chain. Each one makes the faces on both sides odd, so
  /// only where needed. Default 0.0015.
  double feature_deviation = 0.0015;
  /// Feature chains get extra output vertices where consecutive nodes are
  /// farther apart than this many times the local spacing. Default 3.
  double feature_gap = 3.0;
  /// Consecutive nodes of a feature chain closer than this many times the
  /// local spacing are merged into one (paper section 6.1). Default 0.35.
  double feature_merge = 0.35;
  /// A crossing of two flow lines closer than this many times the local
  /// spacing to a feature node it is joined to is contracted into it, so no
  /// sliver is left between a crease and a line running next to it. Default 0.45.
  double feature_contract = 0.45;
  /// A node made on a boundary loop after the loop's edges (a feature corner
  /// where a crease meets the rim) is spliced into the rim edge that spans
  /// it, so it is a vertex of the output's boundary. Off for the part of a
  /// symmetric remesh, whose rims are mostly the seam: a crease crossing the
  /// plane does not end there on the whole surface, and the seam's corners
  /// are mended after the mirror (mend_seam_corners). Default true.
  bool splice_rim_corners = true;
  /// A closed isoline the clean-up leaves with two edges between the same two
  /// nodes (a line piece that crossed it was stopped on both sides and
  /// removed) is dropped: its two arcs would be one output edge of four
  /// faces. Default false: the pipeline turns it on for a second pass of its
  /// rounds when every round of the first failed (remesh_net), since turning
  /// it on everywhere changes which rounds other runs keep, not always for the
  /// better (octopus at 2000 vertices: one inverted face).
  bool drop_thin_rings = false;
};

struct ExtractStats {
  std::size_t crossings = 0;     ///< gradient-isoline crossings
  std::size_t line_ends = 0;     ///< nodes where lines end on boundaries, extrema, saddles, plateaus
  std::size_t removed_dangling = 0, merged_degree2 = 0, removed_digons = 0;
  std::size_t removed_rings = 0; ///< closed isolines left with two edges by the clean-up, dropped (drop_thin_rings)
  std::size_t fans = 0;          ///< faces around point extrema split into fans
  std::size_t t_junctions = 0;   ///< ends of stopped lines (T-junctions and L corners)
  std::size_t split_faces = 0;   ///< faces touching themselves, split by a chord
  std::size_t feature_nodes = 0; ///< nodes on feature chains (line crossings, corners, inserted chain vertices)
  std::size_t feature_contractions = 0;  ///< nodes merged into feature nodes
};

struct ExtractResult {
  PolyMesh mesh;                            ///< model coordinates, faces CCW about the surface normal
  std::vector<SurfacePoint> vertex_points;  ///< where each output vertex lies on the input surface
  /// 1 where a vertex is the end of a stopped line: a T-junction (a straight
  /// angle of the neighbouring polygon) or an L corner (two lines end there).
  std::vector<char> straight_vertices;
  /// Output vertices on feature chains and edges along them (empty without features).
  OutputFeatures features;
  ExtractStats stats;
};

/// Builds the output polygon mesh from the traced lines. `h` is the local
/// spacing per vertex (for boundary node spacing). With `features`, every
/// point where a line meets a feature chain is an output vertex, consecutive
/// ones along a chain are joined by output edges, and corners are output
/// vertices (paper sections 5.4 and 6.1).
ExtractResult extract_mesh(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g2,
                           const FlowNet& net, const CriticalSeeds& critical, const VertexData<double>& h,
                           const ExtractOptions& options = {}, const FeatureSkeleton* features = nullptr);

}  // namespace hquad
