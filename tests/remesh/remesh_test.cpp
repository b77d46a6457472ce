#include "hquad/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hquad/errors.h"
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

namespace {

// A sheared, squashed grid: every triangle has an angle far above 90 degrees,
// so cotan weights go negative and make extrema at unconstrained vertices.
shapes::Shape obtuse_grid() {
  auto s = shapes::grid(30, 30, 1.0, 1.0, false);
  for (std::size_t v = 0; v < s.positions.size(); ++v) {
    const std::size_t row = v / 31;
    s.positions[v].x() += 0.45 / 30 * double(row % 2) + 0.3 * s.positions[v].y();
    s.positions[v].y() *= 0.15;
    s.positions[v].z() = 0.05 * std::sin(7 * s.positions[v].x());
  }
  return s;
}

Index extrema(const CriticalCounts& c) { return c.minima + c.maxima + c.boundary_minima + c.boundary_maxima; }

double max_difference(const VertexData<double>& a, const VertexData<double>& b) {
  double d = 0;
  for (std::size_t v = 0; v < a.size(); ++v) d = std::max(d, std::abs(a[v] - b[v]));
  return d;
}

}  // namespace

TEST(Remesh, MeanValueWeightsAvoidTheExtremaCotanCreates) {
  const shapes::Shape s = obtuse_grid();
  const TriMesh m = s.mesh();
  const VertexConstraints c = points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}});
  HarmonicOptions cot;
  const VertexData<double> u_cot = solve_harmonic(m, c, cot);
  const CriticalPoints a = classify_critical_points(m, u_cot);
  HarmonicOptions mv;
  mv.weights = LaplacianWeights::MeanValue;
  const VertexData<double> u_mv = solve_harmonic(m, c, mv);
  const CriticalPoints b = classify_critical_points(m, u_mv);
  EXPECT_GT(extrema(a.total), 2u) << "the test mesh should make cotan create extrema";
  EXPECT_EQ(b.total.minima + b.total.boundary_minima, 1u);
  EXPECT_EQ(b.total.maxima + b.total.boundary_maxima, 1u);
  ASSERT_GT(max_difference(u_cot, u_mv), 1e-3) << "the two weights should give visibly different fields";
  // The whole pipeline with mean-value weights: its field is the mean-value
  // one (not the cotan one), and so has only the two constrained extrema.
  RemeshOptions o;
  o.weights = LaplacianWeights::MeanValue;
  o.target_vertices = 400;
  const PreparedMesh pm = prepare_mesh(s.poly());
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_LT(max_difference(r.u, u_mv), 1e-9);
  EXPECT_EQ(extrema(r.critical), 2u);
  EXPECT_EQ(r.spurious_extrema, 0u) << "no cotan field was solved";
}

// With the default (cotan) weights the same mesh gives extrema at
// unconstrained vertices; remesh() sees them and solves again with
// mean-value weights (README: "remesh solves again with mean-value weights").
TEST(Remesh, CotanFallsBackToMeanValueWhereItMakesExtrema) {
  const shapes::Shape s = obtuse_grid();
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexConstraints c = points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}});
  HarmonicOptions mv;
  mv.weights = LaplacianWeights::MeanValue;
  const VertexData<double> u_mv = solve_harmonic(pm.mesh, c, mv);
  RemeshOptions o;
  o.target_vertices = 400;
  ASSERT_EQ(o.weights, LaplacianWeights::Cotan);
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_GT(r.spurious_extrema, 0u);
  EXPECT_EQ(r.weights_used, LaplacianWeights::MeanValue);
  EXPECT_LT(max_difference(r.u, u_mv), 1e-9) << "the field kept is the mean-value one";
  EXPECT_EQ(extrema(r.critical), 2u);
  // Control: without the fallback the cotan field and its extra extrema stay.
  RemeshOptions keep = o;
  keep.mean_value_fallback = false;
  const RemeshResult k = remesh(pm, c, keep);
  EXPECT_EQ(k.weights_used, LaplacianWeights::Cotan);
  EXPECT_GT(extrema(k.critical), 2u);
  // And on a well-shaped mesh cotan stays.
  const auto sphere = shapes::uv_sphere(30, 40);
  const PreparedMesh ps = prepare_mesh(sphere.poly());
  const RemeshResult g = remesh(ps, points({{0, 0.0}, {Index(sphere.positions.size() - 1), 1.0}}), o);
  EXPECT_EQ(g.spurious_extrema, 0u);
  EXPECT_EQ(g.weights_used, LaplacianWeights::Cotan);
}

