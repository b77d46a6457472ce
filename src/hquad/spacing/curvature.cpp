#include "hquad/spacing/curvature.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace hquad {

namespace {

// Same threshold as compute_gradient: below 2 * area / (longest edge)^2 =
// 1e-12 the face normal is within a few thousand ulps of rounding noise, so
// neither a normal nor a fitted tensor means anything on that face.
constexpr double kDegenerateRatio = 1e-12;

// Grain sizes for tbb: large enough that scheduling is negligible next to the
// ~100-flop bodies, small enough that two cores balance on 10k-vertex meshes.
constexpr Index kGrain = 2048;

// Unnormalised face normal N = (x1 - x0) x (x2 - x0) and whether the face is
// non-degenerate by the ratio above.
bool face_normal_checked(const TriMesh& mesh, Index f, Vec3* unit_normal) {
  const Triangle& t = mesh.triangle(f);
  const Vec3& x0 = mesh.position(t[0]);
  const Vec3& x1 = mesh.position(t[1]);
  const Vec3& x2 = mesh.position(t[2]);
  const Vec3 N = (x1 - x0).cross(x2 - x0);
  const double N2 = N.squaredNorm();
  const double longest2 =
      std::max({(x1 - x0).squaredNorm(), (x2 - x1).squaredNorm(), (x0 - x2).squaredNorm()});
  if (!(N2 > kDegenerateRatio * kDegenerateRatio * longest2 * longest2)) return false;
  *unit_normal = N / std::sqrt(N2);
  return true;
}

// Interior angle at corner i of face f, via atan2 (accurate for every angle,
// unlike acos of a normalised dot product near 0 and pi).
double corner_angle(const TriMesh& mesh, Index f, int i) {
  const Triangle& t = mesh.triangle(f);
  const Vec3 a = mesh.position(t[(i + 1) % 3]) - mesh.position(t[i]);
  const Vec3 b = mesh.position(t[(i + 2) % 3]) - mesh.position(t[i]);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// An uninitialised scratch array: its pages are first touched by the parallel
// pass that fills it (on these VMs a fresh page costs about as much as the
// arithmetic done on it, and zero-filling first would pay that twice and
// serially). Every element a later pass reads is written before.
template <class T>
std::unique_ptr<T[]> scratch(std::size_t n) {
  return std::unique_ptr<T[]>(new T[n]);
}

// Solves the symmetric 3x3 system M x = b by Cramer's rule; false when M is
// singular to working precision (det <= 1e-14 * the product of the diagonal,
// about 100 eps relative: the fit of a sliver whose edges hardly span the plane).
bool solve_symmetric3(const Eigen::Matrix3d& M, const Vec3& b, Vec3* x) {
  const double c00 = M(1, 1) * M(2, 2) - M(1, 2) * M(1, 2);
  const double c01 = M(0, 2) * M(1, 2) - M(0, 1) * M(2, 2);
  const double c02 = M(0, 1) * M(1, 2) - M(0, 2) * M(1, 1);
  const double c11 = M(0, 0) * M(2, 2) - M(0, 2) * M(0, 2);
  const double c12 = M(0, 1) * M(0, 2) - M(0, 0) * M(1, 2);
  const double c22 = M(0, 0) * M(1, 1) - M(0, 1) * M(0, 1);
  const double det = M(0, 0) * c00 + M(0, 1) * c01 + M(0, 2) * c02;
  if (!(det > 1e-14 * M(0, 0) * M(1, 1) * M(2, 2))) return false;
  *x = Vec3(c00 * b[0] + c01 * b[1] + c02 * b[2], c01 * b[0] + c11 * b[1] + c12 * b[2],
            c02 * b[0] + c12 * b[1] + c22 * b[2]) /
       det;
  return x->allFinite();
}

// Orthonormal tangent pair for a unit normal.
void tangent_frame(const Vec3& n, Vec3* t1, Vec3* t2) {
  const Vec3 axis = std::abs(n.x()) <= std::abs(n.y()) && std::abs(n.x()) <= std::abs(n.z()) ? Vec3::UnitX()
                    : std::abs(n.y()) <= std::abs(n.z())                                       ? Vec3::UnitY()
                                                                                               : Vec3::UnitZ();
  *t1 = n.cross(axis).normalized();
  *t2 = n.cross(*t1);
}

}  // namespace

CurvatureField estimate_curvature(const TriMesh& mesh) {
  const Index nv = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  CurvatureField out;
  // Fixed-size Eigen types are not initialised by resize(): every element is
  // written by the passes below.
  out.tensor.resize(nv);
  out.normal.resize(nv);

  // 0. Face normals (zero on degenerate faces) and corner angles, once per
  //    face rather than once per corner visit.
  const auto face_normal = scratch<Vec3>(nf);
  const auto corner = scratch<Vec3>(nf);  // angles now, Voronoi weights after step 2
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      Vec3 n;
      face_normal[f].setZero();
      corner[f].setZero();
      if (!face_normal_checked(mesh, f, &n)) continue;
      face_normal[f] = n;
      for (int i = 0; i < 3; ++i) corner[f][i] = corner_angle(mesh, f, i);
    }
  });

  // 1. Vertex normals, angle-weighted (independent of how finely the fan is
  //    split, unlike face-count or area weights).
  const auto raw = scratch<Vec3>(nv);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      Vec3 sum = Vec3::Zero();
      mesh.for_each_outgoing(v, [&](Index h) {
        const Index f = TriMesh::face_of(h);
        sum += corner[f][int(h % 3)] * face_normal[f];
      });
      const double len = sum.norm();
      // A fan whose normals cancel (a fold) has no defined normal either.
      raw[v] = len > 0.0 && std::isfinite(len) ? Vec3(sum / len) : Vec3::Zero();
    }
  });
  // A vertex whose faces are all degenerate borrows from its neighbours (read
  // from `raw` only, so the result does not depend on the order).
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      if (raw[v] != Vec3::Zero()) {
        out.normal[v] = raw[v];
        continue;
      }
      out.normal[v].setZero();
      Vec3 sum = Vec3::Zero();
      mesh.for_each_outgoing(v, [&](Index h) {
        sum += raw[mesh.to(h)];
        if (mesh.ccw_rotate(h) == kInvalid) sum += raw[mesh.from(TriMesh::prev(h))];
      });
      const double len = sum.norm();
      if (len > 0.0 && std::isfinite(len)) out.normal[v] = sum / len;
    }
  });
  const VertexData<Vec3>& normal = out.normal;

  // 2. Per-face second fundamental form II = [a b; b c] in the face frame
  //    (u, n_f x u) from normal differences, and the mixed Voronoi area of
  //    each corner as its weight (zero when the face is unusable).
  // face_u and face_abc are read only where the corner weight is positive.
  const auto face_u = scratch<Vec3>(nf);
  const auto face_abc = scratch<Vec3>(nf);
  Vec3* const corner_weight = corner.get();
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      const Vec3 nf_unit = face_normal[f];
      corner_weight[f] = Vec3::Zero();
      if (nf_unit == Vec3::Zero()) continue;
      const Triangle& t = mesh.triangle(f);
      if (normal[t[0]] == Vec3::Zero() || normal[t[1]] == Vec3::Zero() || normal[t[2]] == Vec3::Zero()) continue;
      const Vec3 x[3] = {mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2])};
      // e[i] is the edge opposite corner i, dn[i] the change of normal along it.
      Vec3 e[3], dn[3];
      for (int i = 0; i < 3; ++i) {
        e[i] = x[(i + 2) % 3] - x[(i + 1) % 3];
        dn[i] = normal[t[(i + 2) % 3]] - normal[t[(i + 1) % 3]];
      }
      int longest = 0;
      for (int i = 1; i < 3; ++i)
        if (e[i].squaredNorm() > e[longest].squaredNorm()) longest = i;
      const double L = e[longest].norm();
      const Vec3 u = e[longest] / L;
      const Vec3 w = nf_unit.cross(u);
      // Least squares for (a, b, c) with II (e.u, e.w) = (dn.u, dn.w) on each
      // edge. Edge coordinates are scaled by 1/L so the normal matrix is O(1)
      // at any model scale; the solution is then L * II.
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      Vec3 rhs = Vec3::Zero();
      for (int i = 0; i < 3; ++i) {
        const double eu = e[i].dot(u) / L, ew = e[i].dot(w) / L;
        const double du = dn[i].dot(u), dw = dn[i].dot(w);
        M(0, 0) += eu * eu;
        M(0, 1) += eu * ew;
        M(1, 1) += eu * eu + ew * ew;
        M(1, 2) += eu * ew;
        M(2, 2) += ew * ew;
        rhs += Vec3(du * eu, du * ew + dw * eu, dw * ew);
      }
      M(1, 0) = M(0, 1);
      M(2, 1) = M(1, 2);
      Vec3 abc;
      if (!solve_symmetric3(M, rhs, &abc)) continue;
      face_u[f] = u;
      face_abc[f] = abc / L;

      // Mixed Voronoi areas (Meyer et al. 2003): the Voronoi share of each
      // corner on a non-obtuse face, area/2 at an obtuse corner and area/4 at
      // the other two otherwise, so the weights are positive and sum to the area.
      const double twice_area = (x[1] - x[0]).cross(x[2] - x[0]).norm();
      const double area = 0.5 * twice_area;
      double cot[3];
      int obtuse = -1;
      for (int i = 0; i < 3; ++i) {
        const Vec3 a = x[(i + 1) % 3] - x[i], b = x[(i + 2) % 3] - x[i];
        cot[i] = a.dot(b) / twice_area;
        if (cot[i] < 0.0) obtuse = i;
      }
      Vec3 cw;
      if (obtuse < 0) {
        for (int i = 0; i < 3; ++i)
          // Edges (i, i+1) and (i, i+2) are opposite corners i+2 and i+1.
          cw[i] = (e[(i + 2) % 3].squaredNorm() * cot[(i + 2) % 3] + e[(i + 1) % 3].squaredNorm() * cot[(i + 1) % 3]) /
                  8.0;
      } else {
        cw.setConstant(area / 4.0);
        cw[obtuse] = area / 2.0;
      }
      corner_weight[f] = cw;
    }
  });

  // 3. Average the face forms at each vertex after rotating each face frame
  //    into the vertex tangent plane (the smallest rotation taking n_f to n_v)
  //    and re-expressing it in a vertex frame (t1, t2): II_v = P^T II_f P with
  //    P the 2x2 coordinates of the rotated face frame (Rusinkiewicz 2004, 3.2).
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      const Vec3& n = normal[v];
      out.tensor[v].setZero();
      if (n == Vec3::Zero()) continue;
      Vec3 t1, t2;
      tangent_frame(n, &t1, &t2);
      double s00 = 0.0, s01 = 0.0, s11 = 0.0, wsum = 0.0;
      mesh.for_each_outgoing(v, [&](Index h) {
        const Index f = TriMesh::face_of(h);
        const double wt = corner_weight[f][int(h % 3)];
        if (!(wt > 0.0)) return;
        const Vec3& nf_unit = face_normal[f];
        // A face folded against the vertex normal describes a crease, not
        // the smooth surface the tensor models.
        const double c = nf_unit.dot(n);
        if (!(c > 0.0)) return;
        // Rodrigues with axis k = n_f x n (|k| = sin), applied to u and w.
        const Vec3 k = nf_unit.cross(n);
        auto rotate = [&](const Vec3& x) {
          const Vec3 kx = k.cross(x);
          return Vec3(x + kx + k.cross(kx) / (1.0 + c));
        };
        const Vec3 u = rotate(face_u[f]), w = rotate(nf_unit.cross(face_u[f]));
        const double p00 = u.dot(t1), p01 = u.dot(t2), p10 = w.dot(t1), p11 = w.dot(t2);
        const Vec3& abc = face_abc[f];
        // II_v(x, y) = II_f([u.x, w.x], [u.y, w.y]) for x, y in {t1, t2}.
        auto form = [&](double xu, double xw, double yu, double yw) {
          return abc[0] * xu * yu + abc[1] * (xu * yw + xw * yu) + abc[2] * xw * yw;
        };
        s00 += wt * form(p00, p10, p00, p10);
        s01 += wt * form(p00, p10, p01, p11);
        s11 += wt * form(p01, p11, p01, p11);
        wsum += wt;
      });
      if (!(wsum > 0.0)) continue;
      s00 /= wsum;
      s01 /= wsum;
      s11 /= wsum;
      const Eigen::Matrix3d S = s00 * t1 * t1.transpose() + s01 * (t1 * t2.transpose() + t2 * t1.transpose()) +
                                s11 * t2 * t2.transpose();
      if (S.allFinite()) out.tensor[v] = S;
    }
  });
  return out;
}

