#include "hquad/remesh.h"

#include <gtest/gtest.h>

#include "hquad/field/resolve_constraints.h"
#include "hquad/mesh/closest_point.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

// Two meridian rings of shapes::torus(80, 30): u = 0 on ring 0, u = 1 on ring 40.
VertexConstraints torus_loops() {
  VertexConstraints c;
  for (Index j = 0; j < 30; ++j) {
    c.vertices.push_back(0 * 30 + j);
    c.values.push_back(0.0);
    c.vertices.push_back(40 * 30 + j);
    c.values.push_back(1.0);
  }
  return c;
}

}  // namespace

TEST(Remesh, SphereWithPoleConstraints) {
  const auto s = shapes::uv_sphere(40, 60);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 600;
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}}), o);
  expect_valid(pm, r);
  EXPECT_TRUE(r.check.closed());
  // Apart from the two fans every face is a quad, or a larger polygon whose
  // extra corners are straight-angle ends of stopped lines; every vertex other
  // than the poles and those line ends has valence 4.
  const std::vector<int> valence = vertex_valences(r.mesh);
  auto is_pole = [&](Index v) {
    const SurfacePoint& p = r.vertex_points[v];
    return p.kind == SurfacePoint::Kind::Vertex && (p.element == 0 || p.element == s.positions.size() - 1);
  };
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index n = r.mesh.face_size(f);
    const Index* fv = r.mesh.face(f);
    int straight = 0, poles = 0;
    for (Index i = 0; i < n; ++i) {
      straight += r.straight_vertices[fv[i]];
      poles += is_pole(fv[i]);
    }
    if (n == 3) {
      EXPECT_EQ(poles, 1) << "a triangle away from the poles";
    }
    if (n > 4) {
      EXPECT_GE(straight, int(n) - 4) << "a " << n << "-gon with only " << straight << " straight corners";
    }
  }
  int irregular = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (!is_pole(v) && !r.straight_vertices[v] && valence[v] != 4) ++irregular;
  EXPECT_EQ(irregular, 0);
}

TEST(Remesh, TorusWithTwoLoops) {
  const auto s = shapes::torus(80, 30);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexConstraints c = torus_loops();
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_EQ(r.critical.minima + r.critical.maxima + r.critical.saddles, 0u);
  EXPECT_EQ(r.extraction.fans, 0u);
  EXPECT_EQ(r.check.faces_by_size.size() > 3 ? r.check.faces_by_size[3] : 0u, 0u) << "no triangles";
  EXPECT_EQ(r.check.euler_characteristic(), 0);
}

TEST(Remesh, GenusTwoIsClosedAndManifold) {
  auto s = shapes::slab_with_holes(2, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  for (double h : {0.08, 0.05}) {
    RemeshOptions o;
    o.spacing = h * pm.mesh.bbox_diagonal();
    const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), -2);
    EXPECT_TRUE(r.check.closed());
  }
}

TEST(Remesh, OpenCylinderKeepsItsBoundaryLoops) {
  const auto s = shapes::cylinder(40, 30, 1.0, 3.0);
  const PreparedMesh pm = prepare_mesh(s.poly());
  VertexConstraints c;
  for (Index j = 0; j < 40; ++j) {
    c.vertices.push_back(j);
    c.values.push_back(0.0);
    c.vertices.push_back(30 * 40 + j);
    c.values.push_back(1.0);
  }
  RemeshOptions o;
  o.target_vertices = 500;
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_EQ(r.check.boundary_loops, 2u);
  // Diameter constraints on the same cylinder: extrema on the boundary.
  const RemeshResult d = remesh(pm, diameter_constraints(pm.mesh), o);
  expect_valid(pm, d);
}

TEST(Remesh, TwoLoopsOnATorusGiveNoSingularVertex) {
  const auto s = shapes::torus(80, 30);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexConstraints c = torus_loops();
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult r = remesh(pm, c, o);
  const std::vector<int> val = vertex_valences(r.mesh);
  int singular = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (!r.straight_vertices[v] && val[v] != 4) ++singular;
  EXPECT_EQ(singular, 0);
  EXPECT_EQ(r.extraction.fans, 0u);
  EXPECT_EQ(r.check.euler_characteristic(), 0);
}

TEST(Remesh, MeanValueWeightsAvoidTheExtremaCotanCreates) {
  // A sphere with strongly perturbed vertices: many obtuse triangles, so
  // cotan weights go negative and make extrema at unconstrained vertices.
  // A sheared, squashed grid: every triangle has an angle far above 90 degrees.
  auto s = shapes::grid(30, 30, 1.0, 1.0, false);
  for (std::size_t v = 0; v < s.positions.size(); ++v) {
    const std::size_t row = v / 31;
    s.positions[v].x() += 0.45 / 30 * double(row % 2) + 0.3 * s.positions[v].y();
    s.positions[v].y() *= 0.15;
    s.positions[v].z() = 0.05 * std::sin(7 * s.positions[v].x());
  }
  const TriMesh m = s.mesh();
  const VertexConstraints c = points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}});
  HarmonicOptions cot;
  const CriticalPoints a = classify_critical_points(m, solve_harmonic(m, c, cot));
  HarmonicOptions mv;
  mv.weights = LaplacianWeights::MeanValue;
  const CriticalPoints b = classify_critical_points(m, solve_harmonic(m, c, mv));
  EXPECT_GT(a.total.minima + a.total.maxima + a.total.boundary_minima + a.total.boundary_maxima, 2u)
      << "the test mesh should make cotan create extrema";
  EXPECT_EQ(b.total.minima + b.total.boundary_minima, 1u);
  EXPECT_EQ(b.total.maxima + b.total.boundary_maxima, 1u);
  // And the whole pipeline runs with mean-value weights.
  RemeshOptions o;
  o.weights = LaplacianWeights::MeanValue;
  o.target_vertices = 400;
  const PreparedMesh pm = prepare_mesh(s.poly());
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_TRUE(r.weights_used == LaplacianWeights::MeanValue);
}
