#include "hquad/remesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "hquad/errors.h"
#include "hquad/remesh_attempts.h"
#include "hquad/remesh_deviation.h"
#include "hquad/remesh_option_checks.h"
#include "hquad/remesh_spacing.h"
#include "hquad/vertex_floor.h"

namespace hquad {

namespace {

using namespace remesh_detail;
using Clock = std::chrono::steady_clock;

// The sizing field on the vertices of a refined input, linear over each
// input face as the field u is.
VertexData<double> sizing_on_refined(const TriMesh& input, const RefinedInput& fine, const VertexData<double>& sizing) {
  VertexData<double> out(fine.prepared.mesh.num_vertices());
  for (std::size_t v = 0; v < out.size(); ++v) {
    if (v < sizing.size()) {  // the input's vertices keep their ids
      out[v] = sizing[v];
      continue;
    }
    const auto [f, corner] = fine.vertex_corner[v];
    const Index parent = fine.parent_face[f];
    const Vec3& b = fine.corner_bary[f][std::size_t(corner)];
    out[v] = 0;
    for (int k = 0; k < 3; ++k) out[v] += b[k] * sizing[input.triangle(parent)[k]];
  }
  return out;
}

// The miss of the target count every default run stays within (README).
constexpr double kCountPromise = 0.10;

// The rounds, and once more for a scaled target when the output after the
// post-processes is still off target by more than the tolerance (the rounds
// steer by the extraction's count; joining T-junctions, the repair and kept
// input components change it afterwards). The output nearer the target is
// kept; a second run that fails leaves the first.
RemeshResult remesh_to_target(const PreparedMesh& input, const VertexData<double>& u, const RemeshOptions& options) {
  RemeshResult r = remesh_net(input, u, options);
  if (fixed_spacing(options) || !(options.final_count_tolerance > 0)) return r;
  const double target = double(options.target_vertices);
  const double got = double(r.mesh.num_vertices());
  if (std::abs(got - target) <= options.final_count_tolerance * target || !(got > 0)) return r;
  // A run that needed most of its rounds (topology retries, fold
  // refinements) is a hard surface where a second run mostly doubles the time,
  // unless the first missed the promised band (kCountPromise): at small
  // targets the failed rounds leave the first round's count (octopus at 300:
  // 360, beetle: 520), which no correction ever followed.
  // Quads only has no such exception: its net is twice as coarse, so thin
  // parts use up the rounds more often, and its count must hold all the same.
  if (2 * r.attempts > options.max_attempts && !options.quads_only &&
      std::abs(got - target) <= kCountPromise * target)
    return r;
  RemeshOptions again = options;
  again.target_vertices = std::size_t(std::clamp(std::round(target * target / got), 4.0, 1e8));
  if (again.target_vertices == options.target_vertices) return r;
  try {
    RemeshResult s = remesh_net(input, u, again);
    add_rounds_of(s, r);
    if (std::abs(double(s.mesh.num_vertices()) - target) < std::abs(got - target)) return s;
    r.attempts = s.attempts;
    r.fold_refinements = s.fold_refinements;
    r.boundary_refinements = s.boundary_refinements;
    r.stage_seconds = std::move(s.stage_seconds);
  } catch (const InternalError&) {
    // The first output stands.
  } catch (const OptionError&) {
    // So it does where the scaled target's spacing is refused (larger than
    // the model: beetle at 100, whose first run made 136).
  }
  return r;
}

// One remesh (no deviation bound).
RemeshResult remesh_once(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& given) {
  check_options(given);
  // Quads only splits the conforming mesh: its quads and triangles give a
  // valence-4 or valence-3 centre each, where a pentagon left by a stopped
  // line gives a valence-5 centre beside its valence-3 end; on the shared
  // meshes at 5000 vertices that is a quarter fewer irregular vertices
  // (docs/PERFORMANCE.md).
  RemeshOptions quads_options;
  if (given.quads_only) {
    quads_options = given;
    quads_options.conforming = true;
  }
  const RemeshOptions& options = given.quads_only ? quads_options : given;
  const TriMesh& m = input.mesh;
  if (u.size() != m.num_vertices()) throw InternalError("remesh: field has the wrong size");
  check_sizing(m, options);
  // A constant field has no gradient and no isolines: nothing to trace, and
  // an empty net would pass every topology check of a closed genus-1 input.
  if (!u.empty() && std::all_of(u.begin(), u.end(), [&](double x) { return x == u[0]; }))
    throw OptionError("the field is constant (u = " + std::to_string(u[0]) +
                      " at every vertex): it has no gradient lines to trace");
  if (options.refine_coarse_input) {
    // The isotropic first estimate of h (the curvature only makes it finer).
    double reference = 0;
    sizing_factors(m, options.sizing, &reference);
    // With quads_only a given spacing is the output's: the net is traced at twice it.
    const double net_factor = split_every_face(options) ? 2.0 : 1.0;
    const double h = options.spacing > 0         ? net_factor * options.spacing
                     : fixed_spacing(options) ? net_factor * reference
                                              : area_spacing(surface_area(m), net_target_vertices(options));
    const int levels = coarse_input_levels(m, h, options.coarse_input);
    if (levels > 0) {
      const RefinedInput fine = refine_input(input, u, levels);
      RemeshOptions fine_options = options;
      fine_options.curvature.reset();  // of the coarse mesh
      fine_options.input_grid.reset();
      if (!options.sizing.empty()) fine_options.sizing = sizing_on_refined(m, fine, options.sizing);
      RemeshResult r = remesh_to_target(fine.prepared, fine.u, fine_options);
      for (SurfacePoint& p : r.vertex_points) p = to_input_point(m, fine, p);
      r.u = std::move(u);
      r.input_subdivisions = levels;
      return r;
    }
  }
  return remesh_to_target(input, u, options);
}

}  // namespace

void check_remesh_options(const RemeshOptions& options) { check_options(options); }

RemeshResult remesh_with_field(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& options) {
  if (!(options.max_deviation >= 0) || !std::isfinite(options.max_deviation) || options.max_deviation >= 1)
    throw OptionError("max deviation must be a fraction of the bounding-box diagonal in [0, 1) (got " +
                      std::to_string(options.max_deviation) + ")");
  RemeshResult r;
  if (options.max_deviation == 0) {
    r = remesh_once(input, std::move(u), options);
  } else {
    if (options.deviation_samples < 1) throw OptionError("deviation samples must be at least 1");
    r = remesh_within_deviation(input, options, [&](const RemeshOptions& o) { return remesh_once(input, u, o); });
  }
  r.vertex_floor = vertex_floor(input.mesh);
  return r;
}

VertexData<double> pipeline_sizing(const PreparedMesh& input, const VertexData<double>& u,
                                   const RemeshOptions& options) {
  check_options(options);
  const TriMesh& m = input.mesh;
  if (u.size() != m.num_vertices()) throw InternalError("pipeline_sizing: field has the wrong size");
  check_sizing(m, options);
  const GradientField grad = compute_gradient(m, u);
  const CriticalSeeds seeds = seeds_from(m, classify_critical_points(m, u), u);
  std::unique_ptr<DirectionalCurvature> curvature;
  if (options.alpha > 0 && !fixed_spacing(options))
    curvature = std::make_unique<DirectionalCurvature>(spacing_curvature(m, grad));
  double reference = 0;
  const std::vector<double> sizing = sizing_factors(m, options.sizing, &reference);
  const double h = first_spacing(m, curvature.get(), seeds, sizing, reference, options);
  if (sizing.empty()) return VertexData<double>(m.num_vertices(), h);
  VertexData<double> out(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) out[v] = h * sizing[v];
  return out;
}

RemeshField solve_remesh_field(const PreparedMesh& input, const VertexConstraints& constraints,
                               const RemeshOptions& options) {
  check_options(options);
  check_cancelled(options);
  const auto t0 = Clock::now();
  RemeshField rf;
  HarmonicOptions ho;
  ho.weights = options.weights;
  rf.u = solve_harmonic(input.mesh, constraints, ho);
  if (options.weights == LaplacianWeights::Cotan && options.mean_value_fallback) {
    std::vector<char> constrained(input.mesh.num_vertices(), 0);
    for (Index v : constraints.vertices) constrained[v] = 1;
    const CriticalPoints cp = classify_critical_points(input.mesh, rf.u);
    for (const CriticalSet& set : cp.sets) {
      if (set.kind != CriticalKind::Minimum && set.kind != CriticalKind::Maximum) continue;
      if (std::none_of(set.vertices.begin(), set.vertices.end(), [&](Index v) { return constrained[v]; }))
        ++rf.spurious_extrema;
    }
    if (rf.spurious_extrema > 0) {
      ho.weights = LaplacianWeights::MeanValue;
      // UMFPACK is exact and robust here; BiCGSTAB can break down on such meshes.
      if (input.mesh.num_vertices() < 300000) ho.solver = HarmonicSolverKind::Direct;
      rf.u = solve_harmonic(input.mesh, constraints, ho);
    }
  }
  rf.weights_used = ho.weights;
  rf.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (options.progress)
    options.progress("field", rf.seconds,
                     rf.spurious_extrema ? std::to_string(rf.spurious_extrema) +
                                               " extrema at unconstrained vertices with cotan weights: solved with "
                                               "mean-value weights"
                                         : std::string());
  return rf;
}

RemeshResult remesh(const PreparedMesh& input, const VertexConstraints& constraints, const RemeshOptions& options) {
  RemeshField rf = solve_remesh_field(input, constraints, options);
  RemeshResult r = remesh_with_field(input, std::move(rf.u), options);
  r.stage_seconds.insert(r.stage_seconds.begin(), {"field", rf.seconds});
  r.weights_used = rf.weights_used;
  r.spurious_extrema = rf.spurious_extrema;
  return r;
}

}  // namespace hquad
