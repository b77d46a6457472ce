#include "hquad/field/sparse_solver.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <dlfcn.h>
#include <tbb/global_control.h>

#include <vector>

#include "hquad/errors.h"
#include "hquad/field/laplacian.h"
#include "hquad/field/serial_blas.h"
#include "shapes.h"

using namespace hquad;

namespace {

// A shifted Laplacian L + c I: SPD, well conditioned enough for tight checks.
Eigen::SparseMatrix<double> shifted_laplacian(const TriMesh& m, LaplacianWeights w, double shift) {
  LaplacianOptions o;
  o.weights = w;
  Eigen::SparseMatrix<double> L = laplacian(m, o);
  Eigen::SparseMatrix<double> I(L.rows(), L.cols());
  I.setIdentity();
  Eigen::SparseMatrix<double> A = L + shift * I;
  A.makeCompressed();
  return A;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const SolverError& e) {
    return e.what();
  }
  return "(no SolverError)";
}

}  // namespace

TEST(SparseSolver, EveryMethodSolvesAndCounts) {
  const TriMesh m = shapes::torus(60, 30).mesh();  // 1800 unknowns: two multigrid levels
  struct Case {
    SparseSolverMethod method;
    LaplacianWeights weights;
  };
  for (const Case& c : {Case{SparseSolverMethod::Cholesky, LaplacianWeights::Cotan},
                        Case{SparseSolverMethod::LU, LaplacianWeights::MeanValue},
                        Case{SparseSolverMethod::AmgCg, LaplacianWeights::Cotan},
                        Case{SparseSolverMethod::AmgBicgstab, LaplacianWeights::MeanValue}}) {
    const Eigen::SparseMatrix<double> A = shifted_laplacian(m, c.weights, 1e-3);
    SparseSolverOptions o;
    o.method = c.method;
    SparseSolver s(o);
    s.compute(A);
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
    const Eigen::MatrixXd X = s.solve(B);
    EXPECT_LT((A * X - B).norm(), 1e-10 * B.norm());
    const Eigen::VectorXd x = s.solve(Eigen::VectorXd(B.col(1)));
    EXPECT_LT((x - X.col(1)).norm(), 1e-10 * x.norm());
    EXPECT_EQ(s.num_analyses(), 1);
    EXPECT_EQ(s.num_factorizations(), 1);
    EXPECT_EQ(s.num_solves(), 4);
    if (c.method == SparseSolverMethod::AmgCg || c.method == SparseSolverMethod::AmgBicgstab) {
      EXPECT_GE(s.multigrid_levels(), 2);
      EXPECT_GT(s.last_stats().iterations, 0);
      EXPECT_LE(s.last_stats().relative_residual, 1e-12);
    }
    if (c.method == SparseSolverMethod::Cholesky) {
      EXPECT_GT(s.factor_nonzeros(), 0.0);
    }
    // New values, same pattern: factorize() only.
    const Eigen::SparseMatrix<double> A2 = shifted_laplacian(m, c.weights, 2e-3);
    s.factorize(A2);
    EXPECT_EQ(s.num_analyses(), 1);
    EXPECT_EQ(s.num_factorizations(), 2);
    const Eigen::VectorXd y = s.solve(Eigen::VectorXd(B.col(0)));
    EXPECT_LT((A2 * y - B.col(0)).norm(), 1e-10 * B.col(0).norm());
  }
}

TEST(SparseSolver, MovedMatrixIsTakenOverByTheMultigrid) {
  const TriMesh m = shapes::grid(40, 40).mesh();
  Eigen::SparseMatrix<double> A = shifted_laplacian(m, LaplacianWeights::Cotan, 1e-2);
  const Eigen::SparseMatrix<double> copy = A;
  SparseSolverOptions o;
  o.method = SparseSolverMethod::AmgCg;
  SparseSolver s(o);
  s.analyze(A);
  s.factorize(std::move(A));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(copy.rows());
  EXPECT_LT((copy * s.solve(b) - b).norm(), 1e-11 * b.norm());
}

