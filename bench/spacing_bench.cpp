// Spacing stage benchmarks (paper section 5.3): curvature estimation, the
// sampling distance functions h1/h2 from a precomputed curvature, and both
// together (what compute_spacing does with alpha > 0), on generated tori of
// about 10k, 100k and 1M vertices (n x n, major radius 2, minor 0.7). The field
// is a height function u = x + 0.3 z (its gradient computed once); two critical
// vertices get the smaller spacing. Mesh and gradient generation are outside
// every timed region.
//
//   ./spacing_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "hquad/field/gradient.h"
#include "hquad/spacing/curvature.h"
#include "hquad/spacing/spacing_field.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Torus sides: n x n vertices.
constexpr int kSides[] = {100, 316, 1000};

struct Problem {
  TriMesh mesh;
  GradientField g;
  std::vector<Index> critical;
  CurvatureField curvature;
  SpacingOptions options;
};

const Problem& problem(int size) {
  static std::map<int, std::unique_ptr<Problem>> cache;
  auto& p = cache[size];
  if (!p) {
    const int n = kSides[size];
    p = std::make_unique<Problem>();
    p->mesh = shapes::torus(n, n).mesh();
    VertexData<double> u(p->mesh.num_vertices());
    for (Index v = 0; v < p->mesh.num_vertices(); ++v) u[v] = p->mesh.position(v).x() + 0.3 * p->mesh.position(v).z();
    p->g = compute_gradient(p->mesh, u);
    p->critical = {0, Index((n / 2) * n + n / 2)};
    p->curvature = estimate_curvature(p->mesh);
    // About 4 output edges per input edge length ~ the torus circumference / n.
    p->options.h = 4.0 * 2.0 * M_PI * 2.0 / n;
    p->options.alpha = 5.0;
  }
  return *p;
}

void set_counters(benchmark::State& state, const Problem& p) {
  state.counters["vertices"] = p.mesh.num_vertices();
  state.SetItemsProcessed(int64_t(state.iterations()) * p.mesh.num_vertices());
}

void BM_EstimateCurvature(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(estimate_curvature(p.mesh));
  set_counters(state, p);
}

void BM_SpacingFromCurvature(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  for (auto _ : state)
    benchmark::DoNotOptimize(compute_spacing(p.mesh, p.curvature, p.g.g1, p.g.g2, p.critical, p.options));
  set_counters(state, p);
}

void BM_ComputeSpacing(benchmark::State& state) {
  const Problem& p = problem(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(compute_spacing(p.mesh, p.g.g1, p.g.g2, p.critical, p.options));
  set_counters(state, p);
}

}  // namespace

BENCHMARK(BM_EstimateCurvature)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SpacingFromCurvature)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ComputeSpacing)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
