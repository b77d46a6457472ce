#pragma once
// A mesh of quads and triangles (the conforming output) made all quads at
// its own density (the --quads-only output): the triangles are paired
// through strips of quads. A triangle's side starts a strip that runs
// straight through the quads beyond it (in at one side, out at the opposite
// one) until it reaches another triangle or the boundary; a set of strips
// in which every triangle ends an odd number of them (a T-join of the strip
// graph, which exists since a closed component has an even number of
// triangles: its degree sum 3 T + 4 Q is twice its edges) is chosen short.
// Each quad a strip crosses is cut in two through new vertices at the
// midpoints of the sides it crosses; a triangle ending one strip is merged
// into the quad beyond it, whose cut then runs from the triangle's far
// corner (two adjacent triangles ending the same strip become one quad);
// a triangle ending three, and a quad crossed twice, are split around a
// centre (the connectivity of a Catmull-Clark step). No old vertex moves,
// new vertices lie on the input surface (on the boundary or chain for
// sides along one), and the topology is kept. Unlike split_into_quads (four
// times the vertices) the count grows by a third or so (29-56% on the
// shared meshes, the strips being long), so the net is traced much finer.
#include <vector>

#include "hquad/mesh/features.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct PairOddFacesOptions {
  /// Cost of a strip: the quads it crosses, plus one, plus this for every
  /// side it cuts whose ends are both feature vertices (a chain edge cut
  /// keeps the chain, but its new vertex is a corner of two creased quads).
  /// Default 2.
  double chain_crossing_cost = 2.0;
  /// Added to the cost of a strip end that cannot be merged away (a
  /// triangle on the boundary whose strip is just its own side, or whose
  /// side is a chain edge): that triangle becomes a quad with a straight
  /// corner at the new vertex. Default 4.
  double straight_corner_cost = 4.0;
  /// Added to a strip's cost for every interior vertex that its merged
  /// ends make irregular (valence other than 4), taken off for every one
  /// they make regular: merging a triangle across its side (a, b) takes an
  /// edge from a and b and gives one to its far corner. Default 2.
  double valence_cost = 2.0;
  /// Rounds of the improvement of the chosen strips (a cycle of the strip
  /// graph flipped where that makes them shorter). Default 16.
  int improvement_rounds = 16;
  /// As SplitIntoQuadsOptions::curve_snap, for new vertices on sides along
  /// the boundary or a chain. Default 0.25.
  double curve_snap = 0.25;
};

struct PairOddFacesStats {
  std::size_t triangles = 0;         ///< triangles of the input mesh
  std::size_t strips = 0;            ///< strips chosen
  std::size_t strip_quads = 0;       ///< quads they cross (a quad crossed twice counts twice)
  std::size_t merged_ends = 0;       ///< triangles merged into the quad beyond (or the triangle)
  std::size_t straight_corners = 0;  ///< triangles left with a straight corner at a new vertex
  std::size_t centre_splits = 0;     ///< faces split around a centre (three ends, two crossings)
  std::size_t edge_vertices = 0;     ///< new vertices on sides
  std::size_t curve_vertices = 0;    ///< of those, on a chain or on the boundary
  std::size_t centre_vertices = 0;   ///< new vertices at centres
  std::size_t unpaired = 0;          ///< triangles no strip set could pair (left as they are)
};

struct PairOddFacesResult {
  PolyMesh mesh;                            ///< model coordinates; the old vertices first, unchanged
  std::vector<SurfacePoint> vertex_points;  ///< each vertex on the input surface
  std::vector<char> feature_vertices;       ///< marks as given, new chain vertices 1 (empty without marks)
  PairOddFacesStats stats;
};

/// The vertex count pair_odd_faces gives for `mesh` (same marks and
/// options): the choice of strips is combinatorial, so this is exact. A
/// mesh with faces of other sizes (a net before the conforming step) gets
/// its own vertex count, an estimate the steering corrects later.
std::size_t pair_odd_faces_vertex_count(const PolyMesh& mesh, const std::vector<char>* feature_vertices = nullptr,
                                        const PairOddFacesOptions& options = {});

/// Makes every face of `mesh` (model coordinates, quads and triangles only;
/// `points[v]` is vertex v on the input surface `m`) a quad. `skeleton` and
/// `feature_vertices` (optional, per vertex: 0 off the chains, 1 on one, 2
/// a corner) as for split_into_quads. Throws InternalError when `points`
/// does not match the mesh or a face is neither a quad nor a triangle,
/// OptionError on a negative cost or curve_snap.
PairOddFacesResult pair_odd_faces(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                                  const FeatureSkeleton* skeleton = nullptr,
                                  const std::vector<char>* feature_vertices = nullptr,
                                  const PairOddFacesOptions& options = {});

}  // namespace hquad
