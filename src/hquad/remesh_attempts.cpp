#include "hquad/remesh_attempts.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "hquad/errors.h"
#include "hquad/keep_input_components.h"
#include "hquad/postprocess/collapse_short_edges.h"
#include "hquad/postprocess/input_triangle_grid.h"
#include "hquad/remesh_option_checks.h"
#include "hquad/remesh_parts.h"
#include "hquad/remesh_post_process.h"
#include "hquad/remesh_spacing.h"

namespace hquad::remesh_detail {

namespace {

using Clock = std::chrono::steady_clock;

// The net's lines as polylines in model coordinates (the viewer's overlay).
std::vector<TracedLine> traced_lines(const TriMesh& m, const FlowNet& net) {
  std::vector<TracedLine> lines;
  lines.reserve(net.gradient.size() + net.isolines.size());
  for (const std::vector<FlowLine>* family : {&net.gradient, &net.isolines})
    for (const FlowLine& line : *family) {
      TracedLine t;
      t.family = family == &net.gradient ? 0 : 1;
      t.points.reserve(line.points.size());
      for (const SurfacePoint& p : line.points) t.points.push_back(p.position(m) + m.origin());
      lines.push_back(std::move(t));
    }
  return lines;
}

class StageTimer {
 public:
  StageTimer(RemeshResult& r, const RemeshOptions& o) : r_(r), o_(o) {}
  void done(const std::string& stage, const std::string& detail = "") {
    const double s = std::chrono::duration<double>(Clock::now() - t_).count();
    add_stage_seconds(r_, stage, s);
    if (o_.progress) o_.progress(stage, s, detail);
    check_cancelled(o_);
    t_ = Clock::now();
  }

