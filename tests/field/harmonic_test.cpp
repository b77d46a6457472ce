#include "hquad/field/harmonic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <string>

#include "hquad/errors.h"
#include "hquad/field/critical_points.h"
#include "shapes.h"

using namespace hquad;

namespace {

HarmonicOptions with(LaplacianWeights w, HarmonicSolverKind k = HarmonicSolverKind::Auto) {
  HarmonicOptions o;
  o.weights = w;
  o.solver = k;
  return o;
}

// perturbed() moves vertices in z too; planar tests flatten the result.
shapes::Shape flat(shapes::Shape s) {
  for (Vec3& p : s.positions) p.z() = 0.0;
  return s;
}

// Dirichlet data u = f(position) on every boundary vertex.
template <class F>
VertexConstraints on_boundary(const TriMesh& m, F f) {
  VertexConstraints c;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (m.is_boundary_vertex(v)) {
      c.vertices.push_back(v);
      c.values.push_back(f(m.position(v)));
    }
  return c;
}

// Maximum principle: unconstrained values strictly inside the constraint
// range, and every extremum set of u contains a constrained vertex.
void expect_maximum_principle(const TriMesh& m, const VertexConstraints& c, const VertexData<double>& u) {
  const double lo = *std::min_element(c.values.begin(), c.values.end());
  const double hi = *std::max_element(c.values.begin(), c.values.end());
  std::vector<char> constrained(m.num_vertices(), 0);
  for (Index v : c.vertices) constrained[v] = 1;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (!constrained[v]) {
      EXPECT_GT(u[v], lo) << "vertex " << v;
      EXPECT_LT(u[v], hi) << "vertex " << v;
    }
  const CriticalPoints cp = classify_critical_points(m, u);
  for (const CriticalSet& s : cp.sets) {
    if (s.kind != CriticalKind::Minimum && s.kind != CriticalKind::Maximum) continue;
    bool has_constraint = false;
    for (Index v : s.vertices) has_constraint = has_constraint || constrained[v];
    EXPECT_TRUE(has_constraint) << "unconstrained extremum at vertex " << s.vertices[0];
  }
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConstraintError& e) {
    return e.what();
  }
  return "(no ConstraintError)";
}

}  // namespace

TEST(Harmonic, FlatGridReproducesLinearBoundaryData) {
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    for (const shapes::Shape& s : {shapes::grid(20, 15, 2.0, 1.0), flat(shapes::perturbed(shapes::grid(20, 15), 0.3, 2))}) {
      const TriMesh m = s.mesh();
      const VertexConstraints c = on_boundary(m, [](const Vec3& p) { return p.x(); });
      const VertexData<double> u = solve_harmonic(m, c, with(w));
      for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR(u[v], m.position(v).x(), 1e-9) << "vertex " << v;
    }
  }
}

TEST(Harmonic, IterativeSolverMatchesDirect) {
  const TriMesh m = shapes::perturbed(shapes::grid(60, 50), 0.2, 9).mesh();
  const VertexConstraints c = on_boundary(m, [](const Vec3& p) { return p.x() * p.x() - p.y(); });
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    const VertexData<double> direct = solve_harmonic(m, c, with(w, HarmonicSolverKind::Direct));
    HarmonicSolver it(m, c.vertices, with(w, HarmonicSolverKind::Iterative));
    const VertexData<double> iterative = it.solve(c.values);
    EXPECT_GT(it.linear_solver().last_stats().iterations, 0);
    EXPECT_LT(it.linear_solver().last_stats().iterations, 60);
    for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_NEAR(iterative[v], direct[v], 1e-9);
  }
}

TEST(Harmonic, SphereIncreasesWithLatitude) {
  const int n_lat = 24, n_lon = 32;
  const TriMesh m = shapes::uv_sphere(n_lat, n_lon).mesh();
  const Index top = m.num_vertices() - 1;
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    const VertexData<double> u = solve_harmonic(m, {{0, top}, {0.0, 1.0}}, with(w));
    auto id = [&](int k, int i) { return Index(1 + (k - 1) * n_lon + i); };
    for (int i = 0; i < n_lon; ++i) {
      EXPECT_LT(u[0], u[id(1, i)]);
      for (int k = 1; k + 1 < n_lat; ++k) EXPECT_LT(u[id(k, i)], u[id(k + 1, i)]) << "ring " << k << " lon " << i;
      EXPECT_LT(u[id(n_lat - 1, i)], u[top]);
    }
    const CriticalPoints cp = classify_critical_points(m, u);
    EXPECT_EQ(cp.total.minima, 1u);
    EXPECT_EQ(cp.total.maxima, 1u);
    EXPECT_EQ(cp.total.saddles, 0u);
    EXPECT_EQ(cp.vertex_kind[0], CriticalKind::Minimum);
    EXPECT_EQ(cp.vertex_kind[top], CriticalKind::Maximum);
  }
}

