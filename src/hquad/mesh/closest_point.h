#pragma once
// Closest point on the mesh surface to a query point.
#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct ClosestPoint {
  Index face = kInvalid;
  Vec3 point = Vec3::Zero();  ///< on the surface, mesh (recentred) coordinates
  Vec3 barycentric = Vec3::Zero();
  double distance = 0;
  /// The corner of `face` nearest to `point`.
  Index nearest_vertex = kInvalid;
};

/// Closest point on triangle (a, b, c) to p, as barycentric coordinates.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Closest surface point to `p` (mesh coordinates), by a scan over all faces
/// (used for a handful of user-given points, so no acceleration structure).
ClosestPoint closest_point(const TriMesh& mesh, const Vec3& p);

}  // namespace hquad
