#pragma once
// Internal to the sparse solver (SparseSolver, sparse_solver.h), not a public
// header: what its parts share. One part per file:
//   sparse_solver.cpp   the public SparseSolver and its checks, large buffers
//   direct_solvers.cpp  CHOLMOD and UMFPACK behind one DirectBackend interface
//   csr_matrix.cpp      row-compressed matrix kernels: products, transpose, dot
//   multigrid.cpp       the smoothed-aggregation multigrid hierarchy (V-cycle)
//   krylov_solvers.cpp  preconditioned CG and BiCGSTAB
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/field/sparse_solver.h"

namespace hquad::sparse_solver_internal {

// Direct back ends: a factorisation of one matrix, solving for dense blocks.
class DirectBackend {
 public:
  virtual ~DirectBackend() = default;
  virtual void analyze(const Eigen::SparseMatrix<double>& A) = 0;
  virtual void factorize(const Eigen::SparseMatrix<double>& A) = 0;
  /// Solves in place for the n x k column-major block X (k right-hand sides).
  virtual void solve(double* X, Eigen::Index n, Eigen::Index k) = 0;
  virtual double factor_nonzeros() const { return 0.0; }
};

// The direct back ends (direct_solvers.cpp): CHOLMOD supernodal Cholesky for
// symmetric positive definite matrices, UMFPACK LU otherwise.
std::unique_ptr<DirectBackend> make_cholmod_backend(CholeskyOrdering ordering);
std::unique_ptr<DirectBackend> make_umfpack_backend();

// Rows per task of the parallel loops, and the fixed chunk of every reduction
// (fixed, so that sums do not depend on the thread count).
constexpr Index kRowGrain = 2048;
constexpr Index kChunk = 8192;           // fixed reduction chunk: determinism

using detail::LargeVector;

// Row-compressed matrix with int indices (as Eigen's): either views another
// matrix's arrays (level 0 views the caller's matrix) or owns its own.
struct Csr {
  Index rows = 0, cols = 0;
  std::size_t nnz = 0;
  const int* ptr = nullptr;
  const int* col = nullptr;
  const double* val = nullptr;
  LargeVector<int> own_ptr, own_col;
  LargeVector<double> own_val;

  Csr() = default;
  Csr(Csr&&) = default;  // vector moves keep their buffers, so the views stay valid
  Csr& operator=(Csr&&) = default;
  Csr(const Csr&) = delete;
  Csr& operator=(const Csr&) = delete;

  // Owned storage: ptr first (rows + 1 entries), then entries once counted.
  void start(Index r, Index c) {
    rows = r;
    cols = c;
    own_ptr.assign(std::size_t(r) + 1, 0);
  }
  void allocate_entries() {
    for (Index i = 0; i < rows; ++i) own_ptr[i + 1] += own_ptr[i];
    nnz = std::size_t(own_ptr[rows]);
    own_col.resize(nnz);
    own_val.resize(nnz);
    ptr = own_ptr.data();
    col = own_col.data();
    val = own_val.data();
  }
  void view(Index r, Index c, const int* p, const int* ci, const double* v) {
    rows = r;
    cols = c;
    ptr = p;
    col = ci;
    val = v;
    nnz = std::size_t(p[r]);
  }
};

template <class F>
void parallel_rows(Index n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<Index>(0, n, kRowGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index i = r.begin(); i != r.end(); ++i) f(i);
  });
}

// Sum of f(i) over [0, n), deterministic: fixed chunks, summed in order.
template <class F>
double parallel_sum(Index n, F&& f) {
  const Index chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> part(chunks, 0.0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, chunks, 1), [&](const tbb::blocked_range<Index>& r) {
    for (Index c = r.begin(); c != r.end(); ++c) {
      double s = 0.0;
      const Index end = std::min(n, (c + 1) * kChunk);
      for (Index i = c * kChunk; i < end; ++i) s += f(i);
      part[c] = s;
    }
  });
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

// ---- kernels of the row-compressed matrix (csr_matrix.cpp) --------------------