TEST(SparseSolver, FailuresThrowNamingTheProblem) {
  const TriMesh m = shapes::grid(8, 8).mesh();
  {
    // Indefinite: L - 0.5 I (L alone is singular, but rounding can leave its
    // last pivot a tiny positive number).
    Eigen::SparseMatrix<double> I(m.num_vertices(), m.num_vertices());
    I.setIdentity();
    Eigen::SparseMatrix<double> L = laplacian(m) - 0.5 * I;
    L.makeCompressed();
    SparseSolver s;
    const std::string msg = message_of([&] { s.compute(L); });
    EXPECT_NE(msg.find("CHOLMOD"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not positive definite"), std::string::npos) << msg;
    EXPECT_THROW(s.solve(Eigen::VectorXd(Eigen::VectorXd::Ones(L.rows()))), SolverError);
  }
  {
    Eigen::SparseMatrix<double> Z(3, 3);
    Z.insert(0, 0) = 1.0;
    Z.insert(1, 1) = 1.0;
    Z.insert(2, 0) = 1.0;  // row 2 duplicates row 0's pattern, column 2 is empty: singular
    Z.makeCompressed();
    SparseSolverOptions o;
    o.method = SparseSolverMethod::LU;
    SparseSolver s(o);
    const std::string msg = message_of([&] { s.compute(Z); });
    EXPECT_NE(msg.find("UMFPACK"), std::string::npos) << msg;
  }
  {
    const Eigen::SparseMatrix<double> A = shifted_laplacian(shapes::grid(60, 60).mesh(), LaplacianWeights::Cotan, 1e-6);
    SparseSolverOptions o;
    o.method = SparseSolverMethod::AmgCg;
    o.max_iterations = 2;
    SparseSolver s(o);
    s.compute(A);
    const std::string msg = message_of([&] { s.solve(Eigen::VectorXd(Eigen::VectorXd::Ones(A.rows()))); });
    EXPECT_NE(msg.find("did not converge"), std::string::npos) << msg;
    EXPECT_THROW(s.solve(Eigen::VectorXd(Eigen::VectorXd::Ones(3))), SolverError);
  }
  {
    Eigen::SparseMatrix<double> N(2, 2);
    N.insert(0, 0) = -1.0;
    N.insert(1, 1) = 1.0;
    N.makeCompressed();
    SparseSolverOptions o;
    o.method = SparseSolverMethod::AmgCg;
    SparseSolver s(o);
    EXPECT_THROW(s.compute(N), SolverError);  // non-positive diagonal
  }
  SparseSolverOptions bad;
  bad.tolerance = 2.0;
  EXPECT_THROW(SparseSolver{bad}, OptionError);
  bad = {};
  bad.max_iterations = 0;
  EXPECT_THROW(SparseSolver{bad}, OptionError);
}

// solve_until asks its question once: declined, the solve is solve()'s bit
// for bit; accepted, it returns the iterate at the early tolerance.
TEST(SparseSolver, EarlyStopIsAskedOnceAndChangesNothingWhenDeclined) {
  const TriMesh m = shapes::grid(60, 60).mesh();
  const Eigen::SparseMatrix<double> A = shifted_laplacian(m, LaplacianWeights::Cotan, 1e-3);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 1.0);
  SparseSolverOptions o;
  o.method = SparseSolverMethod::AmgCg;
  SparseSolver s(o);
  s.compute(A);
  const Eigen::VectorXd full = s.solve(b);
  const int full_iterations = s.last_stats().iterations;
  int asked = 0;
  EarlyStop no;
  no.tolerance = 1e-3;
  no.accept = [&](const double*) {
    ++asked;
    return false;
  };
  EXPECT_EQ(s.solve_until(b, no), full);
  EXPECT_EQ(asked, 1);
  EXPECT_FALSE(s.last_stats().stopped_early);
  EXPECT_EQ(s.last_stats().iterations, full_iterations);
  EarlyStop yes;
  yes.tolerance = 1e-3;
  yes.accept = [](const double*) { return true; };
  const Eigen::VectorXd early = s.solve_until(b, yes);
  EXPECT_TRUE(s.last_stats().stopped_early);
  EXPECT_LT(s.last_stats().iterations, full_iterations);
  EXPECT_LE((A * early - b).norm(), 1.01e-3 * b.norm());
  EXPECT_GT((A * early - b).norm(), 1e-11 * b.norm());
}

TEST(SparseSolver, ResultsDoNotDependOnTheThreadCount) {
  // Fixed-chunk reductions: the multigrid solve is bit-identical for any
  // thread count. 35,200 rows: five reduction chunks of 8192 and eighteen row
  // grains of 2048 (sparse_solver.cpp), so the work really splits.
  const TriMesh m = shapes::perturbed(shapes::torus(320, 110), 0.1, 3).mesh();
  const Eigen::SparseMatrix<double> A = shifted_laplacian(m, LaplacianWeights::Cotan, 1e-4);
  ASSERT_GE(A.rows(), 4 * 8192);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 1.0);
  for (SparseSolverMethod method : {SparseSolverMethod::AmgCg, SparseSolverMethod::AmgBicgstab}) {
    SparseSolverOptions o;
    o.method = method;
    std::vector<Eigen::VectorXd> x;
    for (int threads : {1, 2, 4}) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      SparseSolver s(o);
      s.compute(A);
      x.push_back(s.solve(b));
      EXPECT_GE(s.multigrid_levels(), 3);
    }
    EXPECT_EQ(x[0], x[1]) << "1 against 2 threads";
    EXPECT_EQ(x[0], x[2]) << "1 against 4 threads";
  }
}

