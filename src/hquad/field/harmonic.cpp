#include "hquad/field/harmonic.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "hquad/errors.h"

namespace hquad {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// Smallest vertex id of each component, to name it in messages.
std::vector<Index> first_vertex_of_components(const TriMesh& mesh) {
  std::vector<Index> first(mesh.num_components(), kInvalid);
  for (Index v = mesh.num_vertices(); v-- > 0;) {
    const Index c = mesh.vertex_component(v);
    if (c != kInvalid) first[c] = v;
  }
  return first;
}

std::string component_name(const TriMesh& mesh, Index c, Index example_vertex) {
  return "component " + std::to_string(c) + " (" + std::to_string(mesh.components()[c].vertices) +
         " vertices, e.g. vertex " + std::to_string(example_vertex) + ")";
}

void check_vertex_ids(const TriMesh& mesh, const std::vector<Index>& vertices) {
  for (std::size_t k = 0; k < vertices.size(); ++k)
    if (vertices[k] >= mesh.num_vertices())
      throw ConstraintError("constraint " + std::to_string(k) + ": vertex " + std::to_string(vertices[k]) +
                            " is out of range (the mesh has " + std::to_string(mesh.num_vertices()) +
                            " vertices)");
}

void check_options(const HarmonicOptions& o) {
  if (o.weights != LaplacianWeights::Cotan && o.weights != LaplacianWeights::MeanValue)
    throw OptionError("harmonic field: unknown Laplacian weights");
  if (o.solver != HarmonicSolverKind::Auto && o.solver != HarmonicSolverKind::Direct &&
      o.solver != HarmonicSolverKind::Iterative)
    throw OptionError("harmonic field: unknown solver kind");
  if (!(o.tolerance > 0.0 && o.tolerance < 1.0))
    throw OptionError("harmonic field: tolerance must be in (0, 1), got " + number(o.tolerance));
  if (o.max_iterations <= 0)
    throw OptionError("harmonic field: max_iterations must be positive, got " + std::to_string(o.max_iterations));
}

}  // namespace

namespace {

// One block of the reduced system, solved on its own after the iterative
// solve of the whole system failed: components are not coupled, so the
// system splits into one block per component.
struct FallbackPart {
  std::vector<Index> slots;      // its free slots (rows of the whole reduced system), ascending
  Eigen::SparseMatrix<double> A;  // its block, kept for a direct retry
  std::unique_ptr<SparseSolver> solver;
  bool direct = false;
  Index components = 0;
};

}  // namespace

struct HarmonicSolver::Impl {
  Index num_entries = 0;              // length of the constructor's list
  std::vector<Index> constrained;     // distinct constrained vertices, ascending
  std::vector<Index> entry_slot;      // constructor entry k -> slot in `constrained`
  std::vector<Index> free_vertices;   // free slot -> vertex
  VertexData<Index> free_index;       // vertex -> free slot or kInvalid
  Eigen::SparseMatrix<double> A_fc;   // L restricted to free rows, constrained columns
  SparseSolver solver;
  SetupTimes times;
  // Empty until the iterative solve (or its setup) fails; then every solve
  // goes through these parts.
  std::vector<FallbackPart> parts;
  explicit Impl(const SparseSolverOptions& o) : solver(o) {}
};

