#pragma once
// Harmonic scalar fields with Dirichlet constraints (paper section 4.1,
// eqs. 1-8), and the Poisson variant L u = f used by the semi-automatic
// constraints of section 7.1.
#include <functional>
#include <memory>
#include <vector>

#include "hquad/field/laplacian.h"
#include "hquad/field/sparse_solver.h"
#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

/// Dirichlet constraints in prepared-mesh vertex ids: u(vertices[k]) = values[k].
struct VertexConstraints {
  std::vector<Index> vertices;
  std::vector<double> values;
};

/// Which linear solver the harmonic field uses.
enum class HarmonicSolverKind {
  /// Direct below `iterative_threshold` free vertices, multigrid-preconditioned
  /// iteration at and above it (see docs/PERFORMANCE.md for the crossover).
  Auto,
  /// Always factorise: CHOLMOD (cotan) or UMFPACK (mean-value). Exact to
  /// rounding; time and memory grow faster than linearly.
  Direct,
  /// Always iterate: AMG-preconditioned CG (cotan) or BiCGSTAB (mean-value),
  /// to `tolerance`.
  Iterative,
};

struct HarmonicOptions {
  /// Laplacian edge weights (section 4.1 / 9.3). Default: Cotan.
  LaplacianWeights weights = LaplacianWeights::Cotan;
  /// Solver selection. Default: Auto.
  HarmonicSolverKind solver = HarmonicSolverKind::Auto;
  /// Auto switches to the iterative solver at this many free (unconstrained)
  /// vertices. Default 20000: the multigrid is 3-5x faster from 10k vertices
  /// on, but below this size the direct solve takes under 0.1 s and needs no
  /// convergence (docs/PERFORMANCE.md).
  Index iterative_threshold = 20000;
  /// Iterative solver stops at ||b - A u|| <= tolerance * ||b|| on the
  /// reduced system. Dimensionless, in (0, 1). Default 1e-12, which leaves u
  /// within about 1e-12 of the constraint range of the direct solution on
  /// 100k-1M vertex meshes (about 20 multigrid-CG iterations).
  double tolerance = 1e-12;
  /// The iterative solver stops after this many iterations. Default 500.
  int max_iterations = 500;
  /// When the iterative solve does not converge (or its multigrid setup
  /// fails), solve again by component instead of throwing SolverError: all
  /// components under `iterative_threshold` free vertices together by the
  /// direct method, each larger one iterated alone and factorised where that
  /// fails too (raw scans of many tiny, badly shaped pieces). Solves that
  /// converge are unchanged. Default true.
  bool direct_fallback = true;
  /// CHOLMOD fill-reducing ordering for the direct cotan solve. Default: Amd.
  CholeskyOrdering ordering = CholeskyOrdering::Amd;
};

/// The factorised reduced system A_FF u_F = f_F - A_FC c of one mesh and one
/// fixed set C of constrained vertices (F = the other vertices with faces):
/// built and factorised once in the constructor; every solve() with new values
/// (or a new right-hand side) reuses the numeric factorisation (or multigrid
/// hierarchy) and only back-substitutes (or iterates).
/// The mesh must outlive the solver. solve() is const but not thread-safe.
class HarmonicSolver {
 public:
  /// `constrained_vertices` may repeat a vertex (it is then constrained once;
  /// solve() checks that the repeated values agree).
  /// Throws ConstraintError when a vertex id is out of range or a connected
  /// component has no constrained vertex (its field would be undetermined),
  /// OptionError for bad options, SolverError when the factorisation fails.
  HarmonicSolver(const TriMesh& mesh, std::vector<Index> constrained_vertices, const HarmonicOptions& options = {});
  ~HarmonicSolver();
  HarmonicSolver(HarmonicSolver&&) noexcept;
  HarmonicSolver& operator=(HarmonicSolver&&) noexcept;

  /// The harmonic field: (L u)_i = 0 at every free vertex, u = values[k] at
  /// constrained_vertices[k] (values parallel to the constructor's list).
  /// Unconstrained vertices without faces get 0; a constrained vertex without
  /// faces gets its value. Throws ConstraintError for a wrong number of
  /// values, a non-finite value, or one vertex given two different values.
  VertexData<double> solve(const std::vector<double>& values) const;
  /// Poisson variant: (L u)_i = rhs[i] at every free vertex i, with L =
  /// laplacian(mesh, {weights}) (so the paper's Delta u = -L u equals -rhs[i]
  /// there; rhs is in the units of L u, i.e. not divided by vertex areas).
  /// rhs has one entry per mesh vertex; entries at constrained vertices are
  /// ignored. Throws as solve(values), and ConstraintError for a wrong size.
  VertexData<double> solve(const std::vector<double>& values, const VertexData<double>& rhs) const;
  /// The Poisson variant that may stop before the tolerance: when the
  /// iterated solve (multigrid CG) first reaches `tolerance` (dimensionless,
  /// above HarmonicOptions::tolerance), `accept` is asked with that field (all
  /// vertices, as solve() returns it); true returns it, false goes on to the
  /// field solve(values, rhs) gives, bit for bit. Direct, BiCGSTAB and
  /// fallback solves never stop early. `*stopped` (optional) says whether it did.
  VertexData<double> solve_until(const std::vector<double>& values, const VertexData<double>& rhs,
                                 double tolerance, const std::function<bool(const VertexData<double>&)>& accept,
                                 bool* stopped = nullptr) const;

  const TriMesh& mesh() const { return *mesh_; }
  const HarmonicOptions& options() const { return options_; }
  /// Number of distinct constrained and of free (solved-for) vertices.
  Index num_constrained() const;
  Index num_free() const;
  /// The linear solver (method, counters: num_factorizations() stays 1 over
  /// any number of solve() calls; last_stats() of the latest solve).
  const SparseSolver& linear_solver() const;
  /// Wall-clock seconds of the constructor's phases (for benchmarks).
  struct SetupTimes {
    double assembly = 0.0;  ///< Laplacian and reduced system
    double analysis = 0.0;  ///< symbolic factorisation (0 for iterative)
    double factorization = 0.0;
  };
  const SetupTimes& setup_times() const;
  /// Components solved by the direct method because the iterative solve did
  /// not converge (HarmonicOptions::direct_fallback); 0 when it converged.
  Index fallback_direct_components() const;

 private:
  struct Impl;
  const TriMesh* mesh_;
  HarmonicOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// One-call harmonic field (section 4.1) on every component of the mesh.
/// Throws ConstraintError, naming the component ("component 2 (1234 vertices,
/// e.g. vertex 17) has ...") or the vertex, when a component has no constraint
/// or fewer than two distinct constraint values, a vertex id is out of range,
/// one vertex gets two different values, or vertices and values differ in
/// length; OptionError / SolverError as HarmonicSolver. Vertices with no faces
/// get 0 (or their constraint value).
VertexData<double> solve_harmonic(const TriMesh& mesh, const VertexConstraints& constraints,
                                  const HarmonicOptions& options = {});

}  // namespace hquad
