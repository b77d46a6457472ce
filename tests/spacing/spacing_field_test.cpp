#include "hquad/spacing/spacing_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "hquad/errors.h"
#include "hquad/field/gradient.h"
#include "hquad/mesh/edge_paths.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Gradient fields of u(x) = w . x (a height function), computed on the mesh.
GradientField height_gradient(const TriMesh& m, const Vec3& w) {
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = w.dot(m.position(v));
  return compute_gradient(m, u);
}

void expect_finite_positive(const SpacingField& s, Index nv) {
  ASSERT_EQ(s.h1.size(), nv);
  ASSERT_EQ(s.h2.size(), nv);
  for (Index v = 0; v < nv; ++v) {
    EXPECT_TRUE(std::isfinite(s.h1[v]) && s.h1[v] > 0.0) << v;
    EXPECT_TRUE(std::isfinite(s.h2[v]) && s.h2[v] > 0.0) << v;
    EXPECT_LE(s.min, std::min(s.h1[v], s.h2[v]));
    EXPECT_GE(s.max, std::max(s.h1[v], s.h2[v]));
  }
}

}  // namespace

TEST(Spacing, AlphaZeroIsIsotropicWithSmallerSpacingAtCriticalPoints) {
  const TriMesh m = shapes::icosphere(3).mesh();
  const GradientField g = height_gradient(m, Vec3::UnitZ());
  const std::vector<Index> critical = {5, 17};
  SpacingOptions o;
  o.h = 0.1;
  o.critical_factor = 0.6;
  o.critical_radius = 3.0;
  const SpacingField s = compute_spacing(m, g.g1, g.g2, critical, o);
  expect_finite_positive(s, m.num_vertices());
  EXPECT_DOUBLE_EQ(s.min, 0.6 * o.h);
  EXPECT_DOUBLE_EQ(s.max, o.h);
  const std::vector<double> dist = edge_distances(m, critical);
  std::vector<Index> order(m.num_vertices());
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return dist[a] < dist[b]; });
  double previous = 0.0;
  for (Index v : order) {
    EXPECT_EQ(s.h1[v], s.h2[v]) << v;
    if (dist[v] == 0.0) {
      EXPECT_DOUBLE_EQ(s.h1[v], 0.6 * o.h);
    }
    if (dist[v] >= o.critical_radius * o.h) {
      EXPECT_EQ(s.h1[v], o.h) << "isotropic far away";
    }
    EXPECT_GE(s.h1[v], previous) << "monotone in the distance";
    previous = s.h1[v];
  }
  // Some vertices are strictly in the blend zone.
  EXPECT_TRUE(std::any_of(order.begin(), order.end(),
                          [&](Index v) { return s.h1[v] > 0.61 * o.h && s.h1[v] < 0.99 * o.h; }));

  // No critical vertices, or radius 0: exactly h away from them.
  const SpacingField none = compute_spacing(m, g.g1, g.g2, {}, o);
  for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_EQ(none.h1[v], o.h);
  o.critical_radius = 0.0;
  const SpacingField point = compute_spacing(m, g.g1, g.g2, critical, o);
  for (Index v = 0; v < m.num_vertices(); ++v)
    EXPECT_EQ(point.h1[v], dist[v] == 0.0 ? 0.6 * o.h : o.h) << v;
}

TEST(Spacing, CylinderSpacingFollowsTheCurvatureAcrossTheFlow) {
  // g1 along the axis (u = z): isolines are the circles around. h2 (spacing of
  // isolines, curvature along g1 = axis = 0) stays h; h1 (spacing of gradient
  // lines, curvature along g2 = around = 1/r) shrinks.
  const double r = 1.0, height = 2.0;
  const int n_around = 64, n_along = 32;
  const TriMesh m = shapes::cylinder(n_around, n_along, r, height).mesh();
  const GradientField g = height_gradient(m, Vec3::UnitZ());
  SpacingOptions o;
  o.h = 0.05;
  o.alpha = 5.0;
  const SpacingField s = compute_spacing(m, g.g1, g.g2, {}, o);
  expect_finite_positive(s, m.num_vertices());
  const double k_hat = m.bbox_diagonal() / r;
  const double expected_h1 = o.h / (1 + o.alpha * std::log10(1 + k_hat));
  // Rings farther from the boundary than the smoothing reaches.
  for (int k = o.smoothing_steps + 1; k + o.smoothing_steps + 1 <= n_along; ++k)
    for (int i = 0; i < n_around; ++i) {
      const Index v = Index(k * n_around + i);
      EXPECT_NEAR(s.h2[v] / o.h, 1.0, 0.01) << v;
      EXPECT_NEAR(s.h1[v] / expected_h1, 1.0, 0.05) << v;
      EXPECT_LT(s.h1[v], 0.5 * o.h);
    }
  // Swapping the roles of the fields swaps h1 and h2.
  const SpacingField t = compute_spacing(m, g.g2, g.g1, {}, o);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    EXPECT_NEAR(t.h1[v], s.h2[v], 1e-12 * o.h);
    EXPECT_NEAR(t.h2[v], s.h1[v], 1e-12 * o.h);
  }
}

