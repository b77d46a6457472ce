#include "hquad/field/gradient.h"

#include <algorithm>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"
#include "hquad/field/sparse_solver.h"

namespace hquad {

namespace {

// Below this ratio 2 * area / (longest edge)^2 (about the sine of the largest
// angle of a needle, or of pi minus it for a cap) the cross product is within
// a few thousand ulps of pure rounding noise (its error is ~ eps * l^2), so
// neither the face normal nor the gradient direction means anything.
constexpr double kDegenerateRatio = 1e-12;

}  // namespace

GradientField compute_gradient(const TriMesh& mesh, const VertexData<double>& u) {
  HQUAD_ASSERT(u.size() == mesh.num_vertices(), "compute_gradient: u needs one value per vertex");
  const Index nf = mesh.num_faces();
  GradientField g;
  // resize() leaves Eigen vectors uninitialised: the parallel loop below is
  // the first to touch the memory and writes every slot exactly once.
  g.g1.resize(nf);
  g.g2.resize(nf);
  detail::advise_huge_pages(g.g1.data(), nf * sizeof(Vec3));
  detail::advise_huge_pages(g.g2.data(), nf * sizeof(Vec3));
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, 4096), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = mesh.triangle(f);
      const Vec3& x0 = mesh.position(t[0]);
      const Vec3 e1 = x0 - mesh.position(t[2]);  // edge opposite corner 1, CCW
      const Vec3 e2 = mesh.position(t[1]) - x0;  // edge opposite corner 2, CCW
      const Vec3 e0 = mesh.position(t[2]) - mesh.position(t[1]);
      const Vec3 N = e2.cross(-e1);  // (x1 - x0) x (x2 - x0) = 2 * area * n
      const double N2 = N.squaredNorm();
      const double longest2 = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
      if (!(N2 > kDegenerateRatio * kDegenerateRatio * longest2 * longest2)) {
        g.g1[f] = g.g2[f] = Vec3::Zero();
        continue;
      }
      // grad u = sum_i u_i (n x e_i) / (2 area) with e_i the CCW edge opposite
      // corner i; the e_i sum to zero, so only differences of u enter (no
      // cancellation when u is large compared with its variation).
      const Vec3 g1 = N.cross((u[t[1]] - u[t[0]]) * e1 + (u[t[2]] - u[t[0]]) * e2) / N2;
      g.g1[f] = g1;
      g.g2[f] = N.cross(g1) / std::sqrt(N2);
    }
  });
  return g;
}

}  // namespace hquad
