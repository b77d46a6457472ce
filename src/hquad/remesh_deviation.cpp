#include "hquad/remesh_deviation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hquad/errors.h"
#include "hquad/postprocess/surface_deviation.h"
#include "hquad/remesh_spacing.h"

namespace hquad::remesh_detail {
namespace {

// The sizing field grows by at most this much per unit of length, so a
// refined patch blends into its surroundings over a few spacings (a jump
// gives stopped lines but uses more vertices than it saves).
constexpr double kGrading = 0.3;

// A deviation goes as h^2 times curvature: h times sqrt(bound / distance)
// brings it to the bound; 0.85 of it leaves a margin for where the net
// falls, and one round shrinks h at most to 0.35 and at least to 0.8 of
// what it was (a distance just over the bound still moves the net).
constexpr double kMargin = 0.85, kMinFactor = 0.35, kMaxFactor = 0.8;

// The rounds aim at 0.9 of the bound: another dense sample of the same
// surfaces (qmeval's random one) finds maxima up to about 9% above ours on
// the shared meshes (camelhead: 0.2016% against our 0.1839%, a peak near
// its boundary), so an output just inside the bound could be measured
// over it.
constexpr double kSamplingMargin = 0.9;

std::string percent(double fraction) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g%%", 100.0 * fraction);
  return buf;
}

// The spacing the round used at each vertex: its h times the sizing field's
// factors (a sizing field used as given has h as its reference, so this is
// the field itself).
VertexData<double> used_sizing(const TriMesh& m, const RemeshOptions& o, const RemeshResult& r) {
  double reference = 0;
  const std::vector<double> f = sizing_factors(m, o.sizing, &reference);
  VertexData<double> s(m.num_vertices(), r.spacing);
  if (!f.empty())
    for (Index v = 0; v < m.num_vertices(); ++v) s[v] = r.spacing * f[v];
  return s;
}

// Shrinks `s` on the corners of the far faces (by each face's distance),
// then on every vertex within its own spacing of them, then grades it.
void refine_sizing(const TriMesh& m, const SurfaceDeviation& d, double bound, VertexData<double>& s) {
  std::vector<double> factor(m.num_vertices(), 1.0);
  for (std::size_t k = 0; k < d.far_input_faces.size(); ++k) {
    const double f = std::clamp(kMargin * std::sqrt(bound / d.far_distances[k]), kMinFactor, kMaxFactor);
    for (Index v : m.triangle(d.far_input_faces[k])) factor[v] = std::min(factor[v], f);
  }
  // Spread each factor over the vertices within the spacing (along edges),
  // so the whole patch the net spans there gets finer, not one input ring.
  std::vector<double> reach(m.num_vertices(), -1.0);
  std::vector<Index> queue;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (factor[v] < 1.0) {
      reach[v] = s[v];
      queue.push_back(v);
    }
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index v = queue[k];
    m.for_each_neighbour(v, [&](Index w) {
      const double left = reach[v] - (m.position(w) - m.position(v)).norm();
      if (left <= 0) return;
      if (factor[v] < factor[w] || left > reach[w] + 1e-12 * s[v]) {
        if (factor[v] < factor[w]) factor[w] = factor[v];
        if (left > reach[w]) {
          reach[w] = left;
          queue.push_back(w);
        }
      }
    });
  }
  for (Index v = 0; v < m.num_vertices(); ++v) s[v] *= factor[v];
  // Grading: s(w) <= s(v) + kGrading |vw|, by sweeps in vertex order (a
  // fixed order, so the result is the same on every run).
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool changed = false;
    for (Index v = 0; v < m.num_vertices(); ++v)
      m.for_each_neighbour(v, [&](Index w) {
        const double cap = s[v] + kGrading * (m.position(w) - m.position(v)).norm();
        if (s[w] > cap) {
          s[w] = cap;
          changed = true;
        }
      });
    if (!changed) break;
  }
}

}  // namespace

RemeshResult remesh_within_deviation(const PreparedMesh& input, const RemeshOptions& options,
                                     const std::function<RemeshResult(const RemeshOptions&)>& once) {
  const TriMesh& m = input.mesh;
  const double diag = m.bbox_diagonal();
  const double bound = kSamplingMargin * options.max_deviation * diag;
  RemeshOptions o = options;
  std::size_t budget = options.max_vertices;
  SurfaceDeviationOptions so;
  so.samples = options.deviation_samples;
  so.far_distance = bound;
  for (int round = 1;; ++round) {
    RemeshResult r = once(o);
    const SurfaceDeviation d = measure_surface_deviation(m, r.mesh, so);
    r.deviation_input_to_output = d.input_to_output / diag;
    r.deviation_output_to_input = d.output_to_input / diag;
    r.deviation_rounds = round;
    if (o.progress)
      o.progress("deviation", 0,
                 "round " + std::to_string(round) + ": " + std::to_string(r.mesh.num_vertices()) +
                     " vertices, input to output " + percent(r.deviation_input_to_output) +
                     ", output to input " + percent(r.deviation_output_to_input) +
                     " of the diagonal (bound " + percent(options.max_deviation) + ")");
    if (d.input_to_output <= bound && d.output_to_input <= bound) return r;
    if (budget == 0)
      budget = 10 * (options.spacing > 0 || (!options.sizing.empty() && options.target_vertices == 0)
                         ? r.mesh.num_vertices()
                         : options.target_vertices);
    const double reached = std::max(r.deviation_input_to_output, r.deviation_output_to_input);
    const std::string what = "the deviation bound " + percent(options.max_deviation) +
                             " of the diagonal was not met: after " + std::to_string(round) +
                             " rounds the output (" + std::to_string(r.mesh.num_vertices()) +
                             " vertices) strays " + percent(reached);
    if (r.mesh.num_vertices() > budget)
      throw OptionError(what + ", and it has more vertices than the budget of " + std::to_string(budget) +
                        " (raise --max-vertices or loosen --max-deviation)");
    if (round >= options.max_deviation_rounds) {
      // Within the bound itself (short of the sampling margin): kept.
      if (d.input_to_output <= options.max_deviation * diag &&
          d.output_to_input <= options.max_deviation * diag)
        return r;
      throw OptionError(what + " (the rounds ran out at " + std::to_string(options.max_deviation_rounds) +
                        "; loosen --max-deviation)");
    }
    VertexData<double> s = used_sizing(m, o, r);
    refine_sizing(m, d, bound, s);
    o.sizing = std::move(s);
    o.spacing = 0;
    o.target_vertices = 0;  // the field as it is: the bound sets the count now
  }
}

}  // namespace hquad::remesh_detail
