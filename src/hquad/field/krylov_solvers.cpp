#include "hquad/field/sparse_solver_internal.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hquad/errors.h"

namespace hquad::sparse_solver_internal {

SolveStats pcg(const Multigrid& M, const double* b, double* x, Index n, double tol, int max_it,
               const EarlyStop* early) {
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
      // q = A p and p'q in one pass: the sum runs in dot()'s fixed chunks
      // and order, so it has dot()'s bits.
      const double pq = parallel_sum(n, [&](Index i) {
        q[i] = row_dot(A, i, p.data());
        return p[i] * q[i];
      });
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
      // Asked once; the answer only decides whether to stop here.
      if (early && early->accept && st.relative_residual <= early->tolerance) {
        const bool stop = early->accept(x);
        early = nullptr;
        if (stop) {
          st.stopped_early = true;
          return st;
        }
      }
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

}  // namespace hquad::sparse_solver_internal
