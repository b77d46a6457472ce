// Harmonic field stage benchmarks: Laplacian assembly, factorisation, solve,
// gradient and critical-point classification on generated tori of about 10k,
// 100k and 1M vertices with two loop constraints (two meridian rings) or two
// point constraints. Mesh generation is outside every timed region.
//
//   ./field_bench --benchmark_filter='Field/2/' --benchmark_repetitions=3
//
// BM_Field reports, per run, the phase times of one end-to-end field (assembly
// + analyse + factor + solve + gradient) as counters and `peak_MiB`, the peak
// resident set size of the process during the field computation (the peak is
// reset to the current RSS, mesh included, just before it, via
// /proc/self/clear_refs), and `mesh_MiB`, the RSS before it.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "hquad/field/critical_points.h"
#include "hquad/field/gradient.h"
#include "hquad/field/harmonic.h"
#include "hquad/field/laplacian.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Torus sizes: n x n vertices.
constexpr int kSides[] = {100, 316, 1000};

struct Problem {
  TriMesh mesh;
  VertexConstraints loops, points;
};

const Problem& problem(int size) {
  static std::map<int, std::unique_ptr<Problem>> cache;
  auto& p = cache[size];
  if (!p) {
    const int n = kSides[size];
    p = std::make_unique<Problem>();
    p->mesh = shapes::torus(n, n).mesh();
    for (int j = 0; j < n; ++j) {  // meridian rings i = 0 and i = n/2
      p->loops.vertices.push_back(Index(j));
      p->loops.values.push_back(0.0);
      p->loops.vertices.push_back(Index((n / 2) * n + j));
      p->loops.values.push_back(1.0);
    }
    p->points = {{0, Index((n / 2) * n + n / 2)}, {0.0, 1.0}};
  }
  return *p;
}

HarmonicOptions options_for(int solver, int weights) {
  HarmonicOptions o;
  o.weights = weights == 0 ? LaplacianWeights::Cotan : LaplacianWeights::MeanValue;
  switch (solver) {
    case 0: o.solver = HarmonicSolverKind::Direct; o.ordering = CholeskyOrdering::Metis; break;
    case 1: o.solver = HarmonicSolverKind::Direct; o.ordering = CholeskyOrdering::Amd; break;
    case 2: o.solver = HarmonicSolverKind::Direct; o.ordering = CholeskyOrdering::Default; break;
    case 3: o.solver = HarmonicSolverKind::Iterative; break;
    default: o.solver = HarmonicSolverKind::Auto; break;
  }
  return o;
}

const char* solver_name(int solver) {
  static const char* names[] = {"direct-metis", "direct-amd", "direct-default", "amg", "auto"};
  return names[solver];
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Linux: VmRSS / VmHWM in MiB from /proc/self/status.
double status_mib(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.compare(0, k.size(), k) == 0) return std::stod(line.substr(k.size())) / 1024.0;
  return 0.0;
}

void reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (f) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

const VertexConstraints& constraints(const Problem& p, int kind) { return kind == 0 ? p.loops : p.points; }

// End to end: Laplacian + reduced system, analyse, factor, solve, gradient.
// Args: size (0..2), solver (see solver_name), weights (0 cotan, 1 mean-value),
// constraints (0 loops, 1 points).
void BM_Field(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  const HarmonicOptions o = options_for(int(state.range(1)), int(state.range(2)));
  const VertexConstraints& c = constraints(p, int(state.range(3)));
  const bool direct = state.range(1) <= 2;
  state.SetLabel(std::string(state.range(2) && direct ? "direct-umfpack" : solver_name(int(state.range(1)))) +
                 (state.range(2) ? " mean-value" : " cotan") + (state.range(3) ? " points" : " loops"));
  double assembly = 0, analyse = 0, factor = 0, solve = 0, gradient = 0, peak = 0, mesh = 0;
  int iterations = 0, levels = 0;
  double complexity = 0;
  double fill = 0;
  for (auto _ : state) {
    mesh = status_mib("VmRSS");
    reset_peak_rss();
    std::chrono::steady_clock::time_point t0;
    {
      HarmonicSolver solver(p.mesh, c.vertices, o);
      t0 = std::chrono::steady_clock::now();
      const VertexData<double> u = solver.solve(c.values);
      solve = seconds(t0);
      t0 = std::chrono::steady_clock::now();
      const GradientField g = compute_gradient(p.mesh, u);
      gradient = seconds(t0);
      benchmark::DoNotOptimize(g.g1.data());
      assembly = solver.setup_times().assembly;
      analyse = solver.setup_times().analysis;
      factor = solver.setup_times().factorization;
      iterations = solver.linear_solver().last_stats().iterations;
      levels = solver.linear_solver().multigrid_levels();
      complexity = solver.linear_solver().operator_complexity();
      fill = solver.linear_solver().factor_nonzeros();
      peak = status_mib("VmHWM");
    }
  }
  state.counters["V"] = double(p.mesh.num_vertices());
  state.counters["assembly_s"] = assembly;
  state.counters["analyse_s"] = analyse;
  state.counters["factor_s"] = factor;
  state.counters["solve_s"] = solve;
  state.counters["gradient_s"] = gradient;
  state.counters["total_s"] = assembly + analyse + factor + solve + gradient;
  state.counters["mesh_MiB"] = mesh;
  state.counters["peak_MiB"] = peak;
  state.counters["cg_iterations"] = iterations;
  state.counters["mg_levels"] = levels;
  state.counters["op_complexity"] = complexity;
  state.counters["L_nnz_M"] = fill / 1e6;
}

