#include "hquad/field/sparse_solver.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <sys/mman.h>

#include <cholmod.h>
#include <umfpack.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"
#include "hquad/field/serial_blas.h"

namespace hquad {

namespace {

// ---------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------

void check_square(const Eigen::SparseMatrix<double>& A, const char* who) {
  if (A.rows() != A.cols())
    throw SolverError(std::string(who) + ": matrix is " + std::to_string(A.rows()) + " x " +
                      std::to_string(A.cols()) + ", not square");
  if (!A.isCompressed()) throw SolverError(std::string(who) + ": matrix is not compressed");
}

std::string cholmod_status_name(int status) {
  switch (status) {
    case CHOLMOD_OK: return "ok";
    case CHOLMOD_NOT_INSTALLED: return "method not installed";
    case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
    case CHOLMOD_TOO_LARGE: return "problem too large";
    case CHOLMOD_INVALID: return "invalid input";
    case CHOLMOD_GPU_PROBLEM: return "GPU problem";
    case CHOLMOD_NOT_POSDEF: return "matrix not positive definite";
    case CHOLMOD_DSMALL: return "tiny diagonal entry";
    default: return "status " + std::to_string(status);
  }
}

std::string umfpack_status_name(int status) {
  switch (status) {
    case UMFPACK_OK: return "ok";
    case UMFPACK_WARNING_singular_matrix: return "matrix is singular";
    case UMFPACK_WARNING_determinant_underflow: return "determinant underflow";
    case UMFPACK_WARNING_determinant_overflow: return "determinant overflow";
    case UMFPACK_ERROR_out_of_memory: return "out of memory";
    case UMFPACK_ERROR_invalid_matrix: return "invalid matrix";
    case UMFPACK_ERROR_different_pattern: return "pattern differs from the analysed one";
    case UMFPACK_ERROR_invalid_Symbolic_object: return "invalid symbolic object";
    case UMFPACK_ERROR_invalid_Numeric_object: return "invalid numeric object";
    case UMFPACK_ERROR_argument_missing: return "argument missing";
    case UMFPACK_ERROR_n_nonpositive: return "n <= 0";
    case UMFPACK_ERROR_internal_error: return "internal error";
    default: return "status " + std::to_string(status);
  }
}

void check_finite(const double* x, Eigen::Index n, const char* who) {
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(x[i]))
      throw SolverError(std::string(who) + ": solution is not finite at row " + std::to_string(i));
}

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

// ---------------------------------------------------------------------------
// CHOLMOD supernodal Cholesky
// ---------------------------------------------------------------------------

class CholmodBackend final : public DirectBackend {
 public:
  explicit CholmodBackend(CholeskyOrdering ordering) {
    cholmod_start(&cm_);
    cm_.print = 0;  // the library never prints; failures come back as exceptions
    cm_.error_handler = nullptr;
    cm_.supernodal = CHOLMOD_SUPERNODAL;
    switch (ordering) {
      case CholeskyOrdering::Default: break;
      case CholeskyOrdering::Amd:
        cm_.nmethods = 1;
        cm_.method[0].ordering = CHOLMOD_AMD;
        cm_.postorder = 1;
        break;
      case CholeskyOrdering::Metis:
        cm_.nmethods = 1;
        cm_.method[0].ordering = CHOLMOD_METIS;
        cm_.postorder = 1;
        break;
    }
  }
  ~CholmodBackend() override {
    if (L_) cholmod_free_factor(&L_, &cm_);
    cholmod_finish(&cm_);
  }
  CholmodBackend(const CholmodBackend&) = delete;
  CholmodBackend& operator=(const CholmodBackend&) = delete;

  void analyze(const Eigen::SparseMatrix<double>& A) override {
    if (L_) cholmod_free_factor(&L_, &cm_);
    cholmod_sparse s = view(A);
    L_ = cholmod_analyze(&s, &cm_);
    if (!L_ || cm_.status < CHOLMOD_OK)
      throw SolverError("CHOLMOD analysis (ordering and symbolic factorisation) failed: " +
                        cholmod_status_name(cm_.status));
    n_ = A.rows();
  }

  void factorize(const Eigen::SparseMatrix<double>& A) override {
    HQUAD_ASSERT(L_ && A.rows() == n_, "CHOLMOD factorize before analyze");
    cholmod_sparse s = view(A);
    const SerialBlas serial_blas;  // a threaded BLAS would split by the CPU count
    const int ok = cholmod_factorize(&s, L_, &cm_);
    if (!ok || cm_.status < CHOLMOD_OK)
      throw SolverError("CHOLMOD numeric factorisation failed: " + cholmod_status_name(cm_.status));
    if (cm_.status == CHOLMOD_NOT_POSDEF || L_->minor < L_->n)
      throw SolverError("CHOLMOD numeric factorisation failed: matrix is not positive definite (pivot " +
                        std::to_string(L_->minor) + " of " + std::to_string(L_->n) + ")");
  }