PrincipalCurvatures principal_curvatures(const Eigen::Matrix3d& tensor, const Vec3& normal) {
  PrincipalCurvatures pc;
  const double len = normal.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return pc;
  const Vec3 n = normal / len;
  Vec3 t1, t2;
  tangent_frame(n, &t1, &t2);
  const double a = t1.dot(tensor * t1), b = 0.5 * (t1.dot(tensor * t2) + t2.dot(tensor * t1)),
               c = t2.dot(tensor * t2);
  const double mean = 0.5 * (a + c), rad = std::hypot(0.5 * (a - c), b);
  pc.k_max = mean + rad;
  pc.k_min = mean - rad;
  const double theta = 0.5 * std::atan2(2.0 * b, a - c);
  pc.d_max = std::cos(theta) * t1 + std::sin(theta) * t2;
  pc.d_min = n.cross(pc.d_max);
  return pc;
}

double normal_curvature(const Eigen::Matrix3d& tensor, const Vec3& normal, const Vec3& direction) {
  const double nlen = normal.norm();
  Vec3 d = direction;
  if (nlen > 0.0 && std::isfinite(nlen)) d -= d.dot(normal) * normal / (nlen * nlen);
  const double len = d.norm();
  // A direction (almost) along the normal has no tangent part to measure along.
  if (!(len > 1e-12 * direction.norm()) || !std::isfinite(len)) return 0.0;
  d /= len;
  return d.dot(tensor * d);
}

}  // namespace hquad
