#include "hquad/field/sparse_solver_internal.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"

namespace hquad::sparse_solver_internal {

double dot(const double* a, const double* b, Index n) {
  return parallel_sum(n, [&](Index i) { return a[i] * b[i]; });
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

}  // namespace hquad::sparse_solver_internal