  void solve(double* X, Eigen::Index n, Eigen::Index k) override {
    HQUAD_ASSERT(L_ && n == n_, "CHOLMOD solve before factorize");
    cholmod_dense b{};
    b.nrow = size_t(n);
    b.ncol = size_t(k);
    b.nzmax = size_t(n * k);
    b.d = size_t(n);
    b.x = X;
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    const SerialBlas serial_blas;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, L_, &b, &cm_);
    if (!x || cm_.status < CHOLMOD_OK) {
      if (x) cholmod_free_dense(&x, &cm_);
      throw SolverError("CHOLMOD solve failed: " + cholmod_status_name(cm_.status));
    }
    std::copy_n(static_cast<const double*>(x->x), n * k, X);
    cholmod_free_dense(&x, &cm_);
  }

  double factor_nonzeros() const override { return L_ ? cm_.lnz : 0.0; }

 private:
  // A zero-copy CHOLMOD view of Eigen's compressed column storage; stype -1:
  // symmetric, only the lower triangle is read.
  static cholmod_sparse view(const Eigen::SparseMatrix<double>& A) {
    cholmod_sparse s{};
    s.nrow = size_t(A.rows());
    s.ncol = size_t(A.cols());
    s.nzmax = size_t(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = -1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }

  cholmod_common cm_{};
  cholmod_factor* L_ = nullptr;
  Eigen::Index n_ = 0;
};

// ---------------------------------------------------------------------------
// UMFPACK LU
// ---------------------------------------------------------------------------

class UmfpackBackend final : public DirectBackend {
 public:
  UmfpackBackend() { umfpack_di_defaults(control_); }
  ~UmfpackBackend() override { release(); }
  UmfpackBackend(const UmfpackBackend&) = delete;
  UmfpackBackend& operator=(const UmfpackBackend&) = delete;

  void analyze(const Eigen::SparseMatrix<double>& A) override {
    release();
    A_ = A;  // UMFPACK's solve reads A again (iterative refinement)
    const int n = int(A_.rows());
    const int status = umfpack_di_symbolic(n, n, A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(),
                                           &symbolic_, control_, info_);
    if (status != UMFPACK_OK)
      throw SolverError("UMFPACK symbolic analysis failed: " + umfpack_status_name(status));
  }

  void factorize(const Eigen::SparseMatrix<double>& A) override {
    HQUAD_ASSERT(symbolic_ && A.rows() == A_.rows(), "UMFPACK factorize before analyze");
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    // Same pattern as analysed (UMFPACK reports a different one): refresh the values only.
    if (A.nonZeros() == A_.nonZeros())
      std::copy_n(A.valuePtr(), A.nonZeros(), A_.valuePtr());
    else
      A_ = A;
    const SerialBlas serial_blas;  // a threaded BLAS would split by the CPU count
    const int status = umfpack_di_numeric(A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(), symbolic_,
                                          &numeric_, control_, info_);
    if (status != UMFPACK_OK) {
      if (numeric_) umfpack_di_free_numeric(&numeric_);
      throw SolverError("UMFPACK numeric factorisation failed: " + umfpack_status_name(status));
    }
  }

  void solve(double* X, Eigen::Index n, Eigen::Index k) override {
    HQUAD_ASSERT(numeric_ && n == A_.rows(), "UMFPACK solve before factorize");
    std::vector<double> b(static_cast<std::size_t>(n));
    const SerialBlas serial_blas;
    for (Eigen::Index c = 0; c < k; ++c) {
      double* x = X + c * n;
      std::copy_n(x, n, b.data());
      const int status = umfpack_di_solve(UMFPACK_A, A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(), x,
                                          b.data(), numeric_, control_, info_);
      if (status != UMFPACK_OK) throw SolverError("UMFPACK solve failed: " + umfpack_status_name(status));
    }
  }

 private:
  void release() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }

  Eigen::SparseMatrix<double> A_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  double control_[UMFPACK_CONTROL];
  double info_[UMFPACK_INFO];
};

