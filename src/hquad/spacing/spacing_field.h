#pragma once
// The sampling distance functions h1 (spacing between gradient flow lines)
// and h2 (spacing between isoparametric flow lines) of paper section 5.3,
// eq. 13, with the smaller spacing near critical points that the paper uses by
// default (end of section 5.3; the seeding of section 5.2 reads them).
//
// Normalisation: eq. 13 applies log10(1 + kappa) to a curvature, which only
// means the same thing at every model scale if kappa is dimensionless. hquad
// multiplies |kappa_n| by the bounding-box diagonal D of the whole mesh
// (TriMesh::bbox_diagonal()), so alpha is scale-invariant: scaling the mesh and
// h by s leaves h1 / h and h2 / h unchanged. For reference, a sphere has
// kappa * D = 2 sqrt(3) ~ 3.46, so alpha = 1 there gives h1 = h2 = h / 1.65.
#include <vector>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/spacing/curvature.h"
#include "hquad/types.h"

namespace hquad {

struct SpacingOptions {
  /// Isotropic spacing in model units (required finite and > 0; no default
  /// that fits every model, so 0 is rejected).
  double h = 0;
  /// Curvature sensitivity alpha of eq. 13 (dimensionless, finite, >= 0;
  /// default 0 = isotropic, h1 = h2 = h away from critical points). The paper
  /// generally uses alpha < 20.
  double alpha = 0;
  /// Jacobi steps of uniform Laplacian smoothing (x <- x + 0.5 (mean of
  /// neighbours - x)) on the per-vertex curvature values before eq. 13
  /// (>= 0; default 3).
  int smoothing_steps = 3;
  /// Multiplier of h at critical points, "slightly smaller h near critical
  /// points" (finite, > 0; default 0.8; 1 disables the effect).
  double critical_factor = 0.8;
  /// In units of h (finite, >= 0; default 2): the factor blends back to 1 with
  /// a smoothstep over this edge-graph distance from the nearest critical vertex;
  /// 0 applies it at the critical vertices only.
  double critical_radius = 2.0;
};

/// Per-vertex spacings, piecewise linear over the faces (interpolate with
/// interpolate_in_face).
struct SpacingField {
  /// #V spacing between neighbouring gradient (g1) flow lines, model units, > 0.
  VertexData<double> h1;
  /// #V spacing between neighbouring isoparametric (g2) flow lines, model units, > 0.
  VertexData<double> h2;
  /// Smallest and largest value over h1 and h2 (model units; 0 for an empty mesh).
  double min = 0, max = 0;
};

/// h1 = h / (1 + alpha log10(1 + k2)), h2 = h / (1 + alpha log10(1 + k1))
/// (eq. 13), where k1, k2 are |normal curvature| along g1 and g2 times the
/// bounding-box diagonal (see the file comment), smoothed by
/// `options.smoothing_steps` Laplacian steps, then multiplied by the
/// critical-point factor. h1 (spacing across gradient lines) depends on the
/// curvature along g2, and h2 on the curvature along g1.
///
/// g1 / g2 are per face (#F vectors each, e.g. GradientField); their direction
/// at a vertex is the area-weighted mean of the unit directions of the
/// incident faces (zero vectors and degenerate faces ignored), projected into
/// the vertex tangent plane and normalised. Where the incident directions
/// disagree (next to a critical point, where the mean's length drops below
/// 0.9) the directional curvature is blended towards the isotropic value
/// sqrt((kmax^2 + kmin^2) / 2), reached when the mean's length is 0.5 or less
/// or the direction is undefined; there h1 == h2.
/// `critical_vertices` (any order, duplicates allowed) get factor
/// `options.critical_factor`, blending back to 1 over `options.critical_radius * h`
/// of edge-graph distance, monotonically non-decreasing with that distance.
/// With alpha == 0 the curvature is not estimated at all.
/// Throws OptionError for h <= 0 or non-finite, alpha < 0 or non-finite,
/// smoothing_steps < 0, critical_factor <= 0 or non-finite, critical_radius < 0
/// or non-finite; InternalError if g1/g2 do not have #F entries or a critical
/// vertex is out of range (caller bugs).
SpacingField compute_spacing(const TriMesh& mesh, const FaceData<Vec3>& g1, const FaceData<Vec3>& g2,
                             const std::vector<Index>& critical_vertices, const SpacingOptions& options);

/// Same, reusing a curvature estimate of `mesh` (from estimate_curvature);
/// `curvature` may be empty when options.alpha == 0. Throws as above, and
/// InternalError if a non-empty `curvature` does not have #V entries.
SpacingField compute_spacing(const TriMesh& mesh, const CurvatureField& curvature, const FaceData<Vec3>& g1,
                             const FaceData<Vec3>& g2, const std::vector<Index>& critical_vertices,
                             const SpacingOptions& options);

/// The part of eq. 13 that does not depend on h: the dimensionless
/// |normal curvature| along g1 (k1) and along g2 (k2) per vertex, as
/// compute_spacing describes them (times the bounding-box diagonal, blended
/// towards the isotropic value where the directions disagree, smoothed).
/// The rounds of the vertex-count correction trace the same field with
/// another h: they compute this once and only the cheap last step per h.
struct DirectionalCurvature {
  VertexData<double> k1;  ///< #V, along g1 (sets h2)
  VertexData<double> k2;  ///< #V, along g2 (sets h1)
};

/// k1, k2 of `curvature` (from estimate_curvature) and the per-face g1, g2,
/// after `smoothing_steps` Laplacian steps (SpacingOptions::smoothing_steps).
/// Throws OptionError for smoothing_steps < 0; InternalError when g1/g2 do not
/// have #F entries or `curvature` not #V (caller bugs).
DirectionalCurvature directional_curvature(const TriMesh& mesh, const CurvatureField& curvature,
                                           const FaceData<Vec3>& g1, const FaceData<Vec3>& g2, int smoothing_steps);

/// The spacing from a directional curvature computed once (bit for bit the
/// same as compute_spacing with the curvature it came from, for any h).
/// `curvature` may be empty when options.alpha == 0; options.smoothing_steps
/// is the one `curvature` was computed with and is not read again. Throws as
/// compute_spacing, and InternalError if a non-empty one does not have #V
/// entries.
SpacingField compute_spacing(const TriMesh& mesh, const DirectionalCurvature& curvature,
                             const std::vector<Index>& critical_vertices, const SpacingOptions& options);

/// Linear interpolation of a per-vertex value (#V entries, e.g. SpacingField::h1)
/// at the point of face f with barycentric coordinates b (in the corner order
/// of mesh.triangle(f); not renormalised). Helper for the flow-line tracers.
/// No range checks (hot path): f < #F and values.size() == #V are the caller's.
inline double interpolate_in_face(const TriMesh& mesh, const VertexData<double>& values, Index f, const Vec3& b) {
  const Triangle& t = mesh.triangle(f);
  return b[0] * values[t[0]] + b[1] * values[t[1]] + b[2] * values[t[2]];
}

}  // namespace hquad