TEST(Harmonic, CylinderWithLoopConstraintsIsLinearAlongTheAxis) {
  const int n_around = 24, n_along = 30;
  const double height = 3.0;
  const TriMesh m = shapes::cylinder(n_around, n_along, 1.0, height).mesh();
  VertexConstraints c;
  for (int i = 0; i < n_around; ++i) {
    c.vertices.push_back(Index(i));
    c.values.push_back(-1.0);
    c.vertices.push_back(Index(n_along * n_around + i));
    c.values.push_back(2.0);
  }
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    const VertexData<double> u = solve_harmonic(m, c, with(w));
    for (Index v = 0; v < m.num_vertices(); ++v)
      EXPECT_NEAR(u[v], -1.0 + 3.0 * m.position(v).z() / height, 1e-6) << "vertex " << v;
  }
}

TEST(Harmonic, MaximumPrincipleOnPerturbedMeshes) {
  // Cotan on Delaunay-like meshes (small perturbations of good meshes).
  {
    const TriMesh m = shapes::perturbed(shapes::icosphere(3), 0.1, 4).mesh();
    const VertexConstraints c{{0, 3, 7, 200}, {0.0, 1.0, 0.3, 0.8}};
    expect_maximum_principle(m, c, solve_harmonic(m, c));
  }
  {
    const TriMesh m = shapes::perturbed(shapes::grid(30, 30), 0.1, 8).mesh();
    const VertexConstraints c = on_boundary(m, [](const Vec3& p) { return std::sin(6 * p.x()) + p.y(); });
    expect_maximum_principle(m, c, solve_harmonic(m, c));
  }
  // Mean-value always, also on badly perturbed meshes with obtuse triangles.
  for (unsigned seed : {1u, 2u, 3u}) {
    const TriMesh m = shapes::perturbed(shapes::grid(25, 25), 0.45, seed).mesh();
    const VertexConstraints c = on_boundary(m, [](const Vec3& p) { return std::cos(5 * p.x()) * p.y(); });
    expect_maximum_principle(m, c, solve_harmonic(m, c, with(LaplacianWeights::MeanValue)));
    const TriMesh s = shapes::perturbed(shapes::icosphere(3), 0.4, seed).mesh();
    const VertexConstraints p{{0, 5, 11, 300}, {0.0, 1.0, 1.0, 0.0}};
    expect_maximum_principle(s, p, solve_harmonic(s, p, with(LaplacianWeights::MeanValue)));
  }
}

TEST(Harmonic, PoissonRightHandSide) {
  // L u = f with u = 0 on the boundary: check the residual of the discrete equation.
  const TriMesh m = shapes::grid(16, 16).mesh();
  VertexConstraints c = on_boundary(m, [](const Vec3&) { return 0.0; });
  HarmonicSolver solver(m, c.vertices);
  VertexData<double> f(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) f[v] = 1.0 + m.position(v).x();
  const VertexData<double> u = solver.solve(c.values, f);
  const Eigen::SparseMatrix<double> L = laplacian(m);
  const Eigen::VectorXd Lu = L * Eigen::Map<const Eigen::VectorXd>(u.data(), u.size());
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (m.is_boundary_vertex(v))
      EXPECT_EQ(u[v], 0.0);
    else
      EXPECT_NEAR(Lu[v], f[v], 1e-12);
  EXPECT_THROW(solver.solve(c.values, VertexData<double>(3, 0.0)), ConstraintError);
}

