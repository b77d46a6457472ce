#pragma once
// Removes interior vertices of valence two from an output polygon mesh. Such
// a vertex v has two edges a-v and v-b, both shared by the same two faces:
// a bend in the common side of two faces (two stopped lines ending at one
// crossing, or a face folded round a tip and repaired). A user sees it as a
// defect, and qmeval counts it irregular. Dissolving it drops v from both
// faces, which then share the edge a-b; a triangle a-v-b disappears and the
// face beside it takes its edge a-b. V and E fall by one each (by two and
// one face with the triangle), so the Euler characteristic, the boundary
// and the orientation stay; every vertex left keeps its place on the input
// surface. A vertex is kept when:
//  - a face would be left with fewer than three corners (two triangles on
//    each other), or a-b is already an edge of another face (the mesh
//    would no longer be a manifold);
//  - it is marked in `keep` (feature corners and chain vertices: even where
//    the chain runs nearly straight on, a-b leaves the input's chain
//    vertices farther from the output's edges than the features allow;
//    vertices on a constraint curve or at an extremum);
//  - the two faces would hold fewer quads (a quad left a triangle beside a
//    face that does not become a quad): the quad fraction only rises;
//  - v lies farther than `max_deviation` of the bounding-box diagonal from
//    the chord a-b (the tip of a spike over a thin part: a tentacle's end
//    would be cut off);
//  - the faces after the change have more inverted or degenerate faces
//    against the input (repair_faces.h's test) than before.
#include <cstddef>
#include <memory>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct DissolveValenceTwoOptions {
  /// Passes over the mesh; dissolving a triangle's tip can leave one of
  /// its base corners with valence two, which the next pass takes. Each
  /// pass removes at least one vertex or ends the loop. Default 4.
  int max_passes = 4;
  /// A vertex farther than this fraction of the output's bounding-box
  /// diagonal from the chord a-b stays (as the repair's collapses, whose
  /// bound it is: RepairFacesOptions::max_collapse_deviation). Default 0.002.
  double max_deviation = 0.002;
};

struct DissolveValenceTwoStats {
  std::size_t found = 0;      ///< interior vertices of valence two before
  std::size_t dissolved = 0;  ///< of them (and of those the passes made) removed
  std::size_t left = 0;       ///< interior vertices of valence two after
  /// Why vertices stayed, counted per pass and vertex: marked in `keep`,
  /// the topology (two triangles, a-b an edge already, a repeated corner),
  /// the inverted-face test, the distance to the chord, a quad lost.
  std::size_t kept_marked = 0, kept_topology = 0, kept_geometry = 0, kept_deviation = 0, kept_quads = 0;
};

/// Dissolves the interior vertices of valence two of `mesh` (see above).
/// `points` and `flags` (per vertex) follow the vertices; `keep` (per vertex,
/// may be null: nonzero = never removed) follows them too. `m` and
/// `grid` (may be null) serve the inverted-face test with `repair` (its
/// degenerate_* and nothing else). Never throws on a valid manifold
/// PolyMesh; faces and vertices keep their order otherwise.
DissolveValenceTwoStats dissolve_valence_two(const TriMesh& m, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                                             std::vector<char>& flags, std::vector<char>* keep,
                                             const RepairFacesOptions& repair,
                                             std::shared_ptr<const InputTriangleGrid> grid,
                                             const DissolveValenceTwoOptions& options = {});

}  // namespace hquad
