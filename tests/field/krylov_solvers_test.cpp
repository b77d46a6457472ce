// The conjugate gradients of krylov_solvers.cpp make q = A p and p'q in one
// pass; the field's bits (and so every output) depend on that pass summing
// exactly as dot() does. Checked against the loop written out with the
// separate steps (spmv, then dot), on the same preconditioner.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hquad/field/laplacian.h"
#include "hquad/field/sparse_solver_internal.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::sparse_solver_internal;

namespace {

// The loop as it was before the fusion (no restarts needed here: the test
// asks that both converge without one).
std::vector<double> reference_pcg(const Multigrid& M, const std::vector<double>& b, double tol, int* iterations) {
  const Csr& A = M.matrix();
  const Index n = Index(b.size());
  std::vector<double> x(n, 0.0), r(n), z(n), p(n), q(n);
  const double bnorm = std::sqrt(dot(b.data(), b.data(), n));
  parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(A, i, x.data()); });
  M.apply(r.data(), z.data());
  p = z;
  double rz = dot(r.data(), z.data(), n);
  *iterations = 0;
  while (*iterations < 500) {
    spmv(A, p.data(), q.data());
    const double pq = dot(p.data(), q.data(), n);
    const double alpha = rz / pq;
    const double rr = parallel_sum(n, [&](Index i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      return r[i] * r[i];
    });
    ++*iterations;
    if (std::sqrt(rr) / bnorm <= tol) break;
    M.apply(r.data(), z.data());
    const double rz_new = dot(r.data(), z.data(), n);
    const double beta = rz_new / rz;
    rz = rz_new;
    parallel_rows(n, [&](Index i) { p[i] = z[i] + beta * p[i]; });
  }
  return x;
}

}  // namespace

TEST(KrylovSolvers, ConjugateGradientsHaveTheBitsOfSeparateSteps) {
  // A shifted cotan Laplacian of 20,000 rows (several multigrid levels, and
  // more rows than one reduction chunk of 8192, so the chunked sum matters).
  const TriMesh m = shapes::torus(200, 100).mesh();
  Eigen::SparseMatrix<double> L = laplacian(m);
  Eigen::SparseMatrix<double> I(L.rows(), L.cols());
  I.setIdentity();
  Eigen::SparseMatrix<double> A = L + 1e-3 * I;
  A.makeCompressed();
  const Index n = Index(A.rows());
  ASSERT_GT(n, 2 * 8192);
  Multigrid M;
  M.setup(A, /*symmetric=*/true);
  ASSERT_GT(M.levels(), 1);
  std::vector<double> b(n);
  for (Index i = 0; i < n; ++i) b[i] = std::sin(0.37 * double(i)) + 0.25 * std::cos(0.011 * double(i));
  const double tol = 1e-9;
  int want_iterations = 0;
  const std::vector<double> want = reference_pcg(M, b, tol, &want_iterations);
  std::vector<double> x(n, 0.0);
  const SolveStats st = pcg(M, b.data(), x.data(), n, tol, 500);
  ASSERT_GT(want_iterations, 3);
  EXPECT_EQ(st.iterations, want_iterations);
  std::size_t differ = 0;
  for (Index i = 0; i < n; ++i) differ += x[i] != want[i];
  EXPECT_EQ(differ, 0u) << "of " << n << " unknowns";
}
