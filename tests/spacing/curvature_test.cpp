#include "hquad/spacing/curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shapes.h"

using namespace hquad;

namespace {

shapes::Shape scaled(shapes::Shape s, double scale, const Vec3& offset = Vec3::Zero()) {
  for (Vec3& p : s.positions) p = scale * p + offset;
  return s;
}

shapes::Shape flipped(shapes::Shape s) {
  for (Triangle& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

void expect_all_finite(const CurvatureField& c) {
  for (std::size_t v = 0; v < c.tensor.size(); ++v) {
    EXPECT_TRUE(c.tensor[v].allFinite()) << "vertex " << v;
    EXPECT_TRUE(c.normal[v].allFinite()) << "vertex " << v;
    EXPECT_LT((c.tensor[v] - c.tensor[v].transpose()).norm(), 1e-12 * (1 + c.tensor[v].norm()));
  }
}

// Fraction of `count` checks that passed, for "at most vertices" statements.
double fraction(int passed, int count) { return count ? double(passed) / count : 0.0; }

}  // namespace

TEST(Curvature, SphereIsUmbilicWithPositiveCurvature) {
  const double r = 2.5;
  const Vec3 centre(10, -3, 7);
  const TriMesh m = scaled(shapes::icosphere(4), r, centre).mesh();
  const CurvatureField c = estimate_curvature(m);
  ASSERT_EQ(c.tensor.size(), m.num_vertices());
  expect_all_finite(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  int good = 0, total = 0;
  // Positions are recentred, so the sphere's centre in mesh coordinates is centre - origin.
  const Vec3 mesh_centre = centre - m.origin();
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 radial = (m.position(v) - mesh_centre).normalized();
    EXPECT_NEAR(c.normal[v].norm(), 1.0, 1e-12);
    EXPECT_GT(c.normal[v].dot(radial), 0.9999) << "outward normal at " << v;
    EXPECT_LT((c.tensor[v] * c.normal[v]).norm(), 1e-9) << "tensor is tangent";
    const PrincipalCurvatures pc = principal_curvatures(c.tensor[v], c.normal[v]);
    EXPECT_GT(pc.k_min, 0.0) << "convex with outward normals is positive";
    const Vec3 d = std::cos(angle(rng)) * pc.d_max + std::sin(angle(rng)) * pc.d_min;
    const double k = normal_curvature(c.tensor[v], c.normal[v], d.normalized());
    good += std::abs(pc.k_max - 1 / r) < 0.05 / r && std::abs(pc.k_min - 1 / r) < 0.05 / r &&
            std::abs(k - 1 / r) < 0.05 / r;
    ++total;
  }
  EXPECT_GE(fraction(good, total), 0.95);
}

TEST(Curvature, UvSphereAwayFromThePoles) {
  const double r = 0.3;
  const int n_lat = 40, n_lon = 80;
  const TriMesh m = shapes::uv_sphere(n_lat, n_lon, r).mesh();
  const CurvatureField c = estimate_curvature(m);
  expect_all_finite(c);
  int good = 0, total = 0;
  for (Index v = 1; v + 1 < m.num_vertices(); ++v) {
    const Vec3 p = m.position(v) + m.origin();
    if (std::abs(p.z()) > 0.8 * r) continue;  // latitude within about +-53 degrees
    const PrincipalCurvatures pc = principal_curvatures(c.tensor[v], c.normal[v]);
    good += std::abs(pc.k_max - 1 / r) < 0.05 / r && std::abs(pc.k_min - 1 / r) < 0.05 / r;
    ++total;
  }
  EXPECT_GT(total, 1000);
  EXPECT_GE(fraction(good, total), 0.95);
}

TEST(Curvature, CylinderAxisIsFlatAroundIsOneOverR) {
  const double r = 0.5;
  const int n_around = 64, n_along = 40;
  const TriMesh m = shapes::cylinder(n_around, n_along, r, 3.0).mesh();
  const CurvatureField c = estimate_curvature(m);
  expect_all_finite(c);
  for (int k = 1; k < n_along; ++k)
    for (int i = 0; i < n_around; ++i) {
      const Index v = Index(k * n_around + i);
      const Vec3 p = m.position(v) + m.origin();
      const Vec3 around = Vec3(-p.y(), p.x(), 0).normalized();
      EXPECT_NEAR(normal_curvature(c.tensor[v], c.normal[v], Vec3::UnitZ()), 0.0, 0.01 / r) << v;
      EXPECT_NEAR(normal_curvature(c.tensor[v], c.normal[v], around), 1 / r, 0.05 / r) << v;
      const PrincipalCurvatures pc = principal_curvatures(c.tensor[v], c.normal[v]);
      EXPECT_GT(std::abs(pc.d_min.z()), 0.99) << "the flat direction is the axis";
    }
  // Boundary rings: one-sided fans, still finite and of the right sign around.
  for (int i = 0; i < n_around; ++i) {
    const Vec3 p = m.position(Index(i)) + m.origin();
    const Vec3 around = Vec3(-p.y(), p.x(), 0).normalized();
    EXPECT_GT(normal_curvature(c.tensor[i], c.normal[i], around), 0.5 / r);
  }
}

TEST(Curvature, PlanesAreFlat) {
  shapes::Shape tilted = shapes::perturbed(shapes::grid(12, 9, 3.0, 2.0), 0.3, 5);
  for (Vec3& p : tilted.positions) p.z() = 0.0;
  int which = 0;
  for (const shapes::Shape& s : {shapes::grid(10, 10), shapes::grid(7, 13, 2.0, 5.0, false), tilted}) {
    SCOPED_TRACE(which++);
    const TriMesh m = s.mesh();
    const CurvatureField c = estimate_curvature(m);
    for (Index v = 0; v < m.num_vertices(); ++v) {
      EXPECT_LT(c.tensor[v].norm(), 1e-9) << v;
      // +z, or -z where the perturbation folded the sheet over.
      EXPECT_NEAR(std::abs(c.normal[v].z()), 1.0, 1e-12);
    }
  }
}

TEST(Curvature, TorusPrincipalCurvaturesOnBothEquators) {
  const double R = 2.0, r = 0.7;
  const int n_major = 96, n_minor = 48;
  const TriMesh m = shapes::torus(n_major, n_minor, R, r).mesh();
  const CurvatureField c = estimate_curvature(m);
  expect_all_finite(c);
  for (int i = 0; i < n_major; ++i) {
    // Outer equator (j = 0): elliptic, k_max = 1/r along the minor circle
    // (vertical there), k_min = 1/(R + r) along the major circle.
    {
      const Index v = Index(i * n_minor);
      const PrincipalCurvatures pc = principal_curvatures(c.tensor[v], c.normal[v]);
      EXPECT_NEAR(pc.k_max, 1 / r, 0.03 / r) << v;
      EXPECT_NEAR(pc.k_min, 1 / (R + r), 0.03 / (R + r)) << v;
      EXPECT_GT(std::abs(pc.d_max.z()), 0.98);
      EXPECT_LT(std::abs(pc.d_min.z()), 0.2);
    }
    // Inner equator (j = n_minor / 2): hyperbolic, k_max = 1/r along the
    // minor circle, k_min = -1/(R - r) along the major circle.
    {
      const Index v = Index(i * n_minor + n_minor / 2);
      const PrincipalCurvatures pc = principal_curvatures(c.tensor[v], c.normal[v]);
      EXPECT_NEAR(pc.k_max, 1 / r, 0.03 / r) << v;
      EXPECT_NEAR(pc.k_min, -1 / (R - r), 0.03 / (R - r)) << v;
      EXPECT_GT(std::abs(pc.d_max.z()), 0.98);
    }
  }
}

TEST(Curvature, ScalesAsOneOverLengthAndFlipsWithOrientation) {
  const shapes::Shape s = shapes::perturbed(shapes::torus(30, 14), 0.05, 2);
  const CurvatureField a = estimate_curvature(s.mesh());
  const CurvatureField big = estimate_curvature(scaled(s, 1000.0, Vec3(5e5, -2e5, 1e4)).mesh());
  const CurvatureField flip = estimate_curvature(flipped(s).mesh());
  for (std::size_t v = 0; v < a.tensor.size(); ++v) {
    const double tol = 1e-8 * (1 + a.tensor[v].norm());
    EXPECT_LT((1000.0 * big.tensor[v] - a.tensor[v]).norm(), tol) << v;
    EXPECT_LT((big.normal[v] - a.normal[v]).norm(), 1e-9);
    EXPECT_LT((flip.tensor[v] + a.tensor[v]).norm(), tol) << v;
    EXPECT_LT((flip.normal[v] + a.normal[v]).norm(), 1e-12);
  }
}

TEST(Curvature, FiniteOnDegenerateAndBoundaryMeshes) {
  // A curved open patch (paraboloid) with a zero-area face (corner 2 on the
  // segment between corners 0 and 1), a zero-length edge (two vertices at the
  // same position) and an unreferenced vertex.
  shapes::Shape s = shapes::grid(8, 8, 1.0, 1.0);
  for (Vec3& p : s.positions) p.z() = 0.5 * (p.x() * p.x() + p.y() * p.y());
  const Triangle t = s.triangles[20];
  s.positions[t[2]] = 0.5 * (s.positions[t[0]] + s.positions[t[1]]);
  const Triangle u = s.triangles[70];
  s.positions[u[1]] = s.positions[u[0]];
  s.positions.emplace_back(3, 3, 3);
  const TriMesh m = s.mesh();
  EXPECT_LT(m.face_area(20), 1e-15);  // zero up to the rounding of recentring
  const CurvatureField c = estimate_curvature(m);
  expect_all_finite(c);
  EXPECT_EQ(c.normal.back(), Vec3::Zero());
  EXPECT_EQ(c.tensor.back(), Eigen::Matrix3d::Zero());
  for (Index v = 0; v + 1 < m.num_vertices(); ++v) {
    EXPECT_NEAR(c.normal[v].norm(), 1.0, 1e-12) << v;
    // Paraboloid curvature is at most 1; allow the degenerate neighbourhood
    // to be inaccurate, but not wild.
    EXPECT_LT(c.tensor[v].norm(), 10.0) << v;
  }
  // Slivers and needles: a strongly perturbed sphere stays finite.
  expect_all_finite(estimate_curvature(shapes::perturbed(shapes::icosphere(3), 0.45, 9).mesh()));
}

TEST(Curvature, PrincipalCurvaturesOfAKnownTensor) {
  const Vec3 n = Vec3(1, 2, 2).normalized();
  const Vec3 a = n.cross(Vec3::UnitX()).normalized(), b = n.cross(a);
  const Eigen::Matrix3d S = 3.0 * a * a.transpose() - 1.5 * b * b.transpose();
  const PrincipalCurvatures pc = principal_curvatures(S, n);
  EXPECT_NEAR(pc.k_max, 3.0, 1e-12);
  EXPECT_NEAR(pc.k_min, -1.5, 1e-12);
  EXPECT_NEAR(std::abs(pc.d_max.dot(a)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(pc.d_min.dot(b)), 1.0, 1e-12);
  EXPECT_NEAR(normal_curvature(S, n, a + b), 0.75, 1e-12);  // (3 - 1.5) / 2
  EXPECT_NEAR(normal_curvature(S, n, 2.0 * a + 7.0 * n), 3.0, 1e-12);  // normal part projected away
  EXPECT_EQ(normal_curvature(S, n, n), 0.0);
  const PrincipalCurvatures none = principal_curvatures(S, Vec3::Zero());
  EXPECT_EQ(none.k_max, 0.0);
  EXPECT_EQ(none.d_max, Vec3::Zero());
}
