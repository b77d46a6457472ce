// Remeshing with many boundary loops (issue 12): the same surface with 0, 10
// and 38 holes cut into it, so the cost a boundary loop adds shows as the
// difference. Counters: attempts, fold refinements, per-stage seconds and
// microseconds per input vertex. A case whose remesh fails is reported as
// an error with the message, not skipped silently.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "hquad/errors.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/remesh.h"
#include "shapes.h"

using namespace hquad;

namespace {

const PreparedMesh& holed(int shape, int holes) {
  static std::map<std::pair<int, int>, PreparedMesh> cache;
  const auto key = std::make_pair(shape, holes);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  // 0: a sphere of 24k vertices (holes of about the output spacing);
  // 1: a cube of 29k vertices with sharp edges (holes at its corners, then
  // the centres of its sides, where the automatic constraints put extrema).
  const shapes::Shape base = shape == 0 ? shapes::uv_sphere(140, 175) : shapes::box(70);
  return cache.emplace(key, prepare_mesh(shapes::with_holes(base, holes, shape == 0 ? 0.015 : 0.01).poly()))
      .first->second;
}

void BM_RemeshWithHoles(benchmark::State& state) {
  const PreparedMesh& pm = holed(int(state.range(0)), int(state.range(1)));
  const VertexConstraints c = auto_constraints(pm.mesh).constraints;
  RemeshOptions o;
  RemeshResult r;
  for (auto _ : state) {
    try {
      r = remesh(pm, c, o);
    } catch (const Error& e) {
      state.SkipWithError(e.what());
      return;
    }
    benchmark::DoNotOptimize(r.mesh.positions.data());
  }
  state.counters["boundary_loops"] = double(pm.mesh.boundary_loops().size());
  state.counters["input_vertices"] = pm.mesh.num_vertices();
  state.counters["output_vertices"] = double(r.mesh.num_vertices());
  state.counters["attempts"] = r.attempts;
  state.counters["fold_refinements"] = double(r.fold_refinements);
  state.counters["boundary_refinements"] = double(r.boundary_refinements);
  state.counters["inverted_after"] = double(r.repair.after.inverted.size());
  double total = 0;
  for (const auto& [stage, s] : r.stage_seconds) {
    state.counters[stage + "_s"] = s;
    total += s;
  }
  state.counters["us_per_input_vertex"] = 1e6 * total / pm.mesh.num_vertices();
}

}  // namespace

BENCHMARK(BM_RemeshWithHoles)
    ->ArgNames({"shape", "holes"})
    ->ArgsProduct({{0, 1}, {0, 10, 38}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

BENCHMARK_MAIN();