namespace {

SparseSolverOptions direct_options(const HarmonicOptions& o) {
  SparseSolverOptions so;
  so.method = o.weights == LaplacianWeights::Cotan ? SparseSolverMethod::Cholesky : SparseSolverMethod::LU;
  so.ordering = o.ordering;
  return so;
}

void make_direct(FallbackPart& part, const HarmonicOptions& o) {
  part.solver = std::make_unique<SparseSolver>(direct_options(o));
  part.solver->compute(part.A);
  part.direct = true;
}

// Splits the reduced system by component: every component under the
// iterative threshold into one direct block (cheap, and immune to what makes
// many tiny, badly shaped pieces stall a multigrid), each larger component
// into a block of its own, iterated alone and factorised where that fails.
std::vector<FallbackPart> make_fallback_parts(const TriMesh& mesh, const HarmonicOptions& o,
                                              const std::vector<Index>& free_vertices,
                                              const std::vector<Index>& constrained, const SparseSolverOptions& iterative) {
  const Index nc = mesh.num_components();
  std::vector<Index> free_count(nc, 0);
  for (Index v : free_vertices) ++free_count[mesh.vertex_component(v)];
  std::vector<Index> part_of(nc, kInvalid);
  std::vector<FallbackPart> parts(1);  // part 0: the small components
  for (Index c = 0; c < nc; ++c) {
    if (free_count[c] == 0) continue;
    if (free_count[c] < o.iterative_threshold) {
      part_of[c] = 0;
      ++parts[0].components;
    } else {
      part_of[c] = Index(parts.size());
      parts.emplace_back();
      parts.back().components = 1;
    }
  }
  const Index nv = mesh.num_vertices();
  VertexData<Index> cons_index(nv, kInvalid);
  for (Index s = 0; s < constrained.size(); ++s) cons_index[constrained[s]] = s;
  for (Index f = 0; f < free_vertices.size(); ++f) parts[part_of[mesh.vertex_component(free_vertices[f])]].slots.push_back(f);
  LaplacianOptions lo;
  lo.weights = o.weights;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    FallbackPart& part = parts[p];
    if (part.slots.empty()) continue;
    VertexData<Index> local(nv, kInvalid);
    for (Index k = 0; k < part.slots.size(); ++k) local[free_vertices[part.slots[k]]] = k;
    part.A = laplacian_blocks(mesh, local, cons_index, lo).free_free;
    if (p == 0) {
      make_direct(part, o);
      continue;
    }
    try {
      part.solver = std::make_unique<SparseSolver>(iterative);
      part.solver->compute(part.A);
    } catch (const SolverError&) {
      make_direct(part, o);
    }
  }
  return parts;
}

Eigen::VectorXd solve_parts(std::vector<FallbackPart>& parts, const Eigen::VectorXd& b, const HarmonicOptions& o) {
  Eigen::VectorXd x(b.size());
  for (FallbackPart& part : parts) {
    if (part.slots.empty()) continue;
    Eigen::VectorXd bp(Eigen::Index(part.slots.size()));
    for (Index k = 0; k < part.slots.size(); ++k) bp[k] = b[part.slots[k]];
    Eigen::VectorXd xp;
    try {
      xp = part.solver->solve(bp);
    } catch (const SolverError&) {
      if (part.direct) throw;
      make_direct(part, o);  // a large component that does not converge alone either
      xp = part.solver->solve(bp);
    }
    for (Index k = 0; k < part.slots.size(); ++k) x[part.slots[k]] = xp[k];
  }
  return x;
}

}  // namespace