void field_args(benchmark::internal::Benchmark* b) {
  for (int size = 0; size < 3; ++size)
    for (int solver : {0, 1, 3, 4}) {
      b->Args({size, solver, 0, 0});
      if (solver == 3 || solver == 4) b->Args({size, solver, 0, 1});
    }
  for (int size = 0; size < 3; ++size) {
    if (size < 2) b->Args({size, 0, 1, 0});  // UMFPACK: 10k, 100k only
    b->Args({size, 3, 1, 0});
  }
  b->Args({2, 2, 0, 0});  // CHOLMOD's default ordering strategy, for reference
}
BENCHMARK(BM_Field)->Apply(field_args)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

void BM_Laplacian(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  LaplacianOptions o;
  o.weights = state.range(1) ? LaplacianWeights::MeanValue : LaplacianWeights::Cotan;
  for (auto _ : state) {
    const Eigen::SparseMatrix<double> L = laplacian(p.mesh, o);
    benchmark::DoNotOptimize(L.valuePtr());
  }
  state.counters["V"] = double(p.mesh.num_vertices());
}
BENCHMARK(BM_Laplacian)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// Solve only: the reuse path (new constraint values, same factorisation).
void BM_Resolve(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  const HarmonicOptions o = options_for(int(state.range(1)), 0);
  HarmonicSolver solver(p.mesh, p.loops.vertices, o);
  std::vector<double> values = p.loops.values;
  for (auto _ : state) {
    for (double& v : values) v = 1.0 - v;
    const VertexData<double> u = solver.solve(values);
    benchmark::DoNotOptimize(u.data());
  }
  state.SetLabel(solver_name(int(state.range(1))));
  state.counters["V"] = double(p.mesh.num_vertices());
}
BENCHMARK(BM_Resolve)->ArgsProduct({{0, 1, 2}, {0, 3}})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Gradient(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  const VertexData<double> u = HarmonicSolver(p.mesh, p.points.vertices).solve(p.points.values);
  for (auto _ : state) {
    const GradientField g = compute_gradient(p.mesh, u);
    benchmark::DoNotOptimize(g.g1.data());
  }
  state.counters["V"] = double(p.mesh.num_vertices());
}
BENCHMARK(BM_Gradient)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Critical points of a point-constrained field (1 min, 1 max, 2 saddles) and
// of a loop-constrained one (two large plateaus, no critical points).
void BM_Classify(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  const VertexConstraints& c = constraints(p, int(state.range(1)));
  const VertexData<double> u = HarmonicSolver(p.mesh, c.vertices).solve(c.values);
  Index saddles = 0;
  bool ok = false;
  for (auto _ : state) {
    const CriticalPoints cp = classify_critical_points(p.mesh, u);
    saddles = cp.total.saddles;
    ok = cp.morse_ok;
  }
  state.SetLabel(state.range(1) ? "points" : "loops");
  state.counters["V"] = double(p.mesh.num_vertices());
  state.counters["saddles"] = saddles;
  state.counters["morse_ok"] = ok;
}
BENCHMARK(BM_Classify)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