// ---------------------------------------------------------------------------
// Smoothed-aggregation algebraic multigrid (Vanek, Mandel, Brezina 1996).
//
// Level l+1 is the Galerkin product R A P of level l with the prolongator
// P = (I - omega D_F^{-1} A_F) P0: P0 maps each aggregate (a node and its
// strong neighbours, found greedily) to the constant on its nodes - the
// near-kernel of a Laplacian - and one damped-Jacobi step on the filtered
// matrix A_F (weak and positive couplings lumped into the diagonal) smooths
// it. R = P^T. Smoothing is a Chebyshev polynomial in D^{-1} A, which is
// symmetric (so one V-cycle is a valid CG preconditioner), parallel and
// deterministic, unlike Gauss-Seidel. The coarsest level is factorised.
// All parallel loops write fixed slots and every reduction sums fixed chunks
// in a fixed order, so results do not depend on the thread count.
// ---------------------------------------------------------------------------

// Tuning constants, measured on cotan and mean-value Laplacians of 10k-1M
// vertex grids, tori (anisotropic cells up to 10:1) and perturbed meshes; see
// docs/PERFORMANCE.md.
// Strength: j is a strong neighbour of i when -a_ij >= theta * max_k(-a_ik)
// (the classical measure: only negative couplings, relative to the row's
// largest). Iteration counts are flat for theta in [0.05, 0.4]; 0.1 keeps the
// operator complexity lowest. (The SA measure |a_ij| >= theta sqrt(a_ii a_jj)
// leaves most nodes of dense coarse stencils without a strong neighbour.)
constexpr double kStrengthTheta = 0.1;
constexpr Index kCoarsestRows = 1000;    // factorise directly below this size
constexpr int kMaxLevels = 25;
constexpr double kMinCoarsening = 0.85;  // stop when a level shrinks by less than this factor
constexpr int kChebyshevDegree = 2;      // smoothing steps per pre- and post-smoothing
constexpr double kChebyshevRatio = 30.0; // smooth eigenvalues in [lambda_max / ratio, lambda_max]
constexpr int kPowerIterations = 10;     // for lambda_max(D^{-1} A) and rho(D_F^{-1} A_F)
// Ten power steps reach only ~0.89 lambda_max on a 1M-vertex Laplacian (the
// top of the spectrum is dense), and Chebyshev amplifies every mode above its
// interval: 1.1 cost 50% more CG iterations there, 1.3 none. The result is
// capped by Gershgorin, exact for M-matrices.
constexpr double kLambdaSafety = 1.3;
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

double dot(const double* a, const double* b, Index n) {
  return parallel_sum(n, [&](Index i) { return a[i] * b[i]; });
}

inline double row_dot(const Csr& A, Index i, const double* x) {
  double s = 0.0;
  for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) s += A.val[k] * x[A.col[k]];
  return s;
}

void spmv(const Csr& A, const double* x, double* y) {
  parallel_rows(A.rows, [&](Index i) { y[i] = row_dot(A, i, x); });
}

Eigen::SparseMatrix<double> to_eigen(const Csr& C) {
  // Row storage of C is the column storage of C^T; convert.
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> R(
      Eigen::Index(C.rows), Eigen::Index(C.cols), Eigen::Index(C.nnz), C.ptr, C.col, C.val);
  Eigen::SparseMatrix<double> A = R;
  A.makeCompressed();
  return A;
}

Csr transpose(const Csr& A) {
  Csr T;
  T.start(A.cols, A.rows);
  for (std::size_t k = 0; k < A.nnz; ++k) ++T.own_ptr[A.col[k] + 1];
  T.allocate_entries();
  std::vector<int> fill(T.own_ptr.begin(), T.own_ptr.end() - 1);
  for (Index i = 0; i < A.rows; ++i)  // increasing i: rows of T come out sorted
    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
      const int p = fill[A.col[k]]++;
      T.own_col[p] = int(i);
      T.own_val[p] = A.val[k];
    }
  return T;
}

void sort_row(int* cols, double* vals, int n) {
  for (int i = 1; i < n; ++i) {
    const int c = cols[i];
    const double v = vals[i];
    int j = i;
    while (j > 0 && cols[j - 1] > c) {
      cols[j] = cols[j - 1];
      vals[j] = vals[j - 1];
      --j;
    }
    cols[j] = c;
    vals[j] = v;
  }
}