 private:
  RemeshResult& r_;
  const RemeshOptions& o_;
  Clock::time_point t_ = Clock::now();
};

// Every round failed: the net at this spacing does not cut the surface.
InternalError no_net_error() {
  return InternalError("no valid output mesh could be built (the flow-line net does not cut the surface into disks); "
                       "try a smaller spacing");
}
}  // namespace

void add_stage_seconds(RemeshResult& r, const std::string& stage, double seconds) {
  for (auto& e : r.stage_seconds)
    if (e.first == stage) {
      e.second += seconds;
      return;
    }
  r.stage_seconds.emplace_back(stage, seconds);
}

void add_rounds_of(RemeshResult& r, const RemeshResult& earlier) {
  r.attempts += earlier.attempts;
  r.fold_refinements += earlier.fold_refinements;
  r.boundary_refinements += earlier.boundary_refinements;
  for (const auto& e : earlier.stage_seconds) add_stage_seconds(r, e.first, e.second);
}

RemeshResult remesh_net(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& options) {
  const TriMesh& m = input.mesh;
  if (u.size() != m.num_vertices()) throw InternalError("remesh: field has the wrong size");
  RemeshResult r;
  StageTimer timer(r, options);
  const GradientField grad = compute_gradient(m, u);
  const CriticalPoints cp = classify_critical_points(m, u);
  r.critical = cp.total;
  const CriticalSeeds seeds = seeds_from(m, cp, u);
  timer.done("gradient", std::to_string(cp.total.minima) + " minima, " + std::to_string(cp.total.maxima) +
                             " maxima, " + std::to_string(cp.total.saddles) + " saddles");

  // Curvature does not change between attempts: estimate it once (or take
  // the one the caller estimated beside the field solve), and its part of
  // eq. 13 along the field's directions with it (each round and the first
  // estimate only scale it by their h).
  std::unique_ptr<DirectionalCurvature> curvature;
  if (options.alpha > 0) {
    if (options.curvature && options.curvature->tensor.size() != m.num_vertices())
      throw InternalError("remesh: the given curvature is of another mesh");
    curvature = std::make_unique<DirectionalCurvature>(spacing_curvature(m, grad, options.curvature.get()));
  }
  double sizing_reference = 0;
  const std::vector<double> sizing = sizing_factors(m, options.sizing, &sizing_reference);
  const bool fixed_h = fixed_spacing(options);
  double h = first_spacing(m, curvature.get(), seeds, sizing, sizing_reference, options);
  if (!(h > 0)) throw InputError("the mesh has zero area");
  // A spacing far below the input's resolution or above the model's size is not useful.
  if (h > m.bbox_diagonal()) throw OptionError("spacing " + std::to_string(h) + " is larger than the model (bounding-box diagonal " +
                                               std::to_string(m.bbox_diagonal()) + ")");
  if (h < 1e-6 * m.bbox_diagonal())
    throw OptionError("spacing " + std::to_string(h) + " is below 1e-6 of the model size: the output would be enormous");
  // The spacing correction stays within a factor of the first estimate, so
  // a net that cannot reach the target is never traced ever finer.
  const double h_floor = std::max(h / options.max_spacing_change, 1e-6 * m.bbox_diagonal());
  const double h_ceiling = std::min(h * options.max_spacing_change, m.bbox_diagonal());
  // Its own stage, so the features' time is their own (the curvature was
  // counted there, 1.4 s of a 1M-vertex run without any feature).
  if (curvature) timer.done("curvature", "first spacing " + std::to_string(h));

  // Features: one skeleton for all attempts, with noise measured against the first h.
  FeatureSkeleton features;
  CriticalSeeds seeded = seeds;
  if (options.features) {
    FeatureOptions fo;
    fo.angle_deg = options.feature_angle_deg;
    fo.min_chain_length = options.feature_min_chain * h;
    features = detect_features(m, fo);
    seeded.corners = features.corners;
    for (const FeatureChain& c : features.chains) r.feature_edges += c.closed ? c.vertices.size() : c.vertices.size() - 1;
    r.feature_chains = features.chains.size();
    r.feature_corners = features.corners.size();
    timer.done("features", std::to_string(r.feature_chains) + " chains, " + std::to_string(r.feature_corners) +
                               " corners, " + std::to_string(r.feature_edges) + " edges");
  }
  const FeatureSkeleton* feature_ptr = options.features && !features.chains.empty() ? &features : nullptr;
  // The post-processes' marks protect corners and chain nodes, also where
  // the chains were dropped (harmless there).
  const FeatureSkeleton* const skeleton = feature_ptr;

  PlacementOptions po = options.placement;
  po.tau = options.tau;
  // A field that varies: lines running into its coarser parts stop sooner.
  // A constant one traces as its spacing would.
  if (std::any_of(sizing.begin(), sizing.end(), [](double f) { return f != 1.0; }))
    po.growing_tau = options.sizing_growing_tau;
  const std::vector<long> want_chi = [&] {
    std::vector<long> c;
    for (const auto& info : m.components()) c.push_back(info.euler_characteristic);
    return c;
  }();

  // The input's triangles in a grid for the repair's defect test, built once
  // (or taken from the caller, who built it beside the field solve).
  std::shared_ptr<const InputTriangleGrid> grid;
  if (options.input_grid && &options.input_grid->mesh() == &m) grid = options.input_grid;
  auto repair_grid = [&] {
    if (!grid) grid = make_input_triangle_grid(m);
    return grid;
  };
  // Per-component refinement: a retry makes only the components whose output
  // was wrong finer, so one awkward part does not densify the whole model.
  std::vector<double> component_scale(m.num_components(), 1.0);
  // Finer spacing where an earlier net left faces folded over thin parts.
  std::vector<double> local_scale;
  std::size_t refinements = 0;
  bool have = false;
  double best_err = std::numeric_limits<double>::infinity();
  std::size_t best_bad = std::numeric_limits<std::size_t>::max();
  bool best_processed = false;  // the kept attempt went through post_process already
  int retries = 0;
  // Components no net fits, as input triangles: per component the input's
  // area and vertex count decide "small".
  std::vector<double> component_area(m.num_components(), 0);
  for (Index f = 0; f < m.num_faces(); ++f) component_area[m.face_component(f)] += m.face_area(f);
  auto is_small = [&](Index c) {
    const double hc = h * component_scale[c];
    return m.components()[c].vertices < options.small_component_vertices ||
           component_area[c] < options.small_component_area * hc * hc;
  };
  MinimalPartMeshes minimal_meshes(m, Index(options.minimal_part_vertices));
  // The failed round with the fewest failing components, completed with
  // input triangles should every round fail.
  struct Failed {
    ExtractResult ex;
    ExtractStats stats;
    ChainSimplifyStats simplified;
    std::vector<char> kept;
    std::size_t failing = 0;
    double h = 0;
    std::size_t gradient_lines = 0, isolines = 0;
    std::size_t minimal = 0, own = 0;
    PartSpacings parts;
  };
  std::unique_ptr<Failed> failed;
  std::size_t kept_components = 0;  // of the round being judged
  // Spacing correction: the vertex count goes as 1 / h^2. Vertices of
  // components kept as input triangles do not follow h and are left out.
  // False when h cannot move (at a bound of its range).
  // Where the count jumps with h (a net snapping between two layouts on a
  // regular surface), the plain correction swings between both sides of the
  // target forever: once h is bracketed (a denser and a sparser result
  // seen), a step leaving the bracket is replaced by its geometric middle.
  // A fold refinement changes the spacing field, so it forgets the bracket
  // (`bracket` false).
  double h_dense = 0, h_sparse = std::numeric_limits<double>::infinity();
  auto correct_spacing = [&](double count, double fixed, bool bracket) {
    const double want = correction_target_vertices(options, fixed);
    const double net = count - fixed;
    if (!bracket) {
      h_dense = 0;
      h_sparse = std::numeric_limits<double>::infinity();
    }
    if (bracket && count > double(options.target_vertices)) h_dense = std::max(h_dense, h);
    if (bracket && count < double(options.target_vertices)) h_sparse = std::min(h_sparse, h);
    const double f = want > 0 && net > 0 ? std::sqrt(net / want) : 0.5;
    double next = std::clamp(h * std::clamp(f, 0.5, 2.0), h_floor, h_ceiling);
    if (bracket && h_dense > 0 && h_sparse < h_ceiling * 2 && h_dense < h_sparse &&
        !(next > h_dense && next < h_sparse))
      next = std::sqrt(h_dense * h_sparse);
    if (next == h) return false;
    h = next;
    return true;
  };
  double pairing_growth = 1.0;  // quads_only by pairing: output count over the extraction's, last measured
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    check_cancelled(options);
    ++r.attempts;
    PartSpacings parts;
    const SpacingField sf =
        spacing_for(m, curvature.get(), h, seeds, options, component_scale, &local_scale, &sizing, &parts);
    const VertexData<double>& hv = sf.h1;
    timer.done("spacing");
    const FlowNet net = place_flow_lines(m, u, grad.g1, sf.h1, sf.h2, seeded, po);
    timer.done("tracing", std::to_string(net.gradient.size()) + " gradient lines, " +
                              std::to_string(net.isolines.size()) + " isolines");
    ExtractResult ex = extract_mesh(m, u, grad.g2, net, seeded, hv, options.extraction, feature_ptr);
    // Nodes a rounding error apart make edges nobody can see and faces of no area.
    collapse_short_edges(ex.mesh, ex.vertex_points, ex.straight_vertices, 1e-6 * h, &ex.features);
    // Parts far below one spacing: their minimal meshes, whatever the net
    // made of them.
    RoundParts round_parts =
        substitute_minimal_parts(m, parts, minimal_meshes, ex, fixed_h ? 0.0 : net_target_vertices(options));
    std::size_t minimal_now = round_parts.minimal, minimal_upfront = round_parts.minimal;
    const std::size_t own_now = round_parts.own;
    std::vector<char>& not_shared = round_parts.not_shared;
    // The vertex count steering the spacing is the extraction's: the passes
    // below are local, and letting them steer would change which nets are
    // tried for reasons that have nothing to do with the spacing.
    // With quads_only, the count after the split into quads, which is exact.
    const double net_count =
        options.quads_only ? quads_only_count(ex.mesh, nullptr, options) : double(ex.mesh.num_vertices());
    // The pairing's strips add to the conforming mesh's count, which only a
    // round post-processed here has: the others take the growth measured on
    // the last that was (a quarter more on nefertiti, where rounds alternate).
    const double count = pairs_triangles(options) ? pairing_growth * net_count : net_count;
    ChainSimplifyStats simplified;
    if (feature_ptr && options.simplify_chain_faces)
      simplified = simplify_chain_faces(m, feature_ptr, ex.mesh, ex.vertex_points, ex.straight_vertices, ex.features,
                                        options.chain_simplify);
    MeshCheck chk;
    std::vector<long> got_chi;
    bool topo_ok = keeps_topology(m, want_chi, ex.mesh, ex.vertex_points, &chk, &got_chi);
    kept_components = 0;
    double fixed = 0;  // output vertices of components kept as input triangles
    if (!topo_ok) {
      std::vector<char> kept = components_kept(m, ex.mesh, ex.vertex_points);
      std::vector<char> replace(kept.size(), 0);
      bool all_small = true;
      std::size_t failing = 0;
      for (Index c = 0; c < kept.size(); ++c)
        if (!kept[c]) {
          ++failing;
          replace[c] = 1;
          all_small = all_small && is_small(c);
        }
      if (all_small && failing > 0) {
        // Only parts with no room for a net failed: they are written as
        // minimal meshes of about the vertices their net would have had,
        // and the round counts.
        std::vector<std::vector<Triangle>> tris(m.num_components());
        std::size_t collapsed = 0;
        for (Index c = 0; c < m.num_components(); ++c)
          if (replace[c]) {
            const double n = !parts.net_vertices.empty() && parts.net_vertices[c] > 0
                                 ? parts.net_vertices[c]
                                 : 1.08 * component_area[c] / (h * h * component_scale[c] * component_scale[c]);
            if (!spaces_parts(options)) continue;  // off: input triangles, as before
            tris[c] = minimal_meshes.get(c, n);
            ++collapsed;
            not_shared[c] = 0;  // counted in `fixed`
          }
        fixed = double(substitute_parts(m, replace, tris, ex));
        topo_ok = keeps_topology(m, want_chi, ex.mesh, ex.vertex_points, &chk, &got_chi);
        if (topo_ok) {
          kept_components = failing;
          minimal_now += collapsed;
        }
      } else if (failing > 0 && (!failed || failing < failed->failing)) {
        failed = std::make_unique<Failed>();
        failed->ex = ex;
        failed->stats = ex.stats;
        failed->simplified = simplified;
        failed->kept = std::move(kept);
        failed->failing = failing;
        failed->h = h;
        failed->gradient_lines = net.gradient.size();
        failed->isolines = net.isolines.size();
        failed->minimal = minimal_upfront;
        failed->own = own_now;
        failed->parts = parts;
      }
    }
    // A minor part whose net still wraps it (the octopus's eyes, a part of
    // ogre's clothes) gets a minimal mesh instead (replace_wrapped_parts).
    if (topo_ok && !parts.net_vertices.empty()) {
      const std::size_t wrapped = replace_wrapped_parts(m, parts, options, minimal_meshes, ex, not_shared);
      if (wrapped > 0) {
        topo_ok = keeps_topology(m, want_chi, ex.mesh, ex.vertex_points, &chk, &got_chi);
        HQUAD_ASSERT(topo_ok, "remesh: a minimal part mesh lost the topology");
        minimal_now += wrapped;
        minimal_upfront += wrapped;
      }
    }
    // Faces folded over thin parts, wound against the surface or of no area:
    // split along diagonals, collapsed away or moved. Only a valid extraction
    // is repaired, so the repair never changes which net is kept.
    RepairFacesStats repaired;
    if (options.repair_faces && topo_ok)
      repaired = repair_keeping_topology(m, want_chi, options.repair, repair_grid(), ex.mesh, ex.vertex_points,
                                         ex.straight_vertices, feature_ptr ? &ex.features.vertices : nullptr, chk);
    std::string why;
    if (!topo_ok) {
      const std::vector<long>& got = got_chi;
      long gs = 0, ws = 0;
      for (long x : got) gs += x;
      for (long x : want_chi) ws += x;
      why = " (retrying: nonmanifold edges " + std::to_string(chk.nonmanifold_edges) + ", inconsistent " +
            std::to_string(chk.inconsistent_edges) + ", repeated-vertex faces " +
            std::to_string(chk.repeated_vertex_faces) + ", pinched vertices " + std::to_string(chk.nonmanifold_vertices) +
            ", chi " + std::to_string(gs) + " vs " + std::to_string(ws) + [&] {
              std::string c;
              for (std::size_t k = 0; k < got.size(); ++k)
                if (got[k] != want_chi[k]) c += " (component " + std::to_string(k) + ": " + std::to_string(got[k]) + ")";
              return c;
            }() + ", boundary loops " +
            std::to_string(chk.boundary_loops) + " vs " + std::to_string(m.boundary_loops().size()) + ")";
    }
    // Faces the repair left folded steer the fold refinement: shown, so a
    // run's rounds can be read from its progress lines.
    const std::string folds = topo_ok && !repaired.after.inverted.empty()
                                  ? ", " + std::to_string(repaired.after.inverted.size()) + " left folded"
                                  : std::string();
    timer.done("extraction", std::to_string(ex.mesh.num_vertices()) + " vertices, " +
                                 std::to_string(ex.mesh.num_faces()) + " faces" + folds + why);
    if (!topo_ok) {
      // The net missed part of the topology (a thin handle, a small part):
      // trace again with a finer spacing.
      // Failures are local (a thin handle or a tangle near a critical point), so
      // a slightly different net usually clears them.
      if (++retries > options.max_topology_retries) break;
      // Feature chains add nodes and edges in tight places; when they keep
      // the net from cutting the surface into disks, go on without them
      // (reported) rather than fail.
      if (feature_ptr && retries == options.feature_retries) {
        feature_ptr = nullptr;
        r.features_dropped = true;
        seeded.corners.clear();
      }
      // Near a boundary loop smaller than h the lines ending on it can cross
      // each other: the net is not a manifold there, or it is one with the
      // Euler characteristic off and faces turned against the input (joint
      // with 38 holes: one such face, at the same place in every failed
      // round). A perturbed stop distance or a finer component keeps such a
      // tangle and moves the vertex count (every later round a new chance to
      // fail at another hole); a finer spacing around it, as around folded
      // faces, clears it where it is, from the first failure on. Failures
      // away from the boundary keep the schedule below.
      if (options.refine_near_boundary_defects && !m.boundary_loops().empty()) {
        std::vector<Index> located = topology_defect_vertices(ex.mesh);
        // Turned faces only count in a component whose Euler characteristic
        // is off: elsewhere they are the repair's business, and refining
        // there would leave the failure where it is (ogre: a closed part
        // failing while the turned faces lie by another part's rim).
        if (located.empty() && chk.manifold())
          for (Index f : find_face_defects(m, ex.mesh, options.repair, repair_grid()).inverted) {
            const Index c = component_of(m, ex.vertex_points[ex.mesh.face(f)[0]]);
            if (got_chi[c] == want_chi[c]) continue;
            for (Index k = 0; k < ex.mesh.face_size(f); ++k) located.push_back(ex.mesh.face(f)[k]);
          }
        const std::vector<Index> near = near_input_boundary(m, ex.vertex_points, located, 1.5 * h);
        if (!near.empty()) {
          po.tau = options.tau;
          refine_around(m, ex.vertex_points, near, 1.5 * h, 0.8, local_scale);
          ++r.boundary_refinements;
          continue;
        }
      }
      // A manifold output with no defect to point at, whose Euler
      // characteristic is off only in some components, misses a handle or a
      // tube there that no line went round (ogre: a horn at chi 0 for 2, in
      // each of the rounds at 1.0 and 0.9 of h, whatever the stop distance):
      // a perturbed net keeps it, a finer component cuts it. After one
      // perturbed round that failed too, those components get 0.8 of their
      // spacing at once (what two of the steps below reach). The first
      // failure still gets the perturbed round: on a plain torus at a given
      // spacing it clears a missed loop, where 0.8 would add 70% vertices
      // the user did not ask for (QuadsOnly.GivenSpacingIsTheOutputs).
      // (Only where some component's Euler characteristic is off: a wrong
      // loop count alone would trace the same net again.)
      if (options.refine_unlocated_handles && retries >= 2 && chk.manifold() && got_chi != want_chi &&
          topology_defect_vertices(ex.mesh).empty()) {
        po.tau = options.tau;
        for (std::size_t c = 0; c < got_chi.size(); ++c)
          if (got_chi[c] != want_chi[c]) component_scale[c] *= 0.8;
        continue;
      }
      // First a slightly different net at the same density (a perturbed stop
      // distance); if that fails too, a finer spacing where the output was wrong.
      if (retries % 2 == 1) {
        po.tau = options.tau * (1.0 + 0.04 * ((retries / 2) % 2 == 0 ? 1 : -1) * (1 + retries / 4));
        continue;
      }
      po.tau = options.tau;
      // Where the output is not a manifold the net failed right there (a
      // face wrapped round a handle thinner than h): finer spacing around
      // those places only, as around folded faces. A component whose Euler
      // characteristic is off with no such place (a handle no line went
      // round) is made finer as a whole.
      const std::vector<Index> defects =
          options.refine_around_defects && retries >= options.defect_refinement_after ? topology_defect_vertices(ex.mesh)
                                                                                      : std::vector<Index>{};
      std::vector<char> located(m.num_components(), 0);
      for (Index v : defects) located[component_of(m, ex.vertex_points[v])] = 1;
      if (!defects.empty()) refine_around(m, ex.vertex_points, defects, 1.5 * h, 0.8, local_scale);
      bool local = !defects.empty();
      for (std::size_t c = 0; c < got_chi.size(); ++c)
        if (got_chi[c] != want_chi[c] && !located[c]) {
          component_scale[c] *= 0.9;
          local = true;
        }
      if (!local) h = std::max(h_floor, 0.95 * h);
      continue;
    }
    // Parts with a spacing of their own and minimal meshes do not follow h:
    // the correction leaves them out with the kept components.
    const double steady =
        fixed + (std::find(not_shared.begin(), not_shared.end(), 1) != not_shared.end()
                     ? vertices_on_parts(m, ex.mesh, ex.vertex_points, not_shared, options)
                     : 0.0);
    // With components kept as input triangles, the count is the output's.
    double total = fixed == 0 ? count
                         : options.quads_only ? (pairs_triangles(options) ? pairing_growth : 1.0) *
                                                    quads_only_count(ex.mesh, nullptr, options)
                                              : double(ex.mesh.num_vertices());
    auto target_error = [&](double n) {
      return fixed_h ? 0.0 : std::abs(n - double(options.target_vertices)) / double(options.target_vertices);
    };
    double err = target_error(total);
    // The attempt as it will be output. With --conforming it is
    // post-processed here, on a copy, since the conforming step's cuts can
    // leave pieces folded over a thin part too; it is judged by that.
    RemeshResult cand;
    cand.mesh = std::move(ex.mesh);
    cand.vertex_points = std::move(ex.vertex_points);
    cand.straight_vertices = std::move(ex.straight_vertices);
    cand.repair = repaired;
    cand.check = chk;
    bool processed = false;
    std::vector<Index> folded = options.repair_faces ? repaired.after.inverted : std::vector<Index>{};
    if (folded.empty() && options.conforming && options.repair_faces && options.max_fold_refinements > 0) {
      RemeshResult trial = cand;
      try {
        post_process(m, want_chi, options, skeleton, repair_grid(), trial);
        cand = std::move(trial);
        processed = true;
        folded = cand.repair.after.inverted;
      } catch (const InternalError&) {
        // It fails on the kept attempt too, and is reported there.
      }
      // Quads only splits the conforming mesh, whose strips and cuts add a
      // fifth to its V + E + F on small nets: steer on the split's count of it.
      if (processed && options.quads_only) {
        const std::vector<char> marks =
            skeleton ? feature_marks(m, *skeleton, cand.vertex_points) : std::vector<char>{};
        total = quads_only_count(cand.mesh, skeleton ? &marks : nullptr, options);
        if (pairs_triangles(options) && fixed == 0 && net_count > 0) pairing_growth = total / net_count;
        err = target_error(total);
      }
      timer.done("conforming", processed ? std::to_string(cand.mesh.num_vertices()) + " vertices, " +
                                               std::to_string(cand.mesh.num_faces()) + " faces"
                                         : std::string("failed on this attempt"));
    }
    // Faces the repair could not turn the right way: fewer of them first,
    // then the vertex count nearer the target.
    std::vector<Index> folded_corners;
    for (Index f : folded)
      for (Index k = 0; k < cand.mesh.face_size(f); ++k) folded_corners.push_back(cand.mesh.face(f)[k]);
    const bool refine = !folded.empty() && refinements < options.max_fold_refinements;
    if (refine) refine_around(m, cand.vertex_points, folded_corners, 1.5 * h, 0.7, local_scale);
    // A round near the target (within target_band) beats one far off
    // whatever its folds: fewer folded faces bought with 15% more vertices
    // misses what the user asked for.
    const bool in_band = err <= options.target_band, best_in_band = best_err <= options.target_band;
    const bool better = !have || (in_band && !best_in_band) ||
                        (in_band == best_in_band &&
                         (folded.size() < best_bad || (folded.size() == best_bad && err < best_err)));
    if (better) {
      have = true;
      best_err = err;
      best_bad = folded.size();
      r.mesh = std::move(cand.mesh);
      r.vertex_points = std::move(cand.vertex_points);
      r.straight_vertices = std::move(cand.straight_vertices);
      r.repair = cand.repair;
      r.check = cand.check;
      r.conform = cand.conform;
      best_processed = processed;
      r.extraction = ex.stats;
      r.chain_simplify = simplified;
      r.spacing = h;
      r.gradient_lines = net.gradient.size();
      r.isolines = net.isolines.size();
      r.input_components_kept = kept_components + minimal_upfront;
      r.minimal_parts = minimal_now;
      r.own_spacing_parts = own_now;
      if (options.keep_flow_lines) r.flow_lines = traced_lines(m, net);
    }
    if (refine) {
      ++refinements;
      ++r.fold_refinements;
      if (err > 0.04) correct_spacing(total, steady, false);
      continue;
    }
    if (err <= 0.04) break;
    if (!correct_spacing(total, steady, refinements == 0)) break;
  }
  // Every round failed somewhere: the round that failed on the fewest
  // components, with those kept as their input triangles (small ones as
  // minimal meshes).
  std::vector<char> replace;
  if (!have && failed) {
    replace.assign(failed->kept.size(), 0);
    for (std::size_t c = 0; c < replace.size(); ++c) replace[c] = !failed->kept[c];
    // Only while most of the surface is remeshed: a net that fails on half
    // the area or more (a field of noise) is no remesh, and an error says so.
    double replaced_area = 0, total_area = 0;
    for (std::size_t c = 0; c < replace.size(); ++c) {
      total_area += component_area[c];
      if (replace[c]) replaced_area += component_area[c];
    }
    if (replaced_area >= 0.5 * total_area) failed.reset();
  }
  if (!have && failed) {
    ExtractResult& ex = failed->ex;
    std::vector<std::vector<Triangle>> tris(m.num_components());
    std::size_t collapsed = 0;
    for (Index c = 0; c < m.num_components(); ++c)
      if (replace[c] && is_small(c) && spaces_parts(options)) {
        const PartSpacings& p = failed->parts;
        const double hc = failed->h * component_scale[c];
        tris[c] = minimal_meshes.get(c, !p.net_vertices.empty() && p.net_vertices[c] > 0 ? p.net_vertices[c]
                                                                                   : 1.08 * component_area[c] / (hc * hc));
        ++collapsed;
      }
    substitute_parts(m, replace, tris, ex);
    MeshCheck chk;
    if (keeps_topology(m, want_chi, ex.mesh, ex.vertex_points, &chk)) {
      have = true;
      r.check = chk;
      if (options.repair_faces)
        r.repair = repair_keeping_topology(m, want_chi, options.repair, repair_grid(), ex.mesh, ex.vertex_points,
                                           ex.straight_vertices, feature_ptr ? &ex.features.vertices : nullptr,
                                           r.check);
      r.mesh = std::move(ex.mesh);
      r.vertex_points = std::move(ex.vertex_points);
      r.straight_vertices = std::move(ex.straight_vertices);
      r.extraction = failed->stats;
      r.chain_simplify = failed->simplified;
      r.spacing = failed->h;
      r.gradient_lines = failed->gradient_lines;
      r.isolines = failed->isolines;
      r.input_components_kept = failed->failing + failed->minimal;
      r.minimal_parts = failed->minimal + collapsed;
      r.own_spacing_parts = failed->own;
      for (std::size_t c = 0; c < replace.size(); ++c)
        if (replace[c] && !is_small(Index(c))) ++r.failed_components_kept;
      best_processed = false;
    }
  }
  // Every round failed: the rounds once more with rings the clean-up left
  // with two edges dropped (ExtractOptions::drop_thin_rings; the octopus at
  // 1000 vertices had one in every round). Only then, so every run that
  // works without it keeps its output; once, the second pass has it on.
  if (!have && !options.extraction.drop_thin_rings) {
    RemeshOptions again = options;
    again.extraction.drop_thin_rings = true;
    RemeshResult second = remesh_net(input, std::move(u), again);
    // The second pass is for a net the extraction spoils at one spot in
    // every round. Where its best round is still far off the count asked
    // for, the field itself gives no net at this spacing (a field of noise
    // on a torus got through at 1106 vertices for 300, 9% quads, Hausdorff
    // 8.8%): the first pass's error stands rather than that mesh.
    const double band = std::max(options.target_band, options.final_count_tolerance);
    if (!fixed_h && std::abs(double(second.mesh.num_vertices()) - double(options.target_vertices)) >
                        band * double(options.target_vertices))
      throw no_net_error();
    add_rounds_of(second, r);
    return second;
  }
  if (!have)
    throw no_net_error();
  if ((options.conforming || options.triangulate || options.join_t_junctions) && !best_processed) {
    post_process(m, want_chi, options, skeleton, options.repair_faces ? repair_grid() : nullptr, r);
    timer.done(options.conforming ? "conforming" : options.triangulate ? "triangulate" : "t-junctions",
               std::to_string(r.mesh.num_vertices()) + " vertices, " + std::to_string(r.mesh.num_faces()) + " faces" +
                   (options.conforming ? std::string()
                                       : ", " + std::to_string(r.joined_t_junctions) + " stopped lines joined"));
  }
  if (options.repair_faces) finish_repair(m, want_chi, options, skeleton, repair_grid(), r);
  dissolve_valence_two_vertices(m, want_chi, options, skeleton, options.repair_faces ? repair_grid() : nullptr, r);
  if (options.quads_only) {
    split_quads_only(m, want_chi, options, skeleton, options.repair_faces ? repair_grid() : nullptr, r);
    timer.done("quads-only", std::to_string(r.mesh.num_vertices()) + " vertices, " +
                                 std::to_string(r.mesh.num_faces()) + " quads");
  }
  r.u = std::move(u);
  return r;
}

}  // namespace hquad::remesh_detail
