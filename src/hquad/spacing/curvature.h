#pragma once
// Per-vertex curvature tensors of a triangle mesh (Rusinkiewicz 2004,
// "Estimating Curvatures and Their Derivatives on Triangle Meshes"): the
// normal curvatures that the sampling distance functions of paper section 5.3
// (eq. 13) are built from.
//
// Sign convention: kappa_n(d) = d . (D_d n), the rate at which the unit normal
// turns towards d when moving along the unit tangent d. It is positive where
// the surface bends away from its normal: +1/r in every direction on a sphere
// of radius r with outward normals, +1/r around and 0 along a cylinder with
// outward normals, negative on the inner equator of a torus along the major
// circle. Flipping the orientation of the mesh flips every sign.
#include <Eigen/Core>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

/// Per-vertex curvature: a symmetric 3x3 tensor S acting in the vertex tangent
/// plane, so that the normal curvature along a unit tangent d is
/// kappa_n(d) = d^T S d (unit: 1/length, in the mesh's units), plus the unit
/// vertex normal.
struct CurvatureField {
  /// #V tensors, symmetric, with S n = 0 for the vertex normal n (S lives in
  /// the tangent plane; a direction with a normal component should be
  /// projected before use). Zero where curvature is undefined: unreferenced
  /// vertices and vertices whose faces are all degenerate.
  VertexData<Eigen::Matrix3d> tensor;
  /// #V unit normals: corner-angle-weighted average of the unit normals of the
  /// vertex's non-degenerate faces (Thuermer and Wuethrich 1998), oriented like
  /// the faces. A vertex with no non-degenerate face takes the normalised mean
  /// of its neighbours' normals; zero if that is undefined too (unreferenced
  /// vertices, isolated fans of zero-area faces).
  VertexData<Vec3> normal;
};

/// Principal curvatures of one tensor: k_max >= k_min (1/length) with unit
/// tangent directions (orthogonal, both orthogonal to the normal).
struct PrincipalCurvatures {
  double k_max = 0.0, k_min = 0.0;  ///< signed, see the file comment (1/length)
  Vec3 d_max = Vec3::Zero();        ///< unit direction of k_max (zero if the normal is zero)
  Vec3 d_min = Vec3::Zero();        ///< unit direction of k_min (zero if the normal is zero)
};

/// Estimates the curvature tensor of every vertex (Rusinkiewicz 2004): on each
/// non-degenerate face a second fundamental form is fitted by least squares to
/// the differences of the vertex normals along the three edges; each face's
/// tensor is rotated from the face plane into the vertex tangent plane (the
/// smallest rotation taking the face normal to the vertex normal) and averaged
/// with the mixed Voronoi area of the vertex's corner as weight (Meyer et al.
/// 2003). Robustness: zero-area and near-zero-area faces (2 * area <= 1e-12 *
/// (longest edge)^2) carry no weight; faces folded against the vertex normal
/// (n_f . n_v <= 0) are skipped, and so are faces whose 3x3 fit is singular to
/// working precision; other slivers enter with their (small) area weight;
/// boundary vertices use their one-sided fan. The result is always finite.
/// Positions are the mesh's (recentred) positions; curvature is translation
/// invariant and scales as 1/length. Deterministic, parallel over faces and
/// vertices. Never throws for a valid TriMesh.
CurvatureField estimate_curvature(const TriMesh& mesh);

/// Eigen-decomposition of `tensor` restricted to the tangent plane of the unit
/// normal `normal` (both from a CurvatureField). For a zero normal both
/// curvatures and directions are zero.
PrincipalCurvatures principal_curvatures(const Eigen::Matrix3d& tensor, const Vec3& normal);

/// Normal curvature d^T S d along the unit tangent part of `direction` (the
/// direction is projected into the tangent plane of `normal` and normalised);
/// 0 if that projection is (near) zero.
double normal_curvature(const Eigen::Matrix3d& tensor, const Vec3& normal, const Vec3& direction);

}  // namespace hquad
