#include "hquad/field/laplacian.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hquad/errors.h"
#include "shapes.h"

using namespace hquad;

namespace {

// perturbed() moves vertices in z too; planar tests flatten the result.
shapes::Shape flat(shapes::Shape s) {
  for (Vec3& p : s.positions) p.z() = 0.0;
  return s;
}

Eigen::VectorXd coordinate(const TriMesh& m, int axis) {
  Eigen::VectorXd x(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) x[v] = m.position(v)[axis];
  return x;
}

std::vector<shapes::Shape> family() {
  return {shapes::grid(6, 5), shapes::icosphere(2), shapes::cylinder(12, 5), shapes::torus(16, 8),
          shapes::slab_with_holes(2, 2), shapes::perturbed(shapes::grid(8, 8), 0.3, 7)};
}

}  // namespace

TEST(Laplacian, RowsSumToZeroAndConstantsAreInTheKernel) {
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue})
    for (const shapes::Shape& s : family()) {
      const TriMesh m = s.mesh();
      LaplacianOptions o;
      o.weights = w;
      const Eigen::SparseMatrix<double> L = laplacian(m, o);
      ASSERT_EQ(L.rows(), Eigen::Index(m.num_vertices()));
      const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.num_vertices());
      EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-12 * L.diagonal().maxCoeff());
    }
}

TEST(Laplacian, CotanIsSymmetricPositiveSemidefiniteEnergy) {
  for (const shapes::Shape& s : family()) {
    const TriMesh m = s.mesh();
    const Eigen::SparseMatrix<double> L = laplacian(m);
    const Eigen::SparseMatrix<double> Lt = L.transpose();
    EXPECT_LT((L - Lt).norm(), 1e-13 * L.norm());
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::VectorXd x = coordinate(m, axis);
      EXPECT_GE(x.dot(L * x), -1e-12);
    }
  }
  // u^T L u is the Dirichlet energy: for u = x on a planar domain, its area.
  const TriMesh g = flat(shapes::perturbed(shapes::grid(10, 7, 2.0, 1.5), 0.2, 3)).mesh();
  double area = 0.0;
  for (Index f = 0; f < g.num_faces(); ++f) area += g.face_area(f);
  const Eigen::VectorXd x = coordinate(g, 0);
  EXPECT_NEAR(x.dot(laplacian(g) * x), area, 1e-12);
}

TEST(Laplacian, LinearPrecisionOnPlanarMeshes) {
  // Both weight kinds reproduce linear functions at interior vertices of a
  // planar mesh, however irregular.
  const TriMesh m = flat(shapes::perturbed(shapes::grid(9, 9), 0.35, 11)).mesh();
  Eigen::VectorXd u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = 2.0 * m.position(v).x() - 0.5 * m.position(v).y() + 1.0;
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    LaplacianOptions o;
    o.weights = w;
    const Eigen::VectorXd Lu = laplacian(m, o) * u;
    for (Index v = 0; v < m.num_vertices(); ++v)
      if (!m.is_boundary_vertex(v)) {
        EXPECT_NEAR(Lu[v], 0.0, 1e-11) << "vertex " << v;
      }
  }
}

TEST(Laplacian, MeanValueWeightsArePositiveEvenWithObtuseTriangles) {
  const TriMesh m = flat(shapes::perturbed(shapes::grid(10, 10), 0.45, 5)).mesh();
  LaplacianOptions o;
  o.weights = LaplacianWeights::MeanValue;
  const Eigen::SparseMatrix<double> L = laplacian(m, o);
  for (int j = 0; j < L.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
      if (it.row() != it.col()) {
        EXPECT_LT(it.value(), 0.0);
      }
  // ... while some cotan weight is negative there.
  const Eigen::SparseMatrix<double> C = laplacian(m);
  bool negative_weight = false;
  for (int j = 0; j < C.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, j); it; ++it)
      if (it.row() != it.col() && it.value() > 0.0) negative_weight = true;
  EXPECT_TRUE(negative_weight);
}