// C = A * B (Gustavson, row-parallel; each row accumulates in a fixed order).
Csr multiply(const Csr& A, const Csr& B) {
  HQUAD_ASSERT(A.cols == B.rows, "multigrid: product shape mismatch");
  Csr C;
  C.start(A.rows, B.cols);
  struct Marker {
    std::vector<Index> row;
    std::vector<int> pos;
  };
  tbb::enumerable_thread_specific<Marker> markers(
      [&] { return Marker{std::vector<Index>(B.cols, kInvalid), std::vector<int>(B.cols, 0)}; });
  tbb::parallel_for(tbb::blocked_range<Index>(0, A.rows, kRowGrain), [&](const tbb::blocked_range<Index>& r) {
    Marker& m = markers.local();
    for (Index i = r.begin(); i != r.end(); ++i) {
      int n = 0;
      for (int ka = A.ptr[i]; ka < A.ptr[i + 1]; ++ka) {
        const int k = A.col[ka];
        for (int kb = B.ptr[k]; kb < B.ptr[k + 1]; ++kb) {
          const int j = B.col[kb];
          if (m.row[j] != i) {
            m.row[j] = i;
            ++n;
          }
        }
      }
      C.own_ptr[i + 1] = n;
    }
  });
  HQUAD_ASSERT(std::size_t(A.rows) < std::size_t(std::numeric_limits<int>::max()), "multigrid: too many rows");
  C.allocate_entries();
  for (Marker& m : markers) std::fill(m.row.begin(), m.row.end(), kInvalid);
  int* ccol = C.own_col.data();
  double* cval = C.own_val.data();
  tbb::parallel_for(tbb::blocked_range<Index>(0, A.rows, kRowGrain), [&](const tbb::blocked_range<Index>& r) {
    Marker& m = markers.local();
    for (Index i = r.begin(); i != r.end(); ++i) {
      int p = C.ptr[i];
      for (int ka = A.ptr[i]; ka < A.ptr[i + 1]; ++ka) {
        const int k = A.col[ka];
        const double a = A.val[ka];
        for (int kb = B.ptr[k]; kb < B.ptr[k + 1]; ++kb) {
          const int j = B.col[kb];
          if (m.row[j] != i) {
            m.row[j] = i;
            m.pos[j] = p;
            ccol[p] = j;
            cval[p++] = a * B.val[kb];
          } else {
            cval[m.pos[j]] += a * B.val[kb];
          }
        }
      }
      sort_row(ccol + C.ptr[i], cval + C.ptr[i], C.ptr[i + 1] - C.ptr[i]);
    }
  });
  return C;
}

int diagonal_position(const Csr& A, Index i) {
  for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
    if (A.col[k] == int(i)) return k;
  return -1;
}

// Largest eigenvalue magnitude of the operator apply(v, w): w = M v, by power
// iteration from a deterministic pseudo-random start: an estimate from below.
template <class Apply>
double power_estimate(Index n, Apply&& apply) {
  LargeVector<double> v(n), w(n);
  for (Index i = 0; i < n; ++i)  // Knuth's multiplicative hash
    v[i] = double((std::uint32_t(i) * 2654435761u) >> 8) / double(1u << 24) - 0.5;
  double estimate = 0.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    const double vn = std::sqrt(dot(v.data(), v.data(), n));
    if (!(vn > 0.0)) break;
    parallel_rows(n, [&](Index i) { v[i] /= vn; });
    apply(v.data(), w.data());
    estimate = std::sqrt(dot(w.data(), w.data(), n));
    std::swap(v, w);
  }
  return estimate;
}

struct Level {
  Csr A;
  LargeVector<double> inv_diag;
  double lambda_max = 2.0;  // upper estimate of the spectrum of D^{-1} A
  Csr P, R;                 // to the next coarser level; empty on the coarsest
  // Work vectors of one V-cycle.
  mutable LargeVector<double> x, b, r, d;
};