TEST(Harmonic, SolverReusesItsFactorisation) {
  const TriMesh m = shapes::torus(30, 15).mesh();
  const std::vector<Index> vs = {0, 100, 250};
  const std::vector<double> a = {0.0, 1.0, 0.5}, b = {2.0, -1.0, 0.0};
  for (HarmonicSolverKind k : {HarmonicSolverKind::Direct, HarmonicSolverKind::Iterative}) {
    for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
      HarmonicSolver solver(m, vs, with(w, k));
      EXPECT_EQ(solver.linear_solver().num_factorizations(), 1);
      const VertexData<double> ua = solver.solve(a);
      const VertexData<double> ub = solver.solve(b);
      EXPECT_EQ(solver.linear_solver().num_factorizations(), 1);
      EXPECT_EQ(solver.linear_solver().num_analyses(), 1);
      EXPECT_EQ(solver.linear_solver().num_solves(), 2);
      const VertexData<double> fa = HarmonicSolver(m, vs, with(w, k)).solve(a);
      const VertexData<double> fb = HarmonicSolver(m, vs, with(w, k)).solve(b);
      EXPECT_EQ(ua, fa);  // deterministic: bit-identical
      EXPECT_EQ(ub, fb);
    }
  }
}

TEST(Harmonic, RepeatedConstraintsAndFacelessVertices) {
  shapes::Shape s = shapes::grid(4, 4);
  s.positions.emplace_back(9, 9, 9);  // vertex without faces
  const TriMesh m = s.mesh();
  const Index lonely = m.num_vertices() - 1;
  const VertexData<double> u = solve_harmonic(m, {{0, 24, 0}, {0.0, 1.0, 0.0}});
  EXPECT_EQ(u[lonely], 0.0);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[24], 1.0);
  EXPECT_GT(u[12], 0.0);
  EXPECT_LT(u[12], 1.0);
}

TEST(Harmonic, BadConstraintsThrowNamingTheProblem) {
  // Two components: a grid and a shifted copy.
  shapes::Shape a = shapes::grid(3, 3), b = shapes::grid(3, 3);
  const Index offset = Index(a.positions.size());
  for (Vec3 p : b.positions) a.positions.push_back(p + Vec3(5, 0, 0));
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const TriMesh m = a.mesh();
  ASSERT_EQ(m.num_components(), 2u);

  const std::string none = message_of([&] { solve_harmonic(m, {{0, 15}, {0.0, 1.0}}); });
  EXPECT_NE(none.find("component 1 (16 vertices, e.g. vertex 16)"), std::string::npos) << none;
  EXPECT_NE(none.find("no constraint"), std::string::npos) << none;

  const std::string one = message_of([&] { solve_harmonic(m, {{0, 15, 16, 17}, {0.0, 1.0, 2.0, 2.0}}); });
  EXPECT_NE(one.find("component 1 (16 vertices, e.g. vertex 16)"), std::string::npos) << one;
  EXPECT_NE(one.find("fewer than two distinct"), std::string::npos) << one;

  const std::string range = message_of([&] { solve_harmonic(m, {{0, 15, 16, 99}, {0.0, 1.0, 2.0, 3.0}}); });
  EXPECT_NE(range.find("vertex 99"), std::string::npos) << range;
  EXPECT_NE(range.find("out of range"), std::string::npos) << range;

  const std::string twice = message_of([&] { solve_harmonic(m, {{0, 15, 16, 17, 0}, {0.0, 1.0, 2.0, 3.0, 4.0}}); });
  EXPECT_NE(twice.find("vertex 0 is constrained twice"), std::string::npos) << twice;

  EXPECT_THROW(solve_harmonic(m, {{0, 15, 16, 17}, {0.0, 1.0, NAN, 3.0}}), ConstraintError);
  EXPECT_THROW(solve_harmonic(m, {{0, 15, 16}, {0.0, 1.0}}), ConstraintError);
  EXPECT_THROW(HarmonicSolver(m, {0, 1}), ConstraintError);  // component 1 unconstrained
  HarmonicOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(solve_harmonic(m, {{0, 15, 16, 17}, {0.0, 1.0, 2.0, 3.0}}, bad), OptionError);
}

