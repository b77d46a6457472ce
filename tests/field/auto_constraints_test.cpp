#include "hquad/field/auto_constraints.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hquad/errors.h"
#include "hquad/field/critical_points.h"
#include "shapes.h"

using namespace hquad;

namespace {

// A sphere with three protrusions along +x, +y and +z.
const std::vector<Vec3> kTips = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};

TriMesh bumpy_sphere(int levels = 4) {
  auto s = shapes::icosphere(levels);
  for (Vec3& p : s.positions) {
    double grow = 1.0;
    for (const Vec3& d : kTips) grow += 0.8 * std::exp(-(p - d).squaredNorm() / 0.04);
    p *= grow;
  }
  return s.mesh();
}

Index nearest_vertex(const TriMesh& m, const Vec3& p) {
  Index best = 0;
  for (Index v = 1; v < m.num_vertices(); ++v)
    if ((m.position(v) - p).squaredNorm() < (m.position(best) - p).squaredNorm()) best = v;
  return best;
}

}  // namespace

TEST(AutoConstraints, FindsTheTipsOfProtrusions) {
  const TriMesh m = bumpy_sphere();
  AutoConstraintOptions o;
  o.seeds = {nearest_vertex(m, 1.8 * kTips[0])};
  o.cluster_radius = 0.5;
  const AutoConstraints a = auto_constraints(m, o);
  ASSERT_EQ(a.seeds.size(), 1u);
  EXPECT_EQ(a.seeds[0], o.seeds[0]);
  // The two other tips are maxima of the Poisson field, with values in (0, 1].
  for (int k : {1, 2}) {
    bool found = false;
    for (Index v : a.maxima) found = found || (m.position(v) - 1.8 * kTips[k]).norm() < 0.25;
    EXPECT_TRUE(found) << "no maximum near tip " << k;
  }
  ASSERT_EQ(a.constraints.vertices.size(), a.seeds.size() + a.maxima.size());
  EXPECT_EQ(a.constraints.values[0], 0.0);
  for (std::size_t k = 1; k < a.constraints.values.size(); ++k) {
    EXPECT_GT(a.constraints.values[k], 0.0);
    EXPECT_LE(a.constraints.values[k], 1.0);
  }
  // The harmonic field under these constraints has its extrema exactly there.
  const VertexData<double> u = solve_harmonic(m, a.constraints);
  const CriticalPoints cp = classify_critical_points(m, u);
  EXPECT_TRUE(cp.morse_ok);
  EXPECT_EQ(cp.total.minima, 1u);
  EXPECT_EQ(cp.total.maxima, a.maxima.size());
}

TEST(AutoConstraints, ClusteringMergesNearbyMaxima) {
  const TriMesh m = bumpy_sphere();
  AutoConstraintOptions o;
  o.seeds = {nearest_vertex(m, 1.8 * kTips[0])};
  o.cluster_radius = 10.0;  // larger than the model: one maximum is left
  const AutoConstraints a = auto_constraints(m, o);
  EXPECT_EQ(a.maxima.size(), 1u);
  EXPECT_GE(a.raw_maxima, a.maxima.size());
}

TEST(AutoConstraints, AutomaticSeedAndBadSeeds) {
  const TriMesh m = bumpy_sphere();
  const AutoConstraints a = auto_constraints(m);
  ASSERT_EQ(a.seeds.size(), 1u);
  EXPECT_GE(a.maxima.size(), 1u);
  AutoConstraintOptions bad;
  bad.seeds = {m.num_vertices() + 5};
  EXPECT_THROW(auto_constraints(m, bad), ConstraintError);
  AutoConstraintOptions two;
  two.seeds = {0, 1};
  EXPECT_THROW(auto_constraints(m, two), ConstraintError);
}

// Above 20,000 free vertices the Poisson field is iterated. With several
// maxima their values matter: the solve goes on to its tolerance, bit for bit
// as without the early question.
TEST(AutoConstraints, SeveralMaximaSolvedToTheEnd) {
  const TriMesh m = bumpy_sphere(6);  // 40,962 vertices, three tips
  ASSERT_GE(m.num_vertices(), 20000u);
  AutoConstraintOptions early;
  early.cluster_radius = 0.5;
  AutoConstraintOptions never = early;
  never.single_maximum_tolerance = 0;
  const AutoConstraints a = auto_constraints(m, early);
  const AutoConstraints b = auto_constraints(m, never);
  EXPECT_GE(a.maxima.size(), 2u);
  EXPECT_FALSE(a.poisson_stopped_early);
  EXPECT_GT(a.poisson_iterations, 0);
  EXPECT_EQ(a.poisson_iterations, b.poisson_iterations);
  EXPECT_EQ(a.maxima, b.maxima);
  EXPECT_EQ(a.constraints.vertices, b.constraints.vertices);
  EXPECT_EQ(a.constraints.values, b.constraints.values);  // exactly
  AutoConstraintOptions bad = early;
  bad.single_maximum_tolerance = 1;
  EXPECT_THROW(auto_constraints(m, bad), OptionError);
}

// One maximum (a sphere with one tip, seeded at the tip): its value is 1
// whatever the accuracy, so the solve stops at the loose tolerance with the
// constraints of the full solve.
TEST(AutoConstraints, SingleMaximumStopsEarly) {
  auto s = shapes::icosphere(6);
  for (Vec3& p : s.positions) p *= 1.0 + 0.8 * std::exp(-(p - kTips[0]).squaredNorm() / 0.04);
  const TriMesh m = s.mesh();
  AutoConstraintOptions early;
  early.seeds = {nearest_vertex(m, 1.8 * kTips[0])};
  AutoConstraintOptions never = early;
  never.single_maximum_tolerance = 0;
  const AutoConstraints a = auto_constraints(m, early);
  const AutoConstraints b = auto_constraints(m, never);
  ASSERT_EQ(b.raw_maxima, 1u);
  EXPECT_TRUE(a.poisson_stopped_early);
  EXPECT_FALSE(b.poisson_stopped_early);
  EXPECT_LT(a.poisson_iterations, b.poisson_iterations);
  EXPECT_EQ(a.constraints.vertices, b.constraints.vertices);
  EXPECT_EQ(a.constraints.values, b.constraints.values);
  EXPECT_EQ(a.constraints.values.back(), 1.0);
}
