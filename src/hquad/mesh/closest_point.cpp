#include "hquad/mesh/closest_point.h"

#include <limits>

namespace hquad {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) return {1, 0, 0};  // zero-area triangle: its first corner
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

ClosestPoint closest_point(const TriMesh& mesh, const Vec3& p) {
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    const Vec3 bc = closest_point_on_triangle(p, mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]));
    const Vec3 q = bc[0] * mesh.position(t[0]) + bc[1] * mesh.position(t[1]) + bc[2] * mesh.position(t[2]);
    const double d = (q - p).norm();
    if (d < best.distance) {
      best.distance = d;
      best.face = f;
      best.point = q;
      best.barycentric = bc;
    }
  }
  if (best.face != kInvalid) {
    const Triangle& t = mesh.triangle(best.face);
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if ((mesh.position(t[i]) - best.point).squaredNorm() < (mesh.position(t[k]) - best.point).squaredNorm()) k = i;
    best.nearest_vertex = t[k];
  }
  return best;
}

}  // namespace hquad