TEST(Spacing, SphereIsIsotropicForAnyField) {
  const TriMesh m = shapes::icosphere(4).mesh();
  const GradientField g = height_gradient(m, Vec3(1, 2, 3).normalized());
  SpacingOptions o;
  o.h = 0.02;
  o.alpha = 2.0;
  o.critical_factor = 1.0;
  const SpacingField s = compute_spacing(m, g.g1, g.g2, {}, o);
  expect_finite_positive(s, m.num_vertices());
  const double expected = o.h / (1 + o.alpha * std::log10(1 + m.bbox_diagonal()));
  int good = 0;
  for (Index v = 0; v < m.num_vertices(); ++v)
    good += std::abs(s.h1[v] / expected - 1) < 0.03 && std::abs(s.h2[v] / expected - 1) < 0.03;
  EXPECT_GE(good, int(0.95 * m.num_vertices()));
}

TEST(Spacing, ScaleInvariant) {
  const shapes::Shape base = shapes::perturbed(shapes::torus(40, 18), 0.05, 4);
  shapes::Shape big = base;
  for (Vec3& p : big.positions) p = 1000.0 * p + Vec3(1e6, 2e6, -3e5);
  const TriMesh a = base.mesh(), b = big.mesh();
  const GradientField ga = height_gradient(a, Vec3(1, 0, 0.3)), gb = height_gradient(b, Vec3(1, 0, 0.3));
  const std::vector<Index> critical = {0, 333};
  SpacingOptions oa;
  oa.h = 0.1;
  oa.alpha = 3.0;
  SpacingOptions ob = oa;
  ob.h = 1000.0 * oa.h;
  const SpacingField sa = compute_spacing(a, ga.g1, ga.g2, critical, oa);
  const SpacingField sb = compute_spacing(b, gb.g1, gb.g2, critical, ob);
  expect_finite_positive(sa, a.num_vertices());
  for (Index v = 0; v < a.num_vertices(); ++v) {
    EXPECT_NEAR(sa.h1[v] / oa.h, sb.h1[v] / ob.h, 1e-9) << v;
    EXPECT_NEAR(sa.h2[v] / oa.h, sb.h2[v] / ob.h, 1e-9) << v;
  }
  EXPECT_NEAR(sa.min / oa.h, sb.min / ob.h, 1e-9);
  EXPECT_NEAR(sa.max / oa.h, sb.max / ob.h, 1e-9);
  // Anisotropic: the torus has different curvature along its two circles.
  EXPECT_LT(sa.min, 0.5 * sa.max);
}

TEST(Spacing, CriticalFactorMultipliesTheCurvatureSpacing) {
  const TriMesh m = shapes::torus(30, 12).mesh();
  const GradientField g = height_gradient(m, Vec3::UnitX());
  SpacingOptions o;
  o.h = 0.2;
  o.alpha = 4.0;
  o.critical_factor = 0.5;
  const SpacingField with = compute_spacing(m, g.g1, g.g2, {7}, o);
  const SpacingField without = compute_spacing(m, g.g1, g.g2, {}, o);
  EXPECT_NEAR(with.h1[7], 0.5 * without.h1[7], 1e-15);
  EXPECT_NEAR(with.h2[7], 0.5 * without.h2[7], 1e-15);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    EXPECT_LE(with.h1[v], without.h1[v]);
    EXPECT_GE(with.h1[v], 0.5 * without.h1[v] - 1e-15);
  }
  // Reusing a curvature estimate gives the same answer.
  const SpacingField reused = compute_spacing(m, estimate_curvature(m), g.g1, g.g2, {7}, o);
  EXPECT_EQ(reused.h1, with.h1);
  EXPECT_EQ(reused.h2, with.h2);
}

// The rounds of the vertex-count correction compute the directional
// curvature once and only the last step per h: bit for bit what the whole
// computation gives at each h, with and without critical points and alpha.
TEST(Spacing, DirectionalCurvatureOnceGivesTheSameSpacingAtEveryH) {
  const TriMesh m = shapes::torus(30, 12).mesh();
  const GradientField g = height_gradient(m, Vec3(1.0, 0.3, 0.2).normalized());
  const CurvatureField curvature = estimate_curvature(m);
  for (double alpha : {0.0, 1.0, 4.0}) {
    SpacingOptions o;
    o.alpha = alpha;
    const DirectionalCurvature k = alpha > 0 ? directional_curvature(m, curvature, g.g1, g.g2, o.smoothing_steps)
                                             : DirectionalCurvature{};
    for (double h : {0.2, 0.2 * 1.0837, 0.05}) {
      o.h = h;
      for (const std::vector<Index>& critical : {std::vector<Index>{}, std::vector<Index>{7, 100}}) {
        const SpacingField whole = compute_spacing(m, curvature, g.g1, g.g2, critical, o);
        const SpacingField once = compute_spacing(m, k, critical, o);
        EXPECT_EQ(once.h1, whole.h1) << alpha << " " << h;
        EXPECT_EQ(once.h2, whole.h2) << alpha << " " << h;
        EXPECT_EQ(once.min, whole.min);
        EXPECT_EQ(once.max, whole.max);
      }
    }
  }
  // A directional curvature of another mesh is a caller bug.
  SpacingOptions o;
  o.h = 0.1;
  o.alpha = 1.0;
  EXPECT_THROW(compute_spacing(m, DirectionalCurvature{}, {}, o), InternalError);
  EXPECT_THROW(directional_curvature(m, curvature, g.g1, g.g2, -1), OptionError);
}