class Multigrid {
 public:
  /// Builds the hierarchy of A (square, compressed), which it consumes (A is
  /// left empty). symmetric: A's column storage is kept and read as row
  /// storage; otherwise a row-major copy is kept. (Eigen 3.4's SparseMatrix
  /// has no move operations, so ownership passes by swap().)
  void setup(Eigen::SparseMatrix<double>& A, bool symmetric) {
    levels_.clear();
    col_major_ = Eigen::SparseMatrix<double>();
    row_major_ = Eigen::SparseMatrix<double, Eigen::RowMajor>();
    levels_.emplace_back();
    const Index n0 = Index(A.rows());
    if (symmetric) {
      col_major_.swap(A);
      levels_[0].A.view(n0, n0, col_major_.outerIndexPtr(), col_major_.innerIndexPtr(), col_major_.valuePtr());
    } else {
      row_major_ = A;
      A = Eigen::SparseMatrix<double>();
      levels_[0].A.view(n0, n0, row_major_.outerIndexPtr(), row_major_.innerIndexPtr(), row_major_.valuePtr());
    }
    for (;;) {
      Level& L = levels_.back();
      const Index n = L.A.rows;
      prepare_smoother(L, int(levels_.size()) - 1);
      L.x.assign(n, 0.0);
      L.b.assign(n, 0.0);
      L.r.assign(n, 0.0);
      L.d.assign(n, 0.0);
      if (n <= kCoarsestRows || int(levels_.size()) >= kMaxLevels) break;
      std::vector<std::uint8_t> strong;
      Index nc = 0;
      const std::vector<Index> agg = aggregate(L.A, strong, nc);
      if (nc == 0 || double(nc) > kMinCoarsening * double(n)) break;
      L.P = smoothed_prolongator(L.A, strong, agg, nc);
      L.R = transpose(L.P);
      Csr coarse = multiply(L.R, multiply(L.A, L.P));
      levels_.emplace_back();  // invalidates L
      levels_.back().A = std::move(coarse);
    }
    const Level& last = levels_.back();
    if (symmetric)
      coarse_ = std::make_unique<CholmodBackend>(CholeskyOrdering::Amd);
    else
      coarse_ = std::make_unique<UmfpackBackend>();
    const Eigen::SparseMatrix<double> Ac = to_eigen(last.A);
    try {
      coarse_->analyze(Ac);
      coarse_->factorize(Ac);
    } catch (const SolverError& e) {
      throw SolverError(std::string("multigrid coarsest level (") + std::to_string(last.A.rows) +
                        " rows): " + e.what());
    }
  }

  /// z = one V-cycle applied to r (the preconditioner M^{-1} r).
  void apply(const double* r, double* z) const {
    const Level& top = levels_[0];
    std::copy_n(r, top.A.rows, top.b.data());
    cycle(0);
    std::copy_n(top.x.data(), top.A.rows, z);
  }

  int levels() const { return int(levels_.size()); }
  double operator_complexity() const {
    double s = 0.0;
    for (const Level& L : levels_) s += double(L.A.nnz);
    return levels_.empty() ? 0.0 : s / double(levels_[0].A.nnz);
  }
  const Csr& matrix() const { return levels_[0].A; }

 private:
  static void prepare_smoother(Level& L, int level) {
    const Index n = L.A.rows;
    L.inv_diag.resize(n);
    for (Index i = 0; i < n; ++i) {
      const int k = diagonal_position(L.A, i);
      const double d = k < 0 ? 0.0 : L.A.val[k];
      if (!(d > 0.0))
        throw SolverError("multigrid setup failed: level " + std::to_string(level) + " row " +
                          std::to_string(i) + " has a non-positive diagonal (" + std::to_string(d) + ")");
      L.inv_diag[i] = 1.0 / d;
    }
    // Chebyshev needs an upper bound of the spectrum of D^{-1} A: Gershgorin
    // is one but can be far off (rows of obtuse triangles); the power
    // estimate, inflated by a safety factor, is tighter. Take the smaller.
    LargeVector<double> row_bound(n);
    parallel_rows(n, [&](Index i) {
      double s = 0.0;
      for (int k = L.A.ptr[i]; k < L.A.ptr[i + 1]; ++k) s += std::abs(L.A.val[k]);
      row_bound[i] = s * L.inv_diag[i];
    });
    const double gershgorin = *std::max_element(row_bound.begin(), row_bound.end());
    const double estimate = power_estimate(n, [&](const double* v, double* w) {
      parallel_rows(n, [&](Index i) { w[i] = row_dot(L.A, i, v) * L.inv_diag[i]; });
    });
    L.lambda_max = std::min(gershgorin, kLambdaSafety * estimate);
    if (!(L.lambda_max > 0.0)) L.lambda_max = gershgorin > 0.0 ? gershgorin : 1.0;
  }