HarmonicSolver::HarmonicSolver(const TriMesh& mesh, std::vector<Index> constrained_vertices,
                               const HarmonicOptions& options)
    : mesh_(&mesh), options_(options) {
  check_options(options);
  check_vertex_ids(mesh, constrained_vertices);
  const Index nv = mesh.num_vertices();

  // Distinct constrained vertices and each entry's slot among them.
  std::vector<Index> sorted = constrained_vertices;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());

  // Every component needs a constraint, or its field is undetermined (the
  // reduced matrix would be singular).
  std::vector<char> has_constraint(mesh.num_components(), 0);
  for (Index v : sorted)
    if (mesh.vertex_component(v) != kInvalid) has_constraint[mesh.vertex_component(v)] = 1;
  for (Index c = 0; c < mesh.num_components(); ++c)
    if (!has_constraint[c]) {
      const std::vector<Index> first = first_vertex_of_components(mesh);
      throw ConstraintError(component_name(mesh, c, first[c]) +
                            " has no constraint; every connected component needs constrained vertices");
    }

  // Solver choice: direct below the threshold, multigrid iteration above.
  std::vector<char> is_constrained(nv, 0);
  for (Index v : sorted) is_constrained[v] = 1;
  Index num_free = 0;
  for (Index v = 0; v < nv; ++v)
    if (!is_constrained[v] && mesh.vertex_halfedge(v) != kInvalid) ++num_free;
  const bool iterative = options.solver == HarmonicSolverKind::Iterative ||
                         (options.solver == HarmonicSolverKind::Auto && num_free >= options.iterative_threshold);
  const bool cotan = options.weights == LaplacianWeights::Cotan;
  SparseSolverOptions so;
  so.method = iterative ? (cotan ? SparseSolverMethod::AmgCg : SparseSolverMethod::AmgBicgstab)
                        : (cotan ? SparseSolverMethod::Cholesky : SparseSolverMethod::LU);
  so.ordering = options.ordering;
  so.tolerance = options.tolerance;
  so.max_iterations = options.max_iterations;
  impl_ = std::make_unique<Impl>(so);
  Impl& m = *impl_;

  m.num_entries = Index(constrained_vertices.size());
  m.constrained = std::move(sorted);
  m.entry_slot.resize(constrained_vertices.size());
  for (std::size_t k = 0; k < constrained_vertices.size(); ++k)
    m.entry_slot[k] = Index(std::lower_bound(m.constrained.begin(), m.constrained.end(), constrained_vertices[k]) -
                            m.constrained.begin());
  VertexData<Index> cons_index(nv, kInvalid);
  for (Index s = 0; s < m.constrained.size(); ++s) cons_index[m.constrained[s]] = s;
  m.free_index.assign(nv, kInvalid);
  m.free_vertices.reserve(num_free);
  for (Index v = 0; v < nv; ++v)
    if (!is_constrained[v] && mesh.vertex_halfedge(v) != kInvalid) {
      m.free_index[v] = Index(m.free_vertices.size());
      m.free_vertices.push_back(v);
    }

  // The reduced system (paper eq. 8 with the constrained rows eliminated,
  // which keeps it symmetric for cotan weights): A_FF u_F = f_F - A_FC c.
  auto t0 = Clock::now();
  LaplacianOptions lo;
  lo.weights = options.weights;
  LaplacianBlocks blocks = laplacian_blocks(mesh, m.free_index, cons_index, lo);
  m.A_fc.swap(blocks.free_fixed);  // Eigen 3.4's SparseMatrix has no move operations
  m.times.assembly = seconds_since(t0);

  if (num_free > 0) {
    t0 = Clock::now();
    m.solver.analyze(blocks.free_free);
    m.times.analysis = seconds_since(t0);
    t0 = Clock::now();
    try {
      m.solver.factorize(std::move(blocks.free_free));  // the multigrid takes it over without a copy
    } catch (const SolverError&) {
      if (!iterative || !options.direct_fallback) throw;
      m.parts = make_fallback_parts(mesh, options, m.free_vertices, m.constrained, so);
    }
    m.times.factorization = seconds_since(t0);
  }
}

HarmonicSolver::~HarmonicSolver() = default;
HarmonicSolver::HarmonicSolver(HarmonicSolver&&) noexcept = default;
HarmonicSolver& HarmonicSolver::operator=(HarmonicSolver&&) noexcept = default;

Index HarmonicSolver::num_constrained() const { return Index(impl_->constrained.size()); }
Index HarmonicSolver::num_free() const { return Index(impl_->free_vertices.size()); }
const SparseSolver& HarmonicSolver::linear_solver() const { return impl_->solver; }
const HarmonicSolver::SetupTimes& HarmonicSolver::setup_times() const { return impl_->times; }
Index HarmonicSolver::fallback_direct_components() const {
  Index n = 0;
  for (const FallbackPart& p : impl_->parts)
    if (p.direct) n += p.components;
  return n;
}

VertexData<double> HarmonicSolver::solve(const std::vector<double>& values) const {
  return solve(values, VertexData<double>());
}

VertexData<double> HarmonicSolver::solve(const std::vector<double>& values, const VertexData<double>& rhs) const {
  return solve_until(values, rhs, 0.0, nullptr);
}

