#include "hquad/field/sparse_solver.h"

#include "hquad/field/sparse_solver_internal.h"

#include <cmath>
#include <memory>
#include <string>

#include "hquad/errors.h"

namespace hquad {

namespace {

// ---------------------------------------------------------------------------
// Checks of the matrix and of the solution
// ---------------------------------------------------------------------------

void check_square(const Eigen::SparseMatrix<double>& A, const char* who) {
  if (A.rows() != A.cols())
    throw SolverError(std::string(who) + ": matrix is " + std::to_string(A.rows()) + " x " +
                      std::to_string(A.cols()) + ", not square");
  if (!A.isCompressed()) throw SolverError(std::string(who) + ": matrix is not compressed");
}

void check_finite(const double* x, Eigen::Index n, const char* who) {
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(x[i]))
      throw SolverError(std::string(who) + ": solution is not finite at row " + std::to_string(i));
}

}  // namespace

using sparse_solver_internal::make_cholmod_backend;
using sparse_solver_internal::make_umfpack_backend;
using sparse_solver_internal::bicgstab;
using sparse_solver_internal::DirectBackend;
using sparse_solver_internal::Multigrid;
using sparse_solver_internal::pcg;


struct SparseSolver::Impl {
  std::unique_ptr<DirectBackend> direct;
  Multigrid multigrid;
  Index n = 0;
  bool analysed = false, factorised = false;
};

SparseSolver::SparseSolver(const SparseSolverOptions& options) : options_(options), impl_(new Impl) {
  if (!(options.tolerance > 0.0 && options.tolerance < 1.0))
    throw OptionError("sparse solver: tolerance must be in (0, 1), got " + std::to_string(options.tolerance));
  if (options.max_iterations <= 0)
    throw OptionError("sparse solver: max_iterations must be positive, got " +
                      std::to_string(options.max_iterations));
  switch (options.method) {
    case SparseSolverMethod::Cholesky: impl_->direct = make_cholmod_backend(options.ordering); break;
    case SparseSolverMethod::LU: impl_->direct = make_umfpack_backend(); break;
    case SparseSolverMethod::AmgCg:
    case SparseSolverMethod::AmgBicgstab: break;
    default: throw OptionError("sparse solver: unknown method");
  }
}

SparseSolver::~SparseSolver() = default;
SparseSolver::SparseSolver(SparseSolver&&) noexcept = default;
SparseSolver& SparseSolver::operator=(SparseSolver&&) noexcept = default;

void SparseSolver::analyze(const Eigen::SparseMatrix<double>& A) {
  check_square(A, "sparse solver");
  if (impl_->direct) impl_->direct->analyze(A);
  impl_->n = Index(A.rows());
  impl_->analysed = true;
  impl_->factorised = false;
  ++analyses_;
}

void SparseSolver::factorize(const Eigen::SparseMatrix<double>& A) { factorize_impl(A, nullptr); }

void SparseSolver::factorize(Eigen::SparseMatrix<double>&& A) { factorize_impl(A, &A); }

void SparseSolver::factorize_impl(const Eigen::SparseMatrix<double>& A, Eigen::SparseMatrix<double>* owned) {
  if (!impl_->analysed) analyze(A);
  check_square(A, "sparse solver");
  if (Index(A.rows()) != impl_->n)
    throw SolverError("sparse solver: factorize() got " + std::to_string(A.rows()) +
                      " rows but the analysed matrix has " + std::to_string(impl_->n));
  impl_->factorised = false;
  if (impl_->direct) {
    impl_->direct->factorize(A);
  } else {
    Eigen::SparseMatrix<double> M;
    if (owned)
      M.swap(*owned);  // no copy: Eigen 3.4's SparseMatrix cannot be moved
    else
      M = A;
    impl_->multigrid.setup(M, options_.method == SparseSolverMethod::AmgCg);
  }
  impl_->factorised = true;
  ++factorizations_;
}

void SparseSolver::compute(const Eigen::SparseMatrix<double>& A) {
  analyze(A);
  factorize(A);
}

Eigen::VectorXd SparseSolver::solve(const Eigen::VectorXd& b, const Eigen::VectorXd* guess) const {
  if (!impl_->factorised) throw SolverError("sparse solver: solve() before a successful factorize()");
  const Index n = impl_->n;
  if (Index(b.size()) != n)
    throw SolverError("sparse solver: right-hand side has " + std::to_string(b.size()) + " rows, the matrix " +
                      std::to_string(n));
  Eigen::VectorXd x;
  stats_ = SolveStats{};
  if (impl_->direct) {
    x = b;
    impl_->direct->solve(x.data(), Eigen::Index(n), 1);
  } else {
    if (guess && Index(guess->size()) != n)
      throw SolverError("sparse solver: initial guess has " + std::to_string(guess->size()) + " rows, expected " +
                        std::to_string(n));
    x = guess ? *guess : Eigen::VectorXd::Zero(Eigen::Index(n));
    stats_ = options_.method == SparseSolverMethod::AmgCg
                 ? pcg(impl_->multigrid, b.data(), x.data(), n, options_.tolerance, options_.max_iterations)
                 : bicgstab(impl_->multigrid, b.data(), x.data(), n, options_.tolerance, options_.max_iterations);
  }
  check_finite(x.data(), x.size(), "sparse solver");
  ++solves_;
  return x;
}

Eigen::VectorXd SparseSolver::solve_until(const Eigen::VectorXd& b, const EarlyStop& early) const {
  if (!impl_->factorised || impl_->direct || options_.method != SparseSolverMethod::AmgCg) return solve(b);
  const Index n = impl_->n;
  if (Index(b.size()) != n)
    throw SolverError("sparse solver: right-hand side has " + std::to_string(b.size()) + " rows, the matrix " +
                      std::to_string(n));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(Eigen::Index(n));
  stats_ = pcg(impl_->multigrid, b.data(), x.data(), n, options_.tolerance, options_.max_iterations, &early);
  check_finite(x.data(), x.size(), "sparse solver");
  ++solves_;
  return x;
}

Eigen::MatrixXd SparseSolver::solve(const Eigen::MatrixXd& B) const {
  if (!impl_->factorised) throw SolverError("sparse solver: solve() before a successful factorize()");
  const Index n = impl_->n;
  if (Index(B.rows()) != n)
    throw SolverError("sparse solver: right-hand side has " + std::to_string(B.rows()) + " rows, the matrix " +
                      std::to_string(n));
  Eigen::MatrixXd X = B;
  if (impl_->direct) {
    stats_ = SolveStats{};
    impl_->direct->solve(X.data(), Eigen::Index(n), X.cols());
    check_finite(X.data(), X.size(), "sparse solver");
    solves_ += int(X.cols());
  } else {
    for (Eigen::Index c = 0; c < X.cols(); ++c) X.col(c) = solve(Eigen::VectorXd(B.col(c)));
  }
  return X;
}

Index SparseSolver::rows() const { return impl_->n; }

double SparseSolver::factor_nonzeros() const { return impl_->direct ? impl_->direct->factor_nonzeros() : 0.0; }

int SparseSolver::multigrid_levels() const {
  return impl_->factorised && !impl_->direct ? impl_->multigrid.levels() : 0;
}

double SparseSolver::operator_complexity() const {
  return impl_->factorised && !impl_->direct ? impl_->multigrid.operator_complexity() : 0.0;
}

}  // namespace hquad