namespace {

// A raw scan in small: one large sphere plus `pieces` tiny parts (fans of a
// few triangles, needle strips `sliver` wide, and slivers whose apex is
// `sliver` off their base),
// each with its own two constrained vertices; the sphere's poles constrained.
struct ScanLike {
  TriMesh mesh;
  VertexConstraints c;
};

ScanLike scan_like(int pieces, double sliver) {
  shapes::Shape s = shapes::uv_sphere(40, 60);
  const Index sphere_vertices = Index(s.positions.size());
  std::vector<Index> piece_start;
  for (int k = 0; k < pieces; ++k) {
    const Vec3 o(3.0 + 0.01 * k, 0.5 * std::sin(k), 0.5 * std::cos(k));
    const Index b = Index(s.positions.size());
    piece_start.push_back(b);
    if (k % 3 == 2) {  // a needle strip of 2 x 12 vertices, zigzag obtuse triangles
      for (int i = 0; i < 12; ++i) {
        s.positions.push_back(o + Vec3(0.001 * i, 0.0, 0.0));
        s.positions.push_back(o + Vec3(0.001 * i + 0.0007, sliver, 0.0));
      }
      for (Index i = 0; i + 1 < 12; ++i) {
        s.triangles.push_back({b + 2 * i, b + 2 * i + 2, b + 2 * i + 1});
        s.triangles.push_back({b + 2 * i + 1, b + 2 * i + 2, b + 2 * i + 3});
      }
    } else if (k % 2 == 0) {  // a fan of four triangles around a free centre
      s.positions.push_back(o);
      for (int i = 0; i < 4; ++i) {
        const double a = M_PI / 2 * i + 0.1 * k;
        s.positions.push_back(o + 0.003 * Vec3(std::cos(a), std::sin(a), 0.0));
      }
      for (Index i = 0; i < 4; ++i) s.triangles.push_back({b, b + 1 + i, b + 1 + (i + 1) % 4});
    } else {  // two slivers sharing a base, apexes nearly on it
      s.positions.push_back(o);
      s.positions.push_back(o + Vec3(0.004, 0.0, 0.0));
      s.positions.push_back(o + Vec3(0.001, sliver, 0.0));
      s.positions.push_back(o + Vec3(0.003, -sliver, 1e-3 * sliver));
      s.triangles.push_back({b, b + 1, b + 2});
      s.triangles.push_back({b + 1, b, b + 3});
    }
  }
  ScanLike out{s.mesh(), {}};
  // Poles of the sphere, then two corners of every piece.
  Index lo = 0, hi = 0;
  for (Index v = 0; v < sphere_vertices; ++v) {
    if (out.mesh.position(v).z() < out.mesh.position(lo).z()) lo = v;
    if (out.mesh.position(v).z() > out.mesh.position(hi).z()) hi = v;
  }
  out.c = {{lo, hi}, {0.0, 1.0}};
  for (int k = 0; k < pieces; ++k) {
    const Index v = piece_start[k];
    const bool strip = k % 3 == 2;
    out.c.vertices.push_back(v + 1);
    out.c.values.push_back(0.0);
    out.c.vertices.push_back(strip ? v + 22 : v + 2);
    out.c.values.push_back(1.0);
  }
  return out;
}

}  // namespace

TEST(Harmonic, IterativeSolveThatDoesNotConvergeFallsBackByComponent) {
  const ScanLike s = scan_like(120, 1e-7);
  HarmonicOptions o = with(LaplacianWeights::Cotan);
  o.iterative_threshold = 1000;  // the sphere (2300 free vertices) goes to the multigrid, the pieces do not
  const VertexData<double> direct = solve_harmonic(s.mesh, s.c, with(LaplacianWeights::Cotan, HarmonicSolverKind::Direct));
  // Too few iterations for the whole system: that solve stops unconverged.
  o.max_iterations = 3;
  o.direct_fallback = false;
  EXPECT_THROW(HarmonicSolver(s.mesh, s.c.vertices, o).solve(s.c.values), SolverError);
  o.direct_fallback = true;
  HarmonicSolver solver(s.mesh, s.c.vertices, o);
  const VertexData<double> u = solver.solve(s.c.values);
  // The 120 pieces together directly; the sphere iterated alone, then (3
  // iterations are too few for it too) factorised.
  EXPECT_EQ(solver.fallback_direct_components(), 121u);
  for (Index v = 0; v < s.mesh.num_vertices(); ++v) ASSERT_NEAR(u[v], direct[v], 1e-9) << v;
  // The parts are kept: a second solve reuses them.
  const VertexData<double> again = solver.solve(s.c.values);
  for (Index v = 0; v < s.mesh.num_vertices(); ++v) ASSERT_EQ(again[v], u[v]);
  // With enough iterations for the sphere alone, only the pieces go direct.
  HarmonicOptions enough = o;
  enough.max_iterations = 500;
  HarmonicSolver converging(s.mesh, s.c.vertices, enough);
  const VertexData<double> w = converging.solve(s.c.values);
  EXPECT_EQ(converging.fallback_direct_components(), 0u);
  for (Index v = 0; v < s.mesh.num_vertices(); ++v) ASSERT_NEAR(w[v], direct[v], 1e-6) << v;
}
