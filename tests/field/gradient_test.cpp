#include "hquad/field/gradient.h"

#include <gtest/gtest.h>

#include "hquad/errors.h"
#include "hquad/field/harmonic.h"
#include "shapes.h"

using namespace hquad;

TEST(Gradient, LinearFieldOnAPlanarGrid) {
  for (const shapes::Shape& s : {shapes::grid(7, 5, 2.0, 1.0), shapes::perturbed(shapes::grid(7, 5), 0.3, 1)}) {
    shapes::Shape flat = s;
    for (Vec3& p : flat.positions) p.z() = 0.0;
    const TriMesh m = flat.mesh();
    VertexData<double> u(m.num_vertices());
    for (Index v = 0; v < m.num_vertices(); ++v) u[v] = 2.0 * m.position(v).x() + 3.0 * m.position(v).y();
    const GradientField g = compute_gradient(m, u);
    ASSERT_EQ(g.g1.size(), m.num_faces());
    for (Index f = 0; f < m.num_faces(); ++f) {
      EXPECT_LT((g.g1[f] - Vec3(2, 3, 0)).norm(), 1e-12) << "face " << f;
      EXPECT_LT((g.g2[f] - m.face_normal(f).cross(g.g1[f])).norm(), 1e-12);
      EXPECT_LT((g.g2[f] - Vec3(-3, 2, 0)).norm(), 1e-12);  // CCW rotation by +90 degrees, n = +z
    }
  }
}

TEST(Gradient, ReproducesTheFieldAlongEveryEdge) {
  // grad u . (x_j - x_i) = u_j - u_i on every edge of every face: the defining
  // property of eq. 9, on a curved surface.
  const TriMesh m = shapes::perturbed(shapes::torus(20, 10), 0.1, 3).mesh();
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = std::sin(m.position(v).x()) + m.position(v).z();
  const GradientField g = compute_gradient(m, u);
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      EXPECT_NEAR(g.g1[f].dot(m.position(b) - m.position(a)), u[b] - u[a], 1e-12);
    }
  }
}

TEST(Gradient, TangentOnASphere) {
  const TriMesh m = shapes::icosphere(3).mesh();
  const VertexData<double> u = solve_harmonic(m, {{0, 3, 50}, {0.0, 1.0, 0.4}});
  const GradientField g = compute_gradient(m, u);
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3 n = m.face_normal(f);
    EXPECT_NEAR(g.g1[f].dot(n), 0.0, 1e-12 * (1 + g.g1[f].norm()));
    EXPECT_NEAR(g.g2[f].dot(n), 0.0, 1e-12 * (1 + g.g1[f].norm()));
    EXPECT_NEAR(g.g1[f].dot(g.g2[f]), 0.0, 1e-12 * (1 + g.g1[f].squaredNorm()));
    EXPECT_NEAR(g.g1[f].norm(), g.g2[f].norm(), 1e-12 * (1 + g.g1[f].norm()));
  }
}

TEST(Gradient, ZeroOnZeroAreaFaces) {
  const TriMesh m = TriMesh::build({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 0, 0}},
                                   {{0, 4, 3}, {4, 2, 3}, {4, 1, 2}, {0, 5, 4}});
  const GradientField g = compute_gradient(m, {0.0, 2.0, 2.0, 0.0, 1.0, 5.0});
  EXPECT_EQ(g.g1[3], Vec3::Zero());
  EXPECT_EQ(g.g2[3], Vec3::Zero());
  EXPECT_LT((g.g1[0] - Vec3(1, 0, 0)).norm(), 1e-14);
  EXPECT_THROW(compute_gradient(m, {1.0, 2.0}), InternalError);
}
