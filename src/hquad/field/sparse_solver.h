#pragma once
// The one sparse linear solver interface of hquad: it hides SuiteSparse
// (CHOLMOD, UMFPACK) and the iterative solvers behind factor-once /
// solve-many calls. Every factorisation and solve is checked; a failure
// throws SolverError naming the method and what failed.
#include <cstddef>
#include <functional>
#include <memory>
#include <new>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "hquad/mesh/huge_pages.h"
#include "hquad/types.h"

namespace hquad {

enum class SparseSolverMethod {
  /// CHOLMOD supernodal LL^T (BLAS-3 on the supernodes). A symmetric positive
  /// definite; only its lower triangle is read.
  Cholesky,
  /// UMFPACK LU with partial pivoting. A square and nonsingular.
  LU,
  /// Conjugate gradients preconditioned by one V-cycle of smoothed-aggregation
  /// algebraic multigrid (see sparse_solver.cpp). A symmetric positive definite
  /// and Laplacian-like (both triangles stored and read); setup O(nnz), each
  /// iteration O(nnz), about 20 iterations to 1e-12 on mesh Laplacians.
  AmgCg,
  /// BiCGSTAB right-preconditioned by the same multigrid. A square, nonsymmetric
  /// but close to an M-matrix (mean-value Laplacians).
  AmgBicgstab,
};

/// Fill-reducing ordering of the Cholesky method.
enum class CholeskyOrdering {
  /// CHOLMOD's own strategy: AMD, then METIS as well if AMD's fill is poor (the
  /// best of both is kept; the analysis of a large 2-D mesh runs both).
  Default,
  Amd,    ///< approximate minimum degree only: fast analysis, more fill.
  Metis,  ///< METIS nested dissection only: slower analysis, least fill on meshes.
};

struct SparseSolverOptions {
  /// Algorithm. Default: Cholesky.
  SparseSolverMethod method = SparseSolverMethod::Cholesky;
  /// Ordering for Cholesky (ignored otherwise). Default: Amd. On surface
  /// meshes METIS has ~20% less fill but its analysis costs more than that
  /// saves at every size measured (10k-1M vertices; docs/PERFORMANCE.md).
  CholeskyOrdering ordering = CholeskyOrdering::Amd;
  /// Iterative methods stop when ||b - A x||_2 <= tolerance * ||b||_2.
  /// Dimensionless, in (0, 1). Default 1e-12 (a few orders above the rounding
  /// floor of double precision on these systems).
  double tolerance = 1e-12;
  /// Iterative methods throw SolverError after this many iterations without
  /// reaching the tolerance. Default 500 (the multigrid needs about 10-40).
  int max_iterations = 500;
};

/// What the last solve() did.
struct SolveStats {
  int iterations = 0;               ///< 0 for the direct methods
  double relative_residual = 0.0;   ///< ||b - A x|| / ||b|| (iterative methods only; 0 otherwise)
  bool stopped_early = false;       ///< an EarlyStop accepted the iterate (solve_until)
};

/// A stop before the solver's tolerance that the caller may take (solve_until,
/// conjugate gradients only): when the relative residual first falls to
/// `tolerance` (dimensionless, above the solver's own), `accept` is asked
/// with that iterate (rows() entries). True returns it; false goes on, and
/// the result is then bit for bit that of solve(), since the question
/// changes nothing in the iteration.
struct EarlyStop {
  double tolerance = 0;
  std::function<bool(const double* x)> accept;
};

/// Factor once, solve many: analyse() the pattern (ordering, symbolic
/// factorisation), factorize() the values (numeric factorisation, or the
/// multigrid hierarchy), then solve() any number of right-hand sides. A new
/// matrix with the same pattern needs only factorize(). Not safe to use from
/// several threads at once (CHOLMOD keeps its workspace in the object).
class SparseSolver {
 public:
  explicit SparseSolver(const SparseSolverOptions& options = {});
  ~SparseSolver();
  SparseSolver(SparseSolver&&) noexcept;
  SparseSolver& operator=(SparseSolver&&) noexcept;
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;

  /// Symbolic analysis of A's nonzero pattern (square, compressed). A no-op
  /// for the multigrid methods, whose setup depends on the values.
  /// Throws SolverError (bad shape, out of memory, ordering failed),
  /// OptionError (bad options).
  void analyze(const Eigen::SparseMatrix<double>& A);
  /// Numeric factorisation of A, which must have the analysed pattern (runs
  /// analyze() first if there was none). Throws SolverError when A is not
  /// positive definite (Cholesky, naming the column), singular (LU), or has a
  /// non-positive diagonal (multigrid).
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// The same, but the multigrid methods take over A's storage instead of
  /// copying it (A is left empty; the direct methods leave it untouched).
  void factorize(Eigen::SparseMatrix<double>&& A);
  /// analyze() then factorize().
  void compute(const Eigen::SparseMatrix<double>& A);

  /// x with A x = b; b has rows() entries. For the iterative methods `guess`
  /// (if non-null, rows() entries) is the starting point. Throws SolverError
  /// when the solve fails, the iteration does not converge, or x is not finite.
  Eigen::VectorXd solve(const Eigen::VectorXd& b, const Eigen::VectorXd* guess = nullptr) const;
  /// solve(b) that may stop early (see EarlyStop; last_stats().stopped_early
  /// says whether it did). Methods other than AmgCg ignore `early`.
  Eigen::VectorXd solve_until(const Eigen::VectorXd& b, const EarlyStop& early) const;
  /// One solve per column of B (rows() x k); the direct methods do all columns
  /// in one call.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  Index rows() const;
  const SparseSolverOptions& options() const { return options_; }
  /// Counters (for tests and benchmarks): how many analyses, numeric
  /// factorisations (or multigrid setups) and solves (right-hand sides) ran.
  int num_analyses() const { return analyses_; }
  int num_factorizations() const { return factorizations_; }
  int num_solves() const { return solves_; }
  const SolveStats& last_stats() const { return stats_; }
  /// Nonzeros of the Cholesky factor (0 for other methods): the fill.
  double factor_nonzeros() const;
  /// Multigrid levels (0 for direct methods) and operator complexity
  /// (sum of nnz over levels / nnz of A).
  int multigrid_levels() const;
  double operator_complexity() const;

 private:
  void factorize_impl(const Eigen::SparseMatrix<double>& A, Eigen::SparseMatrix<double>* owned);
  struct Impl;
  SparseSolverOptions options_;
  std::unique_ptr<Impl> impl_;
  int analyses_ = 0, factorizations_ = 0;
  mutable int solves_ = 0;
  mutable SolveStats stats_;
};

}  // namespace hquad
