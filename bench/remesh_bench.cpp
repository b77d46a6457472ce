// End-to-end remeshing benchmark: all stages on generated meshes, with the
// per-stage times and the peak memory as counters.
#include <benchmark/benchmark.h>
#include <cmath>
#include <map>
#include <sys/resource.h>

#include "hquad/field/resolve_constraints.h"
#include "hquad/remesh.h"
#include "shapes.h"

using namespace hquad;

namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// Sizes, attempts and per-stage seconds of the last run as counters.
void report(benchmark::State& state, const PreparedMesh& pm, const RemeshResult& r) {
  state.counters["input_vertices"] = pm.mesh.num_vertices();
  state.counters["output_vertices"] = double(r.mesh.num_vertices());
  state.counters["attempts"] = r.attempts;
  for (const auto& [stage, s] : r.stage_seconds) state.counters[stage + "_s"] = s;
}

const PreparedMesh& bumpy_torus(int n) {
  static std::map<int, PreparedMesh> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  // A torus with a bump pattern, so the field has some structure.
  auto s = shapes::torus(n, n / 2, 2.0, 0.7);
  for (Vec3& p : s.positions) p *= 1.0 + 0.05 * std::sin(3 * std::atan2(p.y(), p.x()));
  return cache.emplace(n, prepare_mesh(s.poly())).first->second;
}

void BM_Remesh(benchmark::State& state) {
  const PreparedMesh& pm = bumpy_torus(int(state.range(0)));
  const VertexConstraints c = diameter_constraints(pm.mesh);
  RemeshOptions o;
  o.target_vertices = std::size_t(state.range(1));
  RemeshResult r;
  for (auto _ : state) {
    r = remesh(pm, c, o);
    benchmark::DoNotOptimize(r.mesh.positions.data());
  }
  report(state, pm, r);
  state.counters["peak_MiB"] = peak_rss_mib();
}

const PreparedMesh& noisy_box(int n) {
  static std::map<int, PreparedMesh> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  return cache.emplace(n, prepare_mesh(shapes::box(n, 1.0, 0.05, 1).poly())).first->second;
}

// Sharp features and the conforming post-process on a cube with bumpy sides
// (12 feature chains, 8 corners): arg 1 = 1 adds --conforming.
void BM_RemeshFeatures(benchmark::State& state) {
  const PreparedMesh& pm = noisy_box(int(state.range(0)));
  const VertexConstraints c = diameter_constraints(pm.mesh);
  RemeshOptions o;
  o.target_vertices = 5000;
  o.conforming = state.range(1) != 0;
  RemeshResult r;
  for (auto _ : state) {
    r = remesh(pm, c, o);
    benchmark::DoNotOptimize(r.mesh.positions.data());
  }
  report(state, pm, r);
  if (o.conforming) state.counters["quad_fraction"] = r.conform.quad_fraction();
  state.counters["peak_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK(BM_RemeshFeatures)->Args({80, 0})->Args({80, 1})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// ~40k input vertices to 5000, and ~1M to 20000 (issue 3's speed targets).
BENCHMARK(BM_Remesh)->Args({284, 5000})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Remesh)->Args({1414, 20000})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
