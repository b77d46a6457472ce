#pragma once
// Every polygon of the output split into quads (the --quads-only output):
// an n-gon becomes n quads around a new vertex at its centre, through new
// vertices at the midpoints of its edges, as one step of Catmull-Clark
// subdivision does to the connectivity (no vertex is moved). Each new vertex
// is a point of the input surface: the surface point nearest to the chord
// midpoint or to the corners' mean, found by a walk from the corners' own
// surface points (postprocess/local_closest.h); the midpoint of an edge that
// follows a feature chain or the boundary is the nearest point of that
// curve, so creases and boundary loops stay edges of the output.
// The topology is kept: V' = V + E + F and every face a quad, so the Euler
// characteristic of each component, its boundary loops, manifoldness and
// orientation are those of the input mesh. The vertex count is predictable
// before the split (quads_only_vertex_count), which the spacing correction
// uses to hit a target count with the final vertices.
#include <vector>

#include "hquad/mesh/features.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct SplitIntoQuadsOptions {
  /// The midpoint of a boundary edge, or of an edge whose ends both lie on
  /// feature chains, goes onto the nearest point of the input boundary or
  /// chain when that is within this fraction of the edge's length from the
  /// chord midpoint (the edge follows the curve; an edge that only joins two
  /// chain nodes across a face is farther off). Default 0.25.
  double curve_snap = 0.25;
  /// A face whose quads around the centre (the surface point nearest to the
  /// corners' mean) include one whose area along the face's normal over the
  /// sum of its squared sides is below this (a square: 0.25; folded: below
  /// 0) tries other centres, a half and three quarters of the way towards
  /// each corner and each midpoint, and keeps the best. Default 0.05.
  double min_centre_shape = 0.05;
  /// Other centres are tried too where a quad of the split is turned
  /// against the input triangle nearest to its own centre (the defect
  /// test's and qmeval's view, which the shape above, taken along the
  /// corners' normals, can miss on a curved part); the centre turning the
  /// fewest quads is kept, then the best shaped. Default true.
  bool avoid_turned_quads = true;
  /// Merge pairs of triangles sharing an edge into quads first, where the
  /// quad's corners all have sines of at least `pair_min_sine` against the
  /// pair's normal (never across an edge between two feature vertices or at
  /// a vertex of three edges): a quad's split has a valence-4 centre where
  /// two triangles' have two valence-3 ones. Defaults true and 0.3.
  bool pair_triangles = true;
  double pair_min_sine = 0.3;
};

struct SplitIntoQuadsStats {
  std::size_t faces_split = 0;      ///< polygons split (every face, after the pairing)
  std::size_t triangle_pairs = 0;   ///< pairs of triangles merged into a quad first
  std::size_t edge_vertices = 0;    ///< new vertices at edge midpoints
  std::size_t curve_vertices = 0;   ///< of those, on a feature chain or on the boundary
  std::size_t centre_vertices = 0;  ///< new vertices at face centres
  std::size_t centres_moved = 0;    ///< centres for which other places were tried (min_centre_shape)
};

struct SplitIntoQuadsResult {
  PolyMesh mesh;                            ///< model coordinates; the old vertices first, unchanged
  std::vector<SurfacePoint> vertex_points;  ///< each vertex on the input surface
  std::vector<char> feature_vertices;       ///< marks as given, new chain midpoints 1 (empty without marks)
  SplitIntoQuadsStats stats;
};

/// The vertex count split_into_quads gives for `mesh` (with the same feature
/// marks and options): V + E + F after the triangles are paired.
std::size_t quads_only_vertex_count(const PolyMesh& mesh, const std::vector<char>* feature_vertices = nullptr,
                                    const SplitIntoQuadsOptions& options = {});

/// Splits every face of `mesh` (model coordinates; `points[v]` is vertex v on
/// the input surface `m`) into quads. `skeleton` (optional) gives the feature
/// chains and `feature_vertices` (optional, per vertex: 0 off the chains, 1
/// on one, 2 a corner) the output vertices on them. Faces must have at least
/// three distinct corners (a checked output has). Throws InternalError when
/// `points` does not match the mesh, OptionError on a negative curve_snap.
SplitIntoQuadsResult split_into_quads(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                                      const FeatureSkeleton* skeleton = nullptr,
                                      const std::vector<char>* feature_vertices = nullptr,
                                      const SplitIntoQuadsOptions& options = {});

}  // namespace hquad