// a . b, summed in fixed chunks (parallel_sum).
double dot(const double* a, const double* b, Index n);

inline double row_dot(const Csr& A, Index i, const double* x) {
  double s = 0.0;
  for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) s += A.val[k] * x[A.col[k]];
  return s;
}

// y = A x, row-parallel.
void spmv(const Csr& A, const double* x, double* y);

// C as an Eigen (column-major, compressed) matrix.
Eigen::SparseMatrix<double> to_eigen(const Csr& C);

// A^T, with sorted rows.
Csr transpose(const Csr& A);

// Sorts the n entries of a row by column (insertion sort: rows are short).
void sort_row(int* cols, double* vals, int n);

// C = A * B (Gustavson, row-parallel; each row accumulates in a fixed order).
Csr multiply(const Csr& A, const Csr& B);

// Position of a_ii among the entries of A, or -1 if row i has none.
int diagonal_position(const Csr& A, Index i);

// ---- the multigrid hierarchy (multigrid.cpp) ----------------------------------

struct Level {
  Csr A;
  LargeVector<double> inv_diag;
  double lambda_max = 2.0;  // upper estimate of the spectrum of D^{-1} A
  Csr P, R;                 // to the next coarser level; empty on the coarsest
  // Work vectors of one V-cycle.
  mutable LargeVector<double> x, b, r, d;
};

// Smoothed-aggregation algebraic multigrid, the preconditioner of the Krylov
// loops; how the hierarchy is built is told in multigrid.cpp.
class Multigrid {
 public:
  /// Builds the hierarchy of A (square, compressed), which it consumes (A is
  /// left empty). symmetric: A's column storage is kept and read as row
  /// storage; otherwise a row-major copy is kept. (Eigen 3.4's SparseMatrix
  /// has no move operations, so ownership passes by swap().)
  void setup(Eigen::SparseMatrix<double>& A, bool symmetric);

  /// z = one V-cycle applied to r (the preconditioner M^{-1} r).
  void apply(const double* r, double* z) const;

  int levels() const { return int(levels_.size()); }
  double operator_complexity() const;
  const Csr& matrix() const { return levels_[0].A; }

 private:
  static void prepare_smoother(Level& L, int level);

  // Greedy aggregation on the strength graph (Vanek et al., phases 1-3).
  // Nodes without strong couplings (no negative off-diagonal) stay
  // unaggregated (kInvalid): the smoother alone handles them.
  static std::vector<Index> aggregate(const Csr& A, std::vector<std::uint8_t>& strong, Index& count);

  static Csr smoothed_prolongator(const Csr& A, const std::vector<std::uint8_t>& strong,
                                  const std::vector<Index>& agg, Index nc);

  // Chebyshev smoothing of A x = b on D^{-1} A over [lambda_max/ratio, lambda_max]
  // (Saad, Iterative Methods, alg. 12.1). x_is_zero starts from x = 0 and
  // skips the first residual.
  static void smooth(const Level& L, bool x_is_zero);

  void cycle(std::size_t l) const;

  Eigen::SparseMatrix<double> col_major_;                  // level 0, symmetric case
  Eigen::SparseMatrix<double, Eigen::RowMajor> row_major_;  // level 0, nonsymmetric case
  std::vector<Level> levels_;
  std::unique_ptr<DirectBackend> coarse_;
};

// ---- Krylov loops preconditioned by one V-cycle (krylov_solvers.cpp) ---------

// Preconditioned conjugate gradients (symmetric A and M). Converges on the
// recursively updated residual, then confirms with the true residual and
// restarts from there if rounding made the two drift apart.
// `early` (optional): see EarlyStop.
SolveStats pcg(const Multigrid& M, const double* b, double* x, Index n, double tol, int max_it,
               const EarlyStop* early = nullptr);

// BiCGSTAB (van der Vorst), right-preconditioned, so the residual it monitors
// is the true one of A x = b.
SolveStats bicgstab(const Multigrid& M, const double* b, double* x, Index n, double tol, int max_it);

}  // namespace hquad::sparse_solver_internal
