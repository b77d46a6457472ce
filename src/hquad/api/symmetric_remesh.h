#pragma once
// Mirror-symmetric remeshing (issue 17), exact by construction: the input
// is cut by each plane in turn and the part on the kept side remeshed with
// the cuts as boundary; the output of that part is mirrored back across
// each plane and welded along the seam by index. The field is solved on the
// part alone, with free (natural) boundary values on the cuts: its gradient
// is tangent to each cut there, as a field symmetric about the plane has it,
// so gradient lines run along the seam and isolines meet it at right angles.
#include <cstdint>
#include <string>
#include <vector>

#include "hquad/api/constraints.h"
#include "hquad/api/load.h"
#include "hquad/api/progress.h"
#include "hquad/remesh.h"
#include "hquad/symmetry/mirror_distance.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad::api {

/// One plane of a symmetric run, as reports give it.
struct SymmetryPlaneReport {
  SymmetryPlane plane;
  /// Of the input (before the cut): the largest and mean distance from the
  /// mirror image of a vertex to the surface, model units.
  MirrorDistance input_distance;
  Index new_vertices = 0;      ///< cut points made on crossing edges
  Index snapped_vertices = 0;  ///< input vertices moved onto the plane by the cut
};

struct SymmetryReport {
  std::vector<SymmetryPlaneReport> planes;
  double diagonal = 0;   ///< of the input's bounding box
  double tolerance = 0;  ///< SymmetryOptions::tolerance
  /// The largest mirror distance over the planes is within the tolerance.
  bool input_symmetric = true;
  /// Wall-clock seconds of cutting the part (stage "symmetry").
  double seconds = 0;
};

/// The part of the input a symmetric run remeshes.
struct SymmetricPart {
  SymmetryReport report;
  /// The part as a mesh of its own: `input` is the cut triangle mesh (model
  /// units), `prepared` as the pipeline takes it.
  LoadedMesh part;
  /// Per vertex of part.input: bit k set when it lies on plane k.
  std::vector<std::uint8_t> on_planes;
  /// Per vertex of part.input: the input vertex (of the mesh given to
  /// cut_for_symmetry, input numbering) it comes from, kInvalid for a cut point.
  std::vector<Index> to_input;
  /// Per plane: the length of the part's boundary on it (model units),
  /// for the share of the target count its seam takes.
  std::vector<double> seam_lengths;
  double part_area = 0;  ///< of the part, model units squared
  Index input_boundary_loops = 0;  ///< of the whole input
  long input_euler = 0;            ///< of the whole input
};

/// Measures the input's mirror distance to each plane and cuts it by each
/// in turn. Progress: stage "symmetry" and, for an input farther than the
/// tolerance from its mirror image, a warning note. Throws OptionError for
/// bad symmetry options or a plane that misses the mesh, and what
/// prepare_mesh throws.
SymmetricPart cut_for_symmetry(const LoadedMesh& mesh, const SymmetryOptions& options, const Progress& progress = {});

/// Constraints chosen on the whole input (prepared-mesh vertices) moved to
/// the part: a vertex on the kept side to the part's vertex nearest to it,
/// one on the other side to the part's vertex nearest to its mirror image
/// (so a constraint and its mirror image become one). Throws
/// ConstraintError when two with different values land on one vertex.
VertexConstraints constraints_on_part(const SymmetricPart& part, const LoadedMesh& mesh,
                                      const VertexConstraints& constraints);

/// The constraint request for choosing constraints on the part itself: an
/// --auto-seed given as an input vertex index becomes its position (on the
/// kept side, mirrored there if needed), the part having its own numbering.
ConstraintRequest request_on_part(const SymmetricPart& part, const LoadedMesh& mesh, ConstraintRequest request);

/// What automatic constraints chose on the part, in the input's numbering
/// (a cut point, which has none, is left out).
AutoConstraintSummary summary_on_input(const SymmetricPart& part, const LoadedMesh& mesh,
                                       const AutoConstraintSummary& on_part);

/// The remesh of the part mirrored in every plane (the last cut first) and
/// welded along the seams: output vertices on a cut are snapped exactly onto
/// its plane and shared by both copies. vertex_points is left empty (the
/// mirrored vertices lie on the input's mirror image); `check` is of the
/// whole output; the other statistics are those of the part. Throws
/// InternalError if the output would not be a manifold along the seam.
/// Inner output vertices on a cut are mended first (mend_seam_corners),
/// except with `quads_only`: mending turns a quad into a triangle, and an
/// all-quad output is what --quads-only promises.
/// With `merge_seam_edges` (and without `quads_only`), the two faces on an
/// edge inside the part between two seam vertices are merged into one
/// before each mirror (merge_across_inner_seam_edges) instead of the
/// InnerSeamEdgeError: the last resort where a finer net did not help.
RemeshResult mirror_part_result(const SymmetricPart& part, RemeshResult on_part, bool quads_only = false,
                                bool merge_seam_edges = false);

/// The options of a run on the part: a target count for the whole output
/// becomes that of one part (the seam vertices are shared by two).
RemeshOptions part_options(const SymmetricPart& part, RemeshOptions options);

}  // namespace hquad::api