TEST(Spacing, FinitePositiveOnDegenerateMeshesWithBoundary) {
  // Open paraboloid patch with a zero-area face, a zero-length edge and an
  // unreferenced vertex; the gradient is zero on the degenerate faces.
  shapes::Shape s = shapes::grid(10, 10, 2.0, 2.0);
  for (Vec3& p : s.positions) p.z() = 0.5 * ((p.x() - 1) * (p.x() - 1) + (p.y() - 1) * (p.y() - 1));
  const Triangle t = s.triangles[30];
  s.positions[t[2]] = 0.5 * (s.positions[t[0]] + s.positions[t[1]]);
  const Triangle u = s.triangles[111];
  s.positions[u[1]] = s.positions[u[0]];
  s.positions.emplace_back(5, 5, 5);
  const TriMesh m = s.mesh();
  ASSERT_LT(m.face_area(30), 1e-15);  // zero up to the rounding of recentring
  const GradientField g = height_gradient(m, Vec3(1, 0.5, 0));
  FaceData<Vec3> zero(m.num_faces(), Vec3::Zero());
  for (double alpha : {0.0, 1.0, 50.0}) {
    SpacingOptions o;
    o.h = 0.1;
    o.alpha = alpha;
    expect_finite_positive(compute_spacing(m, g.g1, g.g2, {t[2], u[0], Index(m.num_vertices() - 1)}, o),
                           m.num_vertices());
    // A field that is zero everywhere: isotropic fallback, h1 == h2.
    const SpacingField iso = compute_spacing(m, zero, zero, {}, o);
    expect_finite_positive(iso, m.num_vertices());
    for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_EQ(iso.h1[v], iso.h2[v]);
  }
}

TEST(Spacing, BadOptionsThrow) {
  const TriMesh m = shapes::grid(3, 3).mesh();
  const GradientField g = height_gradient(m, Vec3::UnitX());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto run = [&](SpacingOptions o) { return compute_spacing(m, g.g1, g.g2, {}, o); };
  SpacingOptions ok;
  ok.h = 0.1;
  EXPECT_NO_THROW(run(ok));
  for (double h : {0.0, -1.0, nan, inf}) {
    SpacingOptions o = ok;
    o.h = h;
    EXPECT_THROW(run(o), OptionError) << h;
  }
  for (double alpha : {-0.1, nan, inf}) {
    SpacingOptions o = ok;
    o.alpha = alpha;
    EXPECT_THROW(run(o), OptionError) << alpha;
  }
  SpacingOptions o = ok;
  o.smoothing_steps = -1;
  EXPECT_THROW(run(o), OptionError);
  for (double c : {0.0, -0.5, nan}) {
    o = ok;
    o.critical_factor = c;
    EXPECT_THROW(run(o), OptionError) << c;
  }
  for (double r : {-1.0, nan, inf}) {
    o = ok;
    o.critical_radius = r;
    EXPECT_THROW(run(o), OptionError) << r;
  }
  EXPECT_THROW(run(SpacingOptions{}), OptionError) << "h has no default";
  // Caller bugs.
  EXPECT_THROW(compute_spacing(m, {}, g.g2, {}, ok), InternalError);
  EXPECT_THROW(compute_spacing(m, g.g1, g.g2, {m.num_vertices()}, ok), InternalError);
  ok.alpha = 1.0;
  EXPECT_THROW(compute_spacing(m, CurvatureField{}, g.g1, g.g2, {}, ok), InternalError);
}

TEST(Spacing, InterpolateInFaceIsLinear) {
  const TriMesh m = shapes::perturbed(shapes::grid(4, 4), 0.2, 1).mesh();
  VertexData<double> val(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) val[v] = 3.0 * m.position(v).x() - m.position(v).y() + 0.5;
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    for (int i = 0; i < 3; ++i) {
      Vec3 b = Vec3::Zero();
      b[i] = 1.0;
      EXPECT_EQ(interpolate_in_face(m, val, f, b), val[t[i]]);
    }
    const Vec3 b(0.2, 0.3, 0.5);
    const Vec3 p = b[0] * m.position(t[0]) + b[1] * m.position(t[1]) + b[2] * m.position(t[2]);
    EXPECT_NEAR(interpolate_in_face(m, val, f, b), 3.0 * p.x() - p.y() + 0.5, 1e-12);
  }
}