// Constraint vertex indices are the input file's; preparation welds
// duplicates and drops unreferenced vertices, so its indices differ. A
// constraint must land on the vertex at the file vertex's position.
TEST(Remesh, ConstraintIndicesAreMappedThroughPreparation) {
  const shapes::Shape s = shapes::uv_sphere(24, 32);
  // The file: three unreferenced vertices first, then every triangle with its
  // own three copies of its corners (a soup, as STL files are).
  PolyMesh file;
  file.positions = {Vec3(9, 9, 9), Vec3(-9, 9, 9), Vec3(9, -9, 9)};
  for (const Triangle& t : s.triangles) {
    const Index base = Index(file.positions.size());
    for (Index k : t) file.positions.push_back(s.positions[k]);
    file.add_face({base, base + 1, base + 2});
  }
  const PreparedMesh pm = prepare_mesh(file);
  ASSERT_EQ(pm.mesh.num_vertices(), s.positions.size());
  EXPECT_EQ(pm.repairs.unreferenced, 3u);
  // The south pole (z = -1) and a vertex on the equator, by file index: the
  // last copy of each in the file, far from its mesh index.
  auto last_copy = [&](Index shape_vertex) {
    std::size_t k = file.positions.size();
    while (file.positions[--k] != s.positions[shape_vertex]) {
    }
    return k;
  };
  const std::size_t south = last_copy(0), equator = last_copy(12 * 32 + 5);
  ConstraintSpec spec;
  spec.points.push_back({south, std::nullopt, {ConstraintValue::Kind::Number, 0.25}});
  spec.points.push_back({equator, std::nullopt, {ConstraintValue::Kind::Number, 0.75}});
  const VertexConstraints c = resolve_constraints(spec, pm);
  ASSERT_EQ(c.vertices.size(), 2u);
  const double tol = 1e-12 * pm.mesh.bbox_diagonal();
  EXPECT_LT((pm.mesh.position(c.vertices[0]) + pm.mesh.origin() - file.positions[south]).norm(), tol);
  EXPECT_LT((pm.mesh.position(c.vertices[1]) + pm.mesh.origin() - file.positions[equator]).norm(), tol);
  RemeshOptions o;
  o.target_vertices = 400;
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  // The field holds the values at the file vertices' positions, and its
  // extremes are there.
  auto u_at = [&](std::size_t file_vertex) {
    for (Index v = 0; v < pm.mesh.num_vertices(); ++v)
      if ((pm.mesh.position(v) + pm.mesh.origin() - file.positions[file_vertex]).norm() < tol) return r.u[v];
    ADD_FAILURE() << "no mesh vertex at file vertex " << file_vertex;
    return -1.0;
  };
  EXPECT_EQ(u_at(south), 0.25);
  EXPECT_EQ(u_at(equator), 0.75);
  EXPECT_GE(*std::min_element(r.u.begin(), r.u.end()), 0.25 - 1e-12);
  EXPECT_LE(*std::max_element(r.u.begin(), r.u.end()), 0.75 + 1e-12);
}

TEST(Remesh, GivenCurvatureGivesTheSameOutputAndMustBeOfTheMesh) {
  // The API estimates the curvature beside the field solve and hands it on
  // (RemeshOptions::curvature): the output must be the one remesh makes
  // when it estimates the curvature itself, and a curvature of another mesh
  // is refused rather than read out of bounds.
  const auto s = shapes::torus(80, 30);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexData<double> u = solve_harmonic(pm.mesh, torus_loops());
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult own = remesh_with_field(pm, u, o);
  o.curvature = std::make_shared<const CurvatureField>(estimate_curvature(pm.mesh));
  const RemeshResult given = remesh_with_field(pm, u, o);
  EXPECT_EQ(given.mesh.positions, own.mesh.positions);
  EXPECT_EQ(given.mesh.face_start, own.mesh.face_start);
  EXPECT_EQ(given.mesh.face_vertices, own.mesh.face_vertices);
  o.curvature = std::make_shared<const CurvatureField>(estimate_curvature(prepare_mesh(shapes::torus(40, 20).poly()).mesh));
  EXPECT_THROW(remesh_with_field(pm, u, o), InternalError);
}

TEST(Remesh, GivenInputGridGivesTheSameOutputAndOneOfAnotherMeshIsNotUsed) {
  // The API builds the face repair's grid of input triangles beside the
  // field solve (RemeshOptions::input_grid): the output must be the one
  // remesh makes with its own grid, and a grid of another mesh (here a
  // torus with as many triangles, numbered the other way round) is left
  // aside, not queried.
  const auto s = shapes::torus(80, 30);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexData<double> u = solve_harmonic(pm.mesh, torus_loops());
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult own = remesh_with_field(pm, u, o);
  o.input_grid = make_input_triangle_grid(pm.mesh);
  const RemeshResult given = remesh_with_field(pm, u, o);
  EXPECT_EQ(given.mesh.positions, own.mesh.positions);
  EXPECT_EQ(given.mesh.face_start, own.mesh.face_start);
  EXPECT_EQ(given.mesh.face_vertices, own.mesh.face_vertices);
  const PreparedMesh other_mesh = prepare_mesh(shapes::torus(30, 80).poly());
  ASSERT_EQ(other_mesh.mesh.num_faces(), pm.mesh.num_faces());
  o.input_grid = make_input_triangle_grid(other_mesh.mesh);
  const RemeshResult other = remesh_with_field(pm, u, o);
  EXPECT_EQ(other.mesh.positions, own.mesh.positions);
  EXPECT_EQ(other.mesh.face_start, own.mesh.face_start);
  EXPECT_EQ(other.mesh.face_vertices, own.mesh.face_vertices);
}