  // Greedy aggregation on the strength graph (Vanek et al., phases 1-3).
  // Nodes without strong couplings (no negative off-diagonal) stay
  // unaggregated (kInvalid): the smoother alone handles them.
  static std::vector<Index> aggregate(const Csr& A, std::vector<std::uint8_t>& strong, Index& count) {
    const Index n = A.rows;
    strong.assign(A.nnz, 0);
    std::vector<std::uint8_t> has_strong(n, 0);
    parallel_rows(n, [&](Index i) {
      double biggest = 0.0;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
        if (A.col[k] != int(i)) biggest = std::max(biggest, -A.val[k]);
      if (!(biggest > 0.0)) return;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
        if (A.col[k] != int(i) && -A.val[k] >= kStrengthTheta * biggest) {
          strong[k] = 1;
          has_strong[i] = 1;
        }
    });
    std::vector<Index> agg(n, kInvalid);
    count = 0;
    // Phase 1: a node whose strong neighbours are all free roots an aggregate.
    for (Index i = 0; i < n; ++i) {
      if (!has_strong[i] || agg[i] != kInvalid) continue;
      bool free = true;
      for (int k = A.ptr[i]; k < A.ptr[i + 1] && free; ++k)
        if (strong[k] && agg[A.col[k]] != kInvalid) free = false;
      if (!free) continue;
      agg[i] = count;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
        if (strong[k]) agg[A.col[k]] = count;
      ++count;
    }
    // Phase 2: leftovers join the phase-1 aggregate they are most strongly coupled to.
    const std::vector<Index> phase1 = agg;
    for (Index i = 0; i < n; ++i) {
      if (!has_strong[i] || agg[i] != kInvalid) continue;
      double best = -1.0;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
        const int j = A.col[k];
        if (strong[k] && phase1[j] != kInvalid && -A.val[k] > best) {
          best = -A.val[k];
          agg[i] = phase1[j];
        }
      }
    }
    // Phase 3: what is still free forms aggregates with its free strong neighbours.
    for (Index i = 0; i < n; ++i) {
      if (!has_strong[i] || agg[i] != kInvalid) continue;
      agg[i] = count;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
        if (strong[k] && agg[A.col[k]] == kInvalid) agg[A.col[k]] = count;
      ++count;
    }
    return agg;
  }

  static Csr smoothed_prolongator(const Csr& A, const std::vector<std::uint8_t>& strong,
                                  const std::vector<Index>& agg, Index nc) {
    const Index n = A.rows;
    // Filtered diagonal: the dropped couplings (weak or positive) lumped in,
    // so A_F keeps A's row sums and P0's constants survive the smoothing.
    LargeVector<double> dF(n), bound(n);
    parallel_rows(n, [&](Index i) {
      double d = 0.0, dropped = 0.0, kept = 0.0;
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
        if (A.col[k] == int(i))
          d = A.val[k];
        else if (strong[k])
          kept += std::abs(A.val[k]);
        else
          dropped += A.val[k];
      }
      const double lumped = d + dropped;
      dF[i] = lumped > 0.0 ? lumped : d;
      bound[i] = (dF[i] + kept) / dF[i];
    });
    // omega = 4 / (3 rho(D_F^{-1} A_F)), rho by power iteration (bounded by
    // Gershgorin, which alone would be far too pessimistic on bad meshes).
    const double gershgorin = *std::max_element(bound.begin(), bound.end());
    const double rho = std::min(gershgorin, power_estimate(n, [&](const double* v, double* w) {
                                  parallel_rows(n, [&](Index i) {
                                    double s = dF[i] * v[i];
                                    for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
                                      if (strong[k]) s += A.val[k] * v[A.col[k]];
                                    w[i] = s / dF[i];
                                  });
                                }));
    const double omega = 4.0 / (3.0 * (rho > 0.0 ? rho : gershgorin));

    Csr P;
    P.start(n, nc);
    // Columns of row i: the aggregates of i and of its strong neighbours.
    auto row_aggregates = [&](Index i, int* out) {
      int m = 0;
      auto add = [&](Index a) {
        if (a == kInvalid) return;
        for (int t = 0; t < m; ++t)
          if (out[t] == int(a)) return;
        out[m++] = int(a);
      };
      add(agg[i]);
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
        if (strong[k]) add(agg[A.col[k]]);
      return m;
    };
    int max_row = 0;
    for (Index i = 0; i < n; ++i) max_row = std::max(max_row, A.ptr[i + 1] - A.ptr[i]);
    tbb::enumerable_thread_specific<std::vector<int>> buffers([&] { return std::vector<int>(max_row + 1); });
    parallel_rows(n, [&](Index i) { P.own_ptr[i + 1] = row_aggregates(i, buffers.local().data()); });
    P.allocate_entries();
    parallel_rows(n, [&](Index i) {
      int* cols = P.own_col.data() + P.ptr[i];
      double* vals = P.own_val.data() + P.ptr[i];
      const int m = row_aggregates(i, cols);
      // (I - omega D_F^{-1} A_F) P0: the diagonal of A_F gives 1 - omega in i's
      // own aggregate, each strong a_ij gives -omega a_ij / dF_i in j's.
      for (int t = 0; t < m; ++t) vals[t] = cols[t] == int(agg[i]) ? 1.0 - omega : 0.0;
      const double s = omega / dF[i];
      for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k) {
        if (!strong[k]) continue;
        const Index a = agg[A.col[k]];
        if (a == kInvalid) continue;
        for (int t = 0; t < m; ++t)
          if (cols[t] == int(a)) {
            vals[t] -= s * A.val[k];
            break;
          }
      }
      sort_row(cols, vals, m);
    });
    return P;
  }

  // Chebyshev smoothing of A x = b on D^{-1} A over [lambda_max/ratio, lambda_max]
  // (Saad, Iterative Methods, alg. 12.1). x_is_zero starts from x = 0 and
  // skips the first residual.
  static void smooth(const Level& L, bool x_is_zero) {
    const Index n = L.A.rows;
    const double lmax = L.lambda_max, lmin = lmax / kChebyshevRatio;
    const double theta = 0.5 * (lmax + lmin), delta = 0.5 * (lmax - lmin);
    const double sigma = theta / delta;
    double rho = 1.0 / sigma;
    double* x = L.x.data();
    double* d = L.d.data();
    double* r = L.r.data();
    const double* b = L.b.data();
    const double* inv = L.inv_diag.data();
    if (x_is_zero)
      parallel_rows(n, [&](Index i) {
        d[i] = inv[i] * b[i] / theta;
        x[i] = d[i];
      });
    else
      parallel_rows(n, [&](Index i) {
        d[i] = inv[i] * (b[i] - row_dot(L.A, i, x)) / theta;
      });
    for (int step = x_is_zero ? 1 : 0; step < kChebyshevDegree; ++step) {
      if (step > 0) {
        const double rho_new = 1.0 / (2.0 * sigma - rho);
        const double c1 = rho_new * rho, c2 = 2.0 * rho_new / delta;
        // The residual reads x everywhere, so it goes to r before d is updated.
        parallel_rows(n, [&](Index i) { r[i] = inv[i] * (b[i] - row_dot(L.A, i, x)); });
        parallel_rows(n, [&](Index i) { d[i] = c1 * d[i] + c2 * r[i]; });
        rho = rho_new;
      }
      parallel_rows(n, [&](Index i) { x[i] += d[i]; });
    }
  }

  void cycle(std::size_t l) const {
    const Level& L = levels_[l];
    const Index n = L.A.rows;
    if (l + 1 == levels_.size()) {
      std::copy_n(L.b.data(), n, L.x.data());
      coarse_->solve(L.x.data(), Eigen::Index(n), 1);
      return;
    }
    const Level& C = levels_[l + 1];
    smooth(L, /*x_is_zero=*/true);
    double* r = L.r.data();
    double* x = L.x.data();
    const double* b = L.b.data();
    parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(L.A, i, x); });
    spmv(L.R, r, C.b.data());
    cycle(l + 1);
    const double* xc = C.x.data();
    parallel_rows(n, [&](Index i) { x[i] += row_dot(L.P, i, xc); });
    smooth(L, /*x_is_zero=*/false);
  }

  Eigen::SparseMatrix<double> col_major_;                  // level 0, symmetric case
  Eigen::SparseMatrix<double, Eigen::RowMajor> row_major_;  // level 0, nonsymmetric case
  std::vector<Level> levels_;
  std::unique_ptr<DirectBackend> coarse_;
};

