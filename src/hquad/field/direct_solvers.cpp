#include "hquad/field/sparse_solver_internal.h"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <cholmod.h>
#include <umfpack.h>

#include "hquad/errors.h"
#include "hquad/field/serial_blas.h"

namespace hquad::sparse_solver_internal {

namespace {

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

}  // namespace

std::unique_ptr<DirectBackend> make_cholmod_backend(CholeskyOrdering ordering) {
  return std::make_unique<CholmodBackend>(ordering);
}

std::unique_ptr<DirectBackend> make_umfpack_backend() { return std::make_unique<UmfpackBackend>(); }

}  // namespace hquad::sparse_solver_internal
