#pragma once
// The two orthogonal tangent fields of a piecewise-linear scalar field
// (paper section 4.2, eqs. 9-10).
#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

/// Per-face vector fields of a scalar field u.
struct GradientField {
  /// g1 = grad u, constant on each face and in its plane (unit: u per length).
  FaceData<Vec3> g1;
  /// g2 = n x g1 with n the unit normal of the CCW face: g1 rotated by +pi/2
  /// in the face plane (the isoparametric field). Same magnitude as g1.
  FaceData<Vec3> g2;
};

/// Gradient of the piecewise-linear interpolant of u (one value per vertex)
/// on every face, computed on the mesh's (recentred) positions. Both fields
/// are zero on degenerate faces (2 * area <= 1e-12 * (longest edge)^2), where
/// the face plane, and so the gradient, is not determined. Deterministic and
/// parallel over faces.
/// Throws InternalError if u.size() != #vertices (a caller bug).
GradientField compute_gradient(const TriMesh& mesh, const VertexData<double>& u);

}  // namespace hquad