// Preconditioned conjugate gradients (symmetric A and M). Converges on the
// recursively updated residual, then confirms with the true residual and
// restarts from there if rounding made the two drift apart.
SolveStats pcg(const Multigrid& M, const double* b, double* x, Index n, double tol, int max_it) {
  const Csr& A = M.matrix();
  SolveStats st;
  const double bnorm = std::sqrt(dot(b, b, n));
  if (bnorm == 0.0) {
    std::fill_n(x, n, 0.0);
    return st;
  }
  LargeVector<double> r(n), z(n), p(n), q(n);
  for (int restart = 0; restart < 3; ++restart) {
    parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(A, i, x); });
    double rnorm = std::sqrt(dot(r.data(), r.data(), n));
    st.relative_residual = rnorm / bnorm;
    if (st.relative_residual <= tol) return st;
    M.apply(r.data(), z.data());
    std::copy(z.begin(), z.end(), p.begin());
    double rz = dot(r.data(), z.data(), n);
    while (st.iterations < max_it) {
      spmv(A, p.data(), q.data());
      const double pq = dot(p.data(), q.data(), n);
      if (!(pq > 0.0))
        throw SolverError("conjugate gradients broke down (p'Ap = " + std::to_string(pq) +
                          "): matrix or preconditioner not positive definite");
      const double alpha = rz / pq;
      const double rr = parallel_sum(n, [&](Index i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        return r[i] * r[i];
      });
      ++st.iterations;
      st.relative_residual = std::sqrt(rr) / bnorm;
      if (st.relative_residual <= tol) break;
      M.apply(r.data(), z.data());
      const double rz_new = dot(r.data(), z.data(), n);
      const double beta = rz_new / rz;
      rz = rz_new;
      parallel_rows(n, [&](Index i) { p[i] = z[i] + beta * p[i]; });
    }
    // True residual.
    parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(A, i, x); });
    st.relative_residual = std::sqrt(dot(r.data(), r.data(), n)) / bnorm;
    if (st.relative_residual <= tol || st.iterations >= max_it) break;
  }
  if (!(st.relative_residual <= tol))
    throw SolverError("conjugate gradients did not converge: relative residual " +
                      std::to_string(st.relative_residual) + " after " + std::to_string(st.iterations) +
                      " iterations (tolerance " + std::to_string(tol) + ")");
  return st;
}