VertexData<double> HarmonicSolver::solve_until(const std::vector<double>& values, const VertexData<double>& rhs,
                                               double tolerance,
                                               const std::function<bool(const VertexData<double>&)>& accept,
                                               bool* stopped) const {
  if (stopped) *stopped = false;
  Impl& m = *impl_;  // the fallback solvers are made on first need
  const Index nv = mesh_->num_vertices();
  if (values.size() != m.num_entries)
    throw ConstraintError("harmonic field: got " + std::to_string(values.size()) + " constraint values for " +
                          std::to_string(m.num_entries) + " constrained vertices");
  if (!rhs.empty() && rhs.size() != nv)
    throw ConstraintError("harmonic field: right-hand side has " + std::to_string(rhs.size()) +
                          " entries, the mesh " + std::to_string(nv) + " vertices");
  Eigen::VectorXd c(Eigen::Index(m.constrained.size()));
  std::vector<char> assigned(m.constrained.size(), 0);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Index s = m.entry_slot[k];
    const Index v = m.constrained[s];
    if (!std::isfinite(values[k]))
      throw ConstraintError("constraint " + std::to_string(k) + ": vertex " + std::to_string(v) +
                            " has a non-finite value");
    if (assigned[s] && c[s] != values[k])
      throw ConstraintError("vertex " + std::to_string(v) + " is constrained twice, to " + number(c[s]) +
                            " and " + number(values[k]));
    c[s] = values[k];
    assigned[s] = 1;
  }

  VertexData<double> u(nv, 0.0);
  for (Index s = 0; s < m.constrained.size(); ++s) u[m.constrained[s]] = c[s];
  const Index nf = Index(m.free_vertices.size());
  if (nf == 0) return u;
  Eigen::VectorXd b = -(m.A_fc * c);
  if (!rhs.empty())
    for (Index f = 0; f < nf; ++f) b[f] += rhs[m.free_vertices[f]];
  Eigen::VectorXd x;
  if (m.parts.empty()) {
    try {
      if (!accept) {
        x = m.solver.solve(b);
      } else {
        // The iterate as the field solve() would return: free slots to vertices.
        EarlyStop early;
        early.tolerance = tolerance;
        early.accept = [&](const double* xf) {
          VertexData<double> trial = u;
          for (Index f = 0; f < nf; ++f) trial[m.free_vertices[f]] = xf[f];
          return accept(trial);
        };
        x = m.solver.solve_until(b, early);
        if (stopped) *stopped = m.solver.last_stats().stopped_early;
      }
    } catch (const SolverError&) {
      const SparseSolverMethod method = m.solver.options().method;
      const bool iterative = method == SparseSolverMethod::AmgCg || method == SparseSolverMethod::AmgBicgstab;
      if (!iterative || !options_.direct_fallback) throw;
      m.parts = make_fallback_parts(*mesh_, options_, m.free_vertices, m.constrained, m.solver.options());
    }
  }
  if (!m.parts.empty()) x = solve_parts(m.parts, b, options_);
  for (Index f = 0; f < nf; ++f) u[m.free_vertices[f]] = x[f];
  return u;
}

VertexData<double> solve_harmonic(const TriMesh& mesh, const VertexConstraints& constraints,
                                  const HarmonicOptions& options) {
  const std::vector<Index>& vs = constraints.vertices;
  const std::vector<double>& xs = constraints.values;
  if (vs.size() != xs.size())
    throw ConstraintError("harmonic field: " + std::to_string(vs.size()) + " constrained vertices but " +
                          std::to_string(xs.size()) + " values");
  check_vertex_ids(mesh, vs);
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (!std::isfinite(xs[k]))
      throw ConstraintError("constraint " + std::to_string(k) + ": vertex " + std::to_string(vs[k]) +
                            " has a non-finite value");
  // Per component: the range of constraint values. Fewer than two distinct
  // values would give a constant field, with no gradient to trace.
  const Index nc = mesh.num_components();
  std::vector<double> lo(nc, INFINITY), hi(nc, -INFINITY);
  std::vector<Index> count(nc, 0);
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Index c = mesh.vertex_component(vs[k]);
    if (c == kInvalid) continue;  // a vertex without faces takes no part
    lo[c] = std::min(lo[c], xs[k]);
    hi[c] = std::max(hi[c], xs[k]);
    ++count[c];
  }
  const std::vector<Index> first = first_vertex_of_components(mesh);
  for (Index c = 0; c < nc; ++c) {
    if (count[c] == 0)
      throw ConstraintError(component_name(mesh, c, first[c]) +
                            " has no constraint; a harmonic field needs at least two distinct values per component");
    if (!(lo[c] < hi[c]))
      throw ConstraintError(component_name(mesh, c, first[c]) + " has fewer than two distinct constraint values (all " +
                            std::to_string(count[c]) + " are " + number(lo[c]) +
                            "); a harmonic field needs at least two");
  }
  return HarmonicSolver(mesh, vs, options).solve(xs);
}

}  // namespace hquad
