#include "hquad/field/sparse_solver_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_group.h>

#include "hquad/errors.h"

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

namespace hquad::sparse_solver_internal {

namespace {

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

// Largest eigenvalue magnitude of the operator row(v, i) = (M v)_i, by power
// iteration from a deterministic pseudo-random start: an estimate from below.
// w = M v and w'w are made in one pass, summed as dot() sums (the same
// chunks and order, so the same bits); the next step's norm of v is that
// same sum, not computed again.
template <class Row>
double power_estimate(Index n, Row&& row) {
  LargeVector<double> v(n), w(n);
  for (Index i = 0; i < n; ++i)  // Knuth's multiplicative hash
    v[i] = double((std::uint32_t(i) * 2654435761u) >> 8) / double(1u << 24) - 0.5;
  double estimate = 0.0;
  double vn = std::sqrt(dot(v.data(), v.data(), n));
  for (int it = 0; it < kPowerIterations; ++it) {
    if (!(vn > 0.0)) break;
    parallel_rows(n, [&](Index i) { v[i] /= vn; });
    const double* vd = v.data();
    double* wd = w.data();
    estimate = std::sqrt(parallel_sum(n, [&](Index i) {
      wd[i] = row(vd, i);
      return wd[i] * wd[i];
    }));
    std::swap(v, w);
    vn = estimate;
  }
  return estimate;
}

}  // namespace

void Multigrid::setup(Eigen::SparseMatrix<double>& A, bool symmetric) {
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
    // The smoother's set-up (a power estimate of its own) reads only L.A and
    // writes only L.inv_diag and L.lambda_max, which the coarsening does not
    // read: it runs on another core beside the coarsening of the same level,
    // a piece long enough for a sleeping worker to take (row loops alone are
    // not, at 35k rows). Both are the same computations as one after the
    // other, so the hierarchy is bit for bit the serial one; a failure of the
    // smoother is reported first, as it was when it ran first.
    const int level = int(levels_.size()) - 1;
    tbb::task_group smoother;
    smoother.run([&L, level, this] { prepare_smoother(L, level); });
    bool coarsest = true;
    Csr coarse;
    std::exception_ptr coarsening_error;
    try {
      L.x.assign(n, 0.0);
      L.b.assign(n, 0.0);
      L.r.assign(n, 0.0);
      L.d.assign(n, 0.0);
      if (n > kCoarsestRows && int(levels_.size()) < kMaxLevels) {
        std::vector<std::uint8_t> strong;
        Index nc = 0;
        const std::vector<Index> agg = aggregate(L.A, strong, nc);
        if (nc > 0 && double(nc) <= kMinCoarsening * double(n)) {
          L.P = smoothed_prolongator(L.A, strong, agg, nc);
          L.R = transpose(L.P);
          coarse = multiply(L.R, multiply(L.A, L.P));
          coarsest = false;
        }
      }
    } catch (...) {
      coarsening_error = std::current_exception();
    }
    smoother.wait();  // L is not touched after this (emplace_back invalidates it)
    if (coarsening_error) std::rethrow_exception(coarsening_error);
    if (coarsest) break;
    levels_.emplace_back();  // invalidates L
    levels_.back().A = std::move(coarse);
  }
  const Level& last = levels_.back();
  if (symmetric)
    coarse_ = make_cholmod_backend(CholeskyOrdering::Amd);
  else
    coarse_ = make_umfpack_backend();
  const Eigen::SparseMatrix<double> Ac = to_eigen(last.A);
  try {
    coarse_->analyze(Ac);
    coarse_->factorize(Ac);
  } catch (const SolverError& e) {
    throw SolverError(std::string("multigrid coarsest level (") + std::to_string(last.A.rows) +
                      " rows): " + e.what());
  }
}

void Multigrid::apply(const double* r, double* z) const {
  const Level& top = levels_[0];
  std::copy_n(r, top.A.rows, top.b.data());
  cycle(0);
  std::copy_n(top.x.data(), top.A.rows, z);
}

double Multigrid::operator_complexity() const {
  double s = 0.0;
  for (const Level& L : levels_) s += double(L.A.nnz);
  return levels_.empty() ? 0.0 : s / double(levels_[0].A.nnz);
}

void Multigrid::prepare_smoother(Level& L, int level) {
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
  const double estimate =
      power_estimate(n, [&](const double* v, Index i) { return row_dot(L.A, i, v) * L.inv_diag[i]; });
  L.lambda_max = std::min(gershgorin, kLambdaSafety * estimate);
  if (!(L.lambda_max > 0.0)) L.lambda_max = gershgorin > 0.0 ? gershgorin : 1.0;
}

std::vector<Index> Multigrid::aggregate(const Csr& A, std::vector<std::uint8_t>& strong, Index& count) {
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

Csr Multigrid::smoothed_prolongator(const Csr& A, const std::vector<std::uint8_t>& strong,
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
  const double rho = std::min(gershgorin, power_estimate(n, [&](const double* v, Index i) {
                                double s = dF[i] * v[i];
                                for (int k = A.ptr[i]; k < A.ptr[i + 1]; ++k)
                                  if (strong[k]) s += A.val[k] * v[A.col[k]];
                                return s / dF[i];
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

void Multigrid::smooth(const Level& L, bool x_is_zero) {
  const Index n = L.A.rows;
  const double lmax = L.lambda_max, lmin = lmax / kChebyshevRatio;
  const double theta = 0.5 * (lmax + lmin), delta = 0.5 * (lmax - lmin);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  double* x = L.x.data();
  double* d = L.d.data();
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
      // The residual reads x everywhere, so x is updated in a pass of its
      // own after it; d's update needs only the row's own residual and is
      // made in the residual's pass (the same expression as through a
      // residual array, so the same bits, with one pass over memory less).
      parallel_rows(n, [&](Index i) {
        const double ri = inv[i] * (b[i] - row_dot(L.A, i, x));
        d[i] = c1 * d[i] + c2 * ri;
      });
      rho = rho_new;
    }
    parallel_rows(n, [&](Index i) { x[i] += d[i]; });
  }
}

void Multigrid::cycle(std::size_t l) const {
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

}  // namespace hquad::sparse_solver_internal