// BiCGSTAB (van der Vorst), right-preconditioned, so the residual it monitors
// is the true one of A x = b.
SolveStats bicgstab(const Multigrid& M, const double* b, double* x, Index n, double tol, int max_it) {
  const Csr& A = M.matrix();
  SolveStats st;
  const double bnorm = std::sqrt(dot(b, b, n));
  if (bnorm == 0.0) {
    std::fill_n(x, n, 0.0);
    return st;
  }
  LargeVector<double> r(n), r0(n), p(n, 0.0), v(n, 0.0), ph(n), s(n), sh(n), t(n);
  for (int restart = 0; restart < 5; ++restart) {
    parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(A, i, x); });
    st.relative_residual = std::sqrt(dot(r.data(), r.data(), n)) / bnorm;
    if (st.relative_residual <= tol) return st;
    r0 = r;
    std::fill(p.begin(), p.end(), 0.0);
    std::fill(v.begin(), v.end(), 0.0);
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    bool breakdown = false;
    while (st.iterations < max_it) {
      const double rho_new = dot(r0.data(), r.data(), n);
      if (rho_new == 0.0 || omega == 0.0) {
        breakdown = true;
        break;
      }
      const double beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
      parallel_rows(n, [&](Index i) { p[i] = r[i] + beta * (p[i] - omega * v[i]); });
      M.apply(p.data(), ph.data());
      spmv(A, ph.data(), v.data());
      const double r0v = dot(r0.data(), v.data(), n);
      if (r0v == 0.0) {
        breakdown = true;
        break;
      }
      alpha = rho / r0v;
      const double ss = parallel_sum(n, [&](Index i) {
        s[i] = r[i] - alpha * v[i];
        return s[i] * s[i];
      });
      ++st.iterations;
      if (std::sqrt(ss) / bnorm <= tol) {
        parallel_rows(n, [&](Index i) { x[i] += alpha * ph[i]; });
        break;
      }
      M.apply(s.data(), sh.data());
      spmv(A, sh.data(), t.data());
      const double tt = dot(t.data(), t.data(), n);
      omega = tt > 0.0 ? dot(t.data(), s.data(), n) / tt : 0.0;
      const double rr = parallel_sum(n, [&](Index i) {
        x[i] += alpha * ph[i] + omega * sh[i];
        r[i] = s[i] - omega * t[i];
        return r[i] * r[i];
      });
      st.relative_residual = std::sqrt(rr) / bnorm;
      if (st.relative_residual <= tol) break;
    }
    parallel_rows(n, [&](Index i) { r[i] = b[i] - row_dot(A, i, x); });
    st.relative_residual = std::sqrt(dot(r.data(), r.data(), n)) / bnorm;
    if (st.relative_residual <= tol || (!breakdown && st.iterations >= max_it)) break;
  }
  if (!(st.relative_residual <= tol))
    throw SolverError("BiCGSTAB did not converge: relative residual " + std::to_string(st.relative_residual) +
                      " after " + std::to_string(st.iterations) + " iterations (tolerance " +
                      std::to_string(tol) + ")");
  return st;
}

}  // namespace

namespace detail {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
}

void* allocate_large(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes == 0 ? 1 : bytes);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
  // Advice only: where THP is off or unsupported it fails harmlessly.
#ifdef MADV_HUGEPAGE
  madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

void advise_huge_pages(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage) return;
  constexpr std::uintptr_t page = 4096;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
#ifdef MADV_HUGEPAGE
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)begin;
  (void)end;
#endif
}

void deallocate_large(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage)
    ::operator delete(p);
  else
    std::free(p);
}

}  // namespace detail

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
    case SparseSolverMethod::Cholesky: impl_->direct = std::make_unique<CholmodBackend>(options.ordering); break;
    case SparseSolverMethod::LU: impl_->direct = std::make_unique<UmfpackBackend>(); break;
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