namespace {

// The BLAS thread count as a user (or the CPU count) sets it, through
// OpenBLAS's own call; null where another BLAS is loaded.
using SetThreads = void (*)(int);
SetThreads openblas_setter() {
  return reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

}  // namespace

TEST(SparseSolver, DirectSolvesDoNotDependOnTheBlasThreadCount) {
  // CHOLMOD's supernodes and UMFPACK's fronts go to the BLAS, which splits a
  // product by its own thread count (from the CPUs, not from TBB): the sum
  // order, and so the last bits, followed the CPU count. 5,312 rows: fronts
  // large enough for OpenBLAS to thread.
  const SetThreads set = openblas_setter();
  if (!set) GTEST_SKIP() << "the loaded BLAS is not OpenBLAS; nothing to vary";
  const TriMesh m = shapes::uv_sphere(60, 90).mesh();
  struct Case {
    SparseSolverMethod method;
    LaplacianWeights weights;
  };
  for (const Case& c : {Case{SparseSolverMethod::Cholesky, LaplacianWeights::Cotan},
                        Case{SparseSolverMethod::LU, LaplacianWeights::MeanValue}}) {
    const Eigen::SparseMatrix<double> A = shifted_laplacian(m, c.weights, 1e-6);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
    std::vector<Eigen::MatrixXd> X;
    for (int threads : {1, 4, 2}) {
      set(threads);
      SparseSolverOptions o;
      o.method = c.method;
      SparseSolver s(o);
      s.compute(A);
      X.push_back(s.solve(B));
      EXPECT_EQ(blas_thread_count(), threads) << "the BLAS thread count is restored after the solver";
    }
    EXPECT_TRUE(X[0] == X[1]) << "1 against 4 BLAS threads";
    EXPECT_TRUE(X[0] == X[2]) << "1 against 2 BLAS threads";
  }
}

TEST(SparseSolver, SerialBlasNestsAndRestores) {
  const SetThreads set = openblas_setter();
  if (!set) GTEST_SKIP() << "the loaded BLAS is not OpenBLAS";
  set(3);
  {
    const SerialBlas outer;
    EXPECT_EQ(blas_thread_count(), 1);
    {
      const SerialBlas inner;
      EXPECT_EQ(blas_thread_count(), 1);
    }
    EXPECT_EQ(blas_thread_count(), 1) << "the outer guard still holds";
  }
  EXPECT_EQ(blas_thread_count(), 3);
  set(2);
}
