#pragma once
// Repairs output faces that are inverted relative to the input surface or
// degenerate. Extraction leaves a few: a polygon whose corners fold over a
// thin or strongly curved part (its Newell normal points away from the
// surface under its centre), a small triangle wound against the surface where
// two nodes landed out of order, a spike triangle whose two base corners are
// one point (a vertex of valence two on its tip), and triangles whose corners
// are collinear, and polygons whose corners all turn the right way but whose
// centre is nearer a part of the surface facing the other way (thin or
// strongly curved parts). The repair uses three local operations, all of which
// keep every output vertex on the input surface (no vertex is created) and
// keep the topology (closed 2-manifold, orientation, Euler characteristic,
// boundary loops):
//  - splitting a polygon along a diagonal into two consistently oriented parts
//    (the diagonal must not be an edge already);
//  - collapsing an edge of a bad face into one of its ends, under the link
//    condition (as collapse_short_edges; a boundary vertex is never moved
//    into the interior);
//  - relocating an interior vertex of a bad face to another point of the
//    input surface close to it (the closest surface point, found by a local
//    walk from its current surface point, to a point towards the mean of its
//    neighbours or the bad face's centre), when no corner angle of a touched
//    face becomes too small; where faces stay bad after that, also a part
//    of the way towards each neighbour.
// An operation is kept only when the faces it touches have fewer bad faces
// afterwards than before (and, for a relocation, no touched face turns bad).
#include <functional>
#include <memory>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct RepairFacesStats;

struct RepairFacesOptions {
  /// An edge shorter than this fraction of the output's bounding-box diagonal
  /// makes its face degenerate. Default 1e-9.
  double degenerate_length = 1e-9;
  /// A face whose area (of its triangulation: a quad split along its shorter
  /// diagonal, other faces as a fan from the first corner) is at most this
  /// many times its longest edge squared is degenerate. Default 1e-10.
  double degenerate_area = 1e-10;
  /// Passes over the mesh; each pass repairs disjoint neighbourhoods. Default 8.
  int max_passes = 8;
  /// Allow diagonal splits (they turn some polygons into two). Default true.
  bool split = true;
  /// Allow edge collapses. Default true.
  bool collapse = true;
  /// Allow moving a vertex of a bad face to another point of the input
  /// surface near it (towards the mean of its neighbours or the face's
  /// centre). Boundary vertices, feature vertices and flagged vertices are
  /// never moved. Default true.
  bool relocate = true;
  /// When faces are still bad after the passes above, run passes once more
  /// that also try moving a corner part of the way (a half, a quarter)
  /// towards each of its neighbours. Where a part is about as thin as the
  /// net (a tentacle tip ringed by three vertices), the mean of the
  /// neighbours lies inside the part and the face centre beside it, while a
  /// short move along one edge turns the ring the right way. Only a repair
  /// that left bad faces runs these passes. Default false: the remesher
  /// turns it on for one last repair of the output it keeps (so which
  /// attempt is kept, judged by the repair without it, does not change).
  bool relocate_along_edges = false;
  /// A relocation is refused when it leaves a corner angle of a touched face
  /// below this (degrees) and below what that corner had. Default 10.
  double min_corner_angle_deg = 10.0;
  /// A collapse is refused when the removed vertex ends up farther than this
  /// fraction of the bounding-box diagonal from the faces left around it
  /// (so no tip or ridge of the output is cut off). Default 0.002.
  double max_collapse_deviation = 0.002;
  /// Work budget per face of the output and of the input surface, in units
  /// of one face looked at (a candidate face judged, a surface triangle
  /// visited by a relocation's walk, a triangle the deviation test measures).
  /// When it is spent the repair stops at the face it is on, keeping what it
  /// applied: a count, not a clock, so the result stays deterministic. The
  /// shared meshes use at most 1.6 per face; a net folded all over a few
  /// input cells (fuzz findings) used 3000 per face, for 8 passes without
  /// gain. Default 200.
  double work_per_face = 200.0;
  /// Called with the statistics of every repair run with these options (the
  /// remesher runs several: one per attempt and after the post-processes);
  /// for tests and diagnostics. Default none.
  std::function<void(const RepairFacesStats&)> on_repaired;
};

struct FaceDefects {
  std::vector<Index> inverted;    ///< faces whose Newell normal points away from the closest input triangle's
  std::vector<Index> degenerate;  ///< faces with a repeated corner, a (near) zero edge or (near) zero area
};

struct RepairFacesStats {
  FaceDefects before, after;
  std::size_t splits = 0;     ///< diagonal splits applied
  std::size_t collapses = 0;  ///< edge collapses applied
  std::size_t relocations = 0;  ///< vertices moved to another point of the input surface
  std::size_t work = 0;         ///< units of work done (see RepairFacesOptions::work_per_face)
  std::size_t work_budget = 0;  ///< work allowed: work_per_face x (output faces + input faces)
  bool budget_spent = false;    ///< true when the repair stopped on its budget
};

/// Finds the inverted and degenerate faces of `mesh` (model coordinates)
/// relative to the input surface `m`. A face is inverted when its Newell
/// normal has negative dot product with the normal of the input triangle
/// closest to the mean of its corners.
/// The input's triangles in a uniform grid (input_triangle_grid.h), for the
/// closest-triangle queries of the defect test. Building it is O(F): build it
/// once per input and hand it to every call (null: each call builds its own).
class InputTriangleGrid;
std::shared_ptr<const InputTriangleGrid> make_input_triangle_grid(const TriMesh& m);

FaceDefects find_face_defects(const TriMesh& m, const PolyMesh& mesh, const RepairFacesOptions& options = {},
                              std::shared_ptr<const InputTriangleGrid> grid = nullptr);

/// find_face_defects' test, one face at a time, for passes that judge faces
/// they are about to make: built once per output mesh (its bounding box
/// sets the degenerate length), then asked about corner lists into any
/// positions (model coordinates).
class FaceDefectTest {
 public:
  FaceDefectTest(const TriMesh& m, const PolyMesh& mesh, const RepairFacesOptions& options = {},
                 std::shared_ptr<const InputTriangleGrid> grid = nullptr);
  ~FaceDefectTest();
  FaceDefectTest(const FaceDefectTest&) = delete;
  FaceDefectTest& operator=(const FaceDefectTest&) = delete;
  /// True when the face with corners `f` is inverted or degenerate.
  bool bad(const std::vector<Vec3>& positions, const std::vector<Index>& f) const;
  /// The bounding-box diagonal of the vertices the mesh's faces use (0 for
  /// a mesh without faces), the length the degenerate test is a fraction of.
  double diagonal() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Repairs inverted and degenerate faces in place (see above). `points` and
/// `flags` (per vertex) follow the vertices; vertices no face uses any more
/// are removed. With `feature_vertices` (per vertex: 0 off the features, 1 on
/// a chain, 2 a corner; it follows the vertices too) a corner is never
/// collapsed away and a chain node only into another feature vertex.
RepairFacesStats repair_faces(const TriMesh& m, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                              std::vector<char>& flags, const RepairFacesOptions& options = {},
                              std::vector<char>* feature_vertices = nullptr,
                              std::shared_ptr<const InputTriangleGrid> grid = nullptr);

}  // namespace hquad