TEST(Laplacian, KnownCotanWeightsOfAUnitSquare) {
  // Two right isosceles triangles: the diagonal is opposite two right angles
  // (weight 0), every side is opposite one 45 degree angle (weight 1/2).
  const TriMesh m = TriMesh::build({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
  const Eigen::MatrixXd L = Eigen::MatrixXd(laplacian(m));
  EXPECT_NEAR(L(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(L(0, 1), -0.5, 1e-15);
  EXPECT_NEAR(L(1, 2), -0.5, 1e-15);
  EXPECT_NEAR(L(0, 0), 1.0, 1e-15);
  // Mean-value at corner 1 (one right angle beside each of its edges): tan(90/2) / 1.
  LaplacianOptions o;
  o.weights = LaplacianWeights::MeanValue;
  const Eigen::MatrixXd M = Eigen::MatrixXd(laplacian(m, o));
  EXPECT_NEAR(M(1, 0), -1.0, 1e-15);
  EXPECT_NEAR(M(1, 1), 2.0, 1e-15);
  // At corner 0 the diagonal splits the right angle: w(0->2) = 2 tan(45/2) / sqrt 2.
  EXPECT_NEAR(M(0, 2), -2 * std::tan(M_PI / 8) / std::sqrt(2.0), 1e-15);
}

TEST(Laplacian, DegenerateFacesStayFiniteAndCoupled) {
  // Vertex 4 lies exactly on edge (0, 1): faces (0, 4, 3)... plus a zero-area
  // sliver (0, 1, 4)-like triangle (4 between 0 and 1 on the boundary).
  const TriMesh m = TriMesh::build({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 0, 0}},
                                   {{0, 4, 3}, {4, 2, 3}, {4, 1, 2}, {0, 5, 4}});
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    LaplacianOptions o;
    o.weights = w;
    const Eigen::SparseMatrix<double> L = laplacian(m, o);
    for (int j = 0; j < L.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) EXPECT_TRUE(std::isfinite(it.value()));
    EXPECT_GT(L.coeff(5, 5), 0.0);  // vertex 5 has only the degenerate face
  }
}

TEST(Laplacian, UnreferencedVerticesHaveEmptyRows) {
  const TriMesh m = TriMesh::build({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}}, {{0, 1, 2}});
  const Eigen::SparseMatrix<double> L = laplacian(m);
  EXPECT_EQ(L.col(3).nonZeros(), 0);
  EXPECT_EQ(L.nonZeros(), 9);
}

TEST(Laplacian, BadOptionsThrow) {
  const TriMesh m = shapes::grid(2, 2).mesh();
  LaplacianOptions o;
  o.degenerate_tolerance = -1.0;
  EXPECT_THROW(laplacian(m, o), OptionError);
  o = {};
  o.degenerate_weight = NAN;
  EXPECT_THROW(laplacian(m, o), OptionError);
}

TEST(Laplacian, BlocksMatchTheFullMatrix) {
  const TriMesh m = shapes::perturbed(shapes::torus(12, 8), 0.2, 4).mesh();
  const Index nv = m.num_vertices();
  VertexData<Index> free_index(nv, kInvalid), fixed_index(nv, kInvalid);
  std::vector<Index> free_v, fixed_v;
  for (Index v = 0; v < nv; ++v) {
    if (v % 7 == 3) {  // leave some vertices out of both sets
      continue;
    } else if (v % 5 == 0) {
      fixed_index[v] = Index(fixed_v.size());
      fixed_v.push_back(v);
    } else {
      free_index[v] = Index(free_v.size());
      free_v.push_back(v);
    }
  }
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    LaplacianOptions o;
    o.weights = w;
    const Eigen::MatrixXd L = Eigen::MatrixXd(laplacian(m, o));
    const LaplacianBlocks b = laplacian_blocks(m, free_index, fixed_index, o);
    ASSERT_EQ(b.free_free.rows(), Eigen::Index(free_v.size()));
    ASSERT_EQ(b.free_fixed.cols(), Eigen::Index(fixed_v.size()));
    const Eigen::MatrixXd ff = Eigen::MatrixXd(b.free_free), fc = Eigen::MatrixXd(b.free_fixed);
    for (std::size_t i = 0; i < free_v.size(); ++i) {
      for (std::size_t j = 0; j < free_v.size(); ++j) EXPECT_EQ(ff(i, j), L(free_v[i], free_v[j]));
      for (std::size_t j = 0; j < fixed_v.size(); ++j) EXPECT_EQ(fc(i, j), L(free_v[i], fixed_v[j]));
    }
  }
  VertexData<Index> both = free_index;
  both[0] = 0;
  EXPECT_THROW(laplacian_blocks(m, both, fixed_index), InternalError);
}
