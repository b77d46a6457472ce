#include "hquad/remesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "hquad/errors.h"
#include "hquad/postprocess/collapse_short_edges.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/field/gradient.h"
#include "hquad/mesh/edge_paths.h"
#include "hquad/mesh/features.h"
#include "hquad/mesh/ring_signs.h"
#include "hquad/spacing/curvature.h"
#include "hquad/spacing/spacing_field.h"
#include <memory>

namespace hquad {

namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  StageTimer(RemeshResult& r, const RemeshOptions& o) : r_(r), o_(o) {}
  void done(const std::string& stage, const std::string& detail = "") {
    const double s = std::chrono::duration<double>(Clock::now() - t_).count();
    bool found = false;
    for (auto& e : r_.stage_seconds)
      if (e.first == stage) {
        e.second += s;
        found = true;
      }
    if (!found) r_.stage_seconds.emplace_back(stage, s);
    if (o_.progress) o_.progress(stage, s, detail);
    t_ = Clock::now();
  }

 private:
  RemeshResult& r_;
  const RemeshOptions& o_;
  Clock::time_point t_ = Clock::now();
};

void check_options(const RemeshOptions& o) {
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing))
    throw OptionError("spacing must be a positive number in model units (got " + std::to_string(o.spacing) + ")");
  if (o.spacing == 0 && (o.target_vertices < 4 || o.target_vertices > 100000000))
    throw OptionError("target vertex count must be between 4 and 100000000 (got " + std::to_string(o.target_vertices) +
                      ")");
  if (!(o.alpha >= 0) || !std::isfinite(o.alpha)) throw OptionError("alpha must be a finite number >= 0");
  if (!(o.tau > 0 && o.tau <= 1.5)) throw OptionError("tau must be in (0, 1.5]");
  if (!(o.critical_factor > 0 && o.critical_factor <= 1)) throw OptionError("critical factor must be in (0, 1]");
  if (!(o.feature_angle_deg >= 0 && o.feature_angle_deg < 180))
    throw OptionError("feature angle must be in [0, 180) degrees (got " + std::to_string(o.feature_angle_deg) + ")");
  if (!(o.feature_min_chain >= 0) || !std::isfinite(o.feature_min_chain))
    throw OptionError("feature minimum chain length must be a finite number >= 0");
}

// V - E + F of the output per input component.
std::vector<long> euler_per_input_component(const TriMesh& m, const PolyMesh& mesh,
                                            const std::vector<SurfacePoint>& points) {
  std::vector<long> chi(m.num_components(), 0);
  std::vector<Index> comp(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) comp[v] = component_of(m, points[v]);
  std::vector<char> used(mesh.num_vertices(), 0);
  std::vector<std::pair<Index, Index>> edges;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    chi[comp[fv[0]]] += 1;
    for (Index i = 0; i < n; ++i) {
      used[fv[i]] = 1;
      edges.emplace_back(std::min(fv[i], fv[(i + 1) % n]), std::max(fv[i], fv[(i + 1) % n]));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& e : edges) chi[comp[e.first]] -= 1;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) chi[comp[v]] += 1;
  return chi;
}

// The output keeps the input's topology: manifold, the Euler characteristic
// of every input component, the input's boundary loop count. `check` and
// `chi` (optional) receive what was measured.
bool keeps_topology(const TriMesh& m, const std::vector<long>& want_chi, const PolyMesh& mesh,
                    const std::vector<SurfacePoint>& points, MeshCheck* check = nullptr,
                    std::vector<long>* chi = nullptr) {
  const MeshCheck chk = check_mesh(mesh);
  std::vector<long> got = euler_per_input_component(m, mesh, points);
  const bool ok = chk.manifold() && got == want_chi && chk.boundary_loops == m.boundary_loops().size();
  if (check) *check = chk;
  if (chi) *chi = std::move(got);
  return ok;
}

// The face repair on a copy of an output that keeps the topology, taken
// only if the repaired one keeps it too (it always should); when it is not
// taken, nothing counts as applied and what is left is what was found.
// `check` follows the mesh kept.
RepairFacesStats repair_keeping_topology(const TriMesh& m, const std::vector<long>& want_chi,
                                         const RepairFacesOptions& o,
                                         const std::shared_ptr<const InputTriangleGrid>& grid, PolyMesh& mesh,
                                         std::vector<SurfacePoint>& points, std::vector<char>& flags,
                                         std::vector<char>* feature_vertices, MeshCheck& check) {
  PolyMesh repaired = mesh;
  std::vector<SurfacePoint> repaired_points = points;
  std::vector<char> repaired_flags = flags;
  std::vector<char> repaired_features = feature_vertices ? *feature_vertices : std::vector<char>{};
  RepairFacesStats st = repair_faces(m, repaired, repaired_points, repaired_flags, o,
                                     feature_vertices ? &repaired_features : nullptr, grid);
  if (st.splits + st.collapses + st.relocations == 0) return st;
  MeshCheck chk;
  if (!keeps_topology(m, want_chi, repaired, repaired_points, &chk)) {
    st.splits = st.collapses = st.relocations = 0;
    st.after = st.before;
    return st;
  }
  mesh = std::move(repaired);
  points = std::move(repaired_points);
  flags = std::move(repaired_flags);
  if (feature_vertices) *feature_vertices = std::move(repaired_features);
  check = chk;
  return st;
}

CriticalSeeds seeds_from(const TriMesh& m, const CriticalPoints& cp, const VertexData<double>& u) {
  CriticalSeeds s;
  for (const CriticalSet& set : cp.sets) {
    if (set.vertices.size() == 1) {
      const Index v = set.vertices[0];
      if (set.kind == CriticalKind::Minimum) s.minima.push_back(v);
      else if (set.kind == CriticalKind::Maximum) s.maxima.push_back(v);
      else if (set.kind == CriticalKind::Saddle) s.saddles.push_back(v);
      continue;
    }
    if (set.lower_link_empty || set.upper_link_empty) {
      s.flat_extrema.push_back(set.vertices);
    } else if (set.kind == CriticalKind::Saddle) {
      // A saddle plateau (a saddle with flat edges) had no seeds and vanished
      // from the output: seed it as a saddle at the plateau vertex whose ring
      // shows most of its up and down runs (interior vertices first).
      Index best = set.vertices.front();
      int best_score = -1;
      for (Index v : set.vertices) {
        const int score = 2 * ring_signs(m, u, v).changes + (m.is_boundary_vertex(v) ? 0 : 1);
        if (score > best_score) {
          best_score = score;
          best = v;
        }
      }
      s.saddles.push_back(best);
    }
  }
  return s;
}

// Per-vertex spacings h1, h2 (paper section 5.3: eq. 13 and a smaller h near
// critical points), capped on small components so each still gets a few
// rings of lines.
SpacingField spacing_for(const TriMesh& m, const CurvatureField* curvature, const GradientField& grad, double h,
                         const CriticalSeeds& seeds, const RemeshOptions& o, const std::vector<double>& scale,
                         const std::vector<double>* local = nullptr) {
  std::vector<Index> critical = seeds.minima;
  critical.insert(critical.end(), seeds.maxima.begin(), seeds.maxima.end());
  critical.insert(critical.end(), seeds.saddles.begin(), seeds.saddles.end());
  SpacingOptions so;
  so.h = h;
  so.alpha = o.alpha;
  so.critical_factor = o.critical_factor;
  SpacingField sf = curvature ? compute_spacing(m, *curvature, grad.g1, grad.g2, critical, so)
                              : compute_spacing(m, grad.g1, grad.g2, critical, so);
  std::vector<double> area(m.num_components(), 0);
  for (Index f = 0; f < m.num_faces(); ++f) area[m.face_component(f)] += m.face_area(f);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Index c = m.vertex_component(v);
    if (c == kInvalid) continue;
    const double cap = std::sqrt(area[c] / 24.0);
    const double l = local && !local->empty() ? (*local)[v] : 1.0;
    sf.h1[v] = std::min(sf.h1[v], cap) * scale[c] * l;
    sf.h2[v] = std::min(sf.h2[v], cap) * scale[c] * l;
  }
  return sf;
}

// Makes the spacing finer around output vertices (by `factor`, within
// `radius` of each along the input's edges): where faces stayed folded over
// a part thinner than the net, a finer net there follows it.
void refine_around(const TriMesh& m, const std::vector<SurfacePoint>& points, const std::vector<Index>& vertices,
                   double radius, double factor, std::vector<double>& local) {
  if (local.empty()) local.assign(m.num_vertices(), 1.0);
  std::vector<double> dist(m.num_vertices(), std::numeric_limits<double>::infinity());
  std::vector<Index> queue;
  for (Index v : vertices) {
    const SurfacePoint& p = points[v];
    const Index seed = p.kind == SurfacePoint::Kind::Vertex ? p.element
                       : p.kind == SurfacePoint::Kind::Edge ? m.from(p.element)
                                                            : m.triangle(p.element)[0];
    dist[seed] = 0;
    queue.push_back(seed);
  }
  // Breadth first over the input's edges, with distances along them.
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index v = queue[k];
    m.for_each_neighbour(v, [&](Index w) {
      const double d = dist[v] + (m.position(w) - m.position(v)).norm();
      if (d < dist[w] && d <= radius) {
        dist[w] = d;
        queue.push_back(w);
      }
    });
  }
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (dist[v] <= radius) local[v] = std::max(0.3, local[v] * factor);
}

// The conforming and triangulating post-processes, each checked like the
// extraction: a result that lost the topology is an internal error, never a
// file.
void post_process(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                  const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                  RemeshResult& r) {
  auto verify = [&](const char* step) {
    if (!keeps_topology(m, want_chi, r.mesh, r.vertex_points, &r.check))
      throw InternalError(std::string("the ") + step + " step broke the mesh topology");
  };
  bool changed = false;
  if (o.conforming) {
    changed = true;
    ConformResult c = make_conforming(m, r.mesh, r.vertex_points, r.straight_vertices, o.conform);
    r.mesh = std::move(c.mesh);
    r.vertex_points = std::move(c.vertex_points);
    r.conform = c.stats;
    r.straight_vertices.assign(r.mesh.num_vertices(), 0);
    verify("conforming");
    if (c.stats.other_out > 0)
      throw InternalError(std::to_string(c.stats.other_out) +
                          " polygons with more than four sides could not be split into valid quads and triangles");
  } else if (o.join_t_junctions) {
    // Stopped lines carried on to each other: kept only if the topology
    // checks out (it always should), else the mesh stays as extracted.
    std::vector<char> straight;
    ConformResult c = join_t_junctions(m, r.mesh, r.vertex_points, r.straight_vertices, o.conform, &straight);
    MeshCheck chk;
    if (c.stats.strips > 0 && keeps_topology(m, want_chi, c.mesh, c.vertex_points, &chk)) {
      r.mesh = std::move(c.mesh);
      r.vertex_points = std::move(c.vertex_points);
      r.straight_vertices = std::move(straight);
      r.check = chk;
      r.joined_t_junctions = c.stats.strips;
      changed = true;
    }
  }
  if (o.triangulate) {
    changed = true;
    r.mesh = triangulate_faces(r.mesh);
    r.straight_vertices.assign(r.mesh.num_vertices(), 0);
    verify("triangulating");
  }
  // Cutting polygons into quads and triangles on a curved surface can leave
  // a piece facing away from the surface under it: repair once more (splits
  // and collapses keep the mesh conforming), keeping the unrepaired mesh
  // should the topology check disagree.
  if (o.repair_faces && changed) {
    std::vector<char> marks;
    if (features) marks = feature_marks(m, *features, r.vertex_points);
    const RepairFacesStats st = repair_keeping_topology(m, want_chi, o.repair, grid, r.mesh, r.vertex_points,
                                                        r.straight_vertices, features ? &marks : nullptr, r.check);
    r.repair.splits += st.splits;
    r.repair.collapses += st.collapses;
    r.repair.relocations += st.relocations;
    // What is left is of the mesh kept: the repaired one, or the one repaired before.
    r.repair.after = st.after;
  }
}

// The output kept, with faces still folded or degenerate: one more repair
// that may also move a corner part of the way along an edge
// (RepairFacesOptions::relocate_along_edges). It runs on the kept output
// only, after every attempt was judged, so it never changes which attempt
// is kept; an output without defects is left as it is.
void finish_repair(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                   const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                   RemeshResult& r) {
  if (!o.repair_faces || (r.repair.after.inverted.empty() && r.repair.after.degenerate.empty())) return;
  RepairFacesOptions ro = o.repair;
  ro.relocate_along_edges = true;
  std::vector<char> marks;
  if (features) marks = feature_marks(m, *features, r.vertex_points);
  const RepairFacesStats st = repair_keeping_topology(m, want_chi, ro, grid, r.mesh, r.vertex_points,
                                                      r.straight_vertices, features ? &marks : nullptr, r.check);
  r.repair.splits += st.splits;
  r.repair.collapses += st.collapses;
  r.repair.relocations += st.relocations;
  r.repair.after = st.after;
}

}  // namespace

RemeshResult remesh_with_field(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& options) {
  check_options(options);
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

  // Curvature does not change between attempts: estimate it once.
  std::unique_ptr<CurvatureField> curvature;
  if (options.alpha > 0) curvature = std::make_unique<CurvatureField>(estimate_curvature(m));
  double area = 0;
  for (Index f = 0; f < m.num_faces(); ++f) area += m.face_area(f);
  // A net of spacing h has about area / h^2 crossings, plus the ends of
  // stopped lines and fan centres: about 8% more on the shared test meshes,
  // hence the first estimate's factor (later attempts correct from the count).
  double h = options.spacing > 0 ? options.spacing : std::sqrt(1.08 * area / double(options.target_vertices));
  if (options.spacing == 0 && options.alpha > 0) {
    // The curvature-adaptive spacing is h times a factor below 1: a net has
    // about the integral of 1 / (h1 h2) vertices; scale h so that matches.
    const std::vector<double> ones(m.num_components(), 1.0);
    RemeshOptions unit = options;
    unit.critical_factor = 1.0;
    const SpacingField sf = spacing_for(m, curvature.get(), grad, h, seeds, unit, ones);
    double density = 0;
    for (Index f = 0; f < m.num_faces(); ++f) {
      double inv = 0;
      for (Index v : m.triangle(f)) inv += 1.0 / (sf.h1[v] * sf.h2[v]);
      density += m.face_area(f) * inv / 3.0;
    }
    if (density > 0) h *= std::sqrt(1.08 * density / double(options.target_vertices));
  }
  if (!(h > 0)) throw InputError("the mesh has zero area");
  // A spacing far below the input's resolution or above the model's size is not useful.
  if (h > m.bbox_diagonal()) throw OptionError("spacing " + std::to_string(h) + " is larger than the model (bounding-box diagonal " +
                                               std::to_string(m.bbox_diagonal()) + ")");
  if (h < 1e-6 * m.bbox_diagonal())
    throw OptionError("spacing " + std::to_string(h) + " is below 1e-6 of the model size: the output would be enormous");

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
  const std::vector<long> want_chi = [&] {
    std::vector<long> c;
    for (const auto& info : m.components()) c.push_back(info.euler_characteristic);
    return c;
  }();

  // The input's triangles in a grid for the repair's defect test, built once.
  std::shared_ptr<const InputTriangleGrid> grid;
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
  for (int attempt = 0; attempt < 16; ++attempt) {
    ++r.attempts;
    const SpacingField sf = spacing_for(m, curvature.get(), grad, h, seeds, options, component_scale, &local_scale);
    const VertexData<double>& hv = sf.h1;
    timer.done("spacing");
    const FlowNet net = place_flow_lines(m, u, grad.g1, sf.h1, sf.h2, seeded, po);
    timer.done("tracing", std::to_string(net.gradient.size()) + " gradient lines, " +
                              std::to_string(net.isolines.size()) + " isolines");
    ExtractResult ex = extract_mesh(m, u, grad.g2, net, seeded, hv, options.extraction, feature_ptr);
    // Nodes a rounding error apart make edges nobody can see and faces of no area.
    collapse_short_edges(ex.mesh, ex.vertex_points, ex.straight_vertices, 1e-6 * h, &ex.features);
    // The vertex count steering the spacing is the extraction's: the passes
    // below are local, and letting them steer would change which nets are
    // tried for reasons that have nothing to do with the spacing.
    const double count = double(ex.mesh.num_vertices());
    ChainSimplifyStats simplified;
    if (feature_ptr && options.simplify_chain_faces)
      simplified = simplify_chain_faces(m, feature_ptr, ex.mesh, ex.vertex_points, ex.straight_vertices, ex.features,
                                        options.chain_simplify);
    MeshCheck chk;
    std::vector<long> got_chi;
    const bool topo_ok = keeps_topology(m, want_chi, ex.mesh, ex.vertex_points, &chk, &got_chi);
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
    timer.done("extraction", std::to_string(ex.mesh.num_vertices()) + " vertices, " +
                                 std::to_string(ex.mesh.num_faces()) + " faces" + why);
    if (!topo_ok) {
      // The net missed part of the topology (a thin handle, a small part):
      // trace again with a finer spacing.
      // Failures are local (a thin handle or a tangle near a critical point), so
      // a slightly different net usually clears them.
      if (++retries > 10) break;
      // Feature chains add nodes and edges in tight places; when they keep
      // the net from cutting the surface into disks, go on without them
      // (reported) rather than fail.
      if (feature_ptr && retries == 6) {
        feature_ptr = nullptr;
        r.features_dropped = true;
        seeded.corners.clear();
      }
      // First a slightly different net at the same density (a perturbed stop
      // distance); if that fails too, a finer spacing where the output was wrong.
      if (retries % 2 == 1) {
        po.tau = options.tau * (1.0 + 0.04 * ((retries / 2) % 2 == 0 ? 1 : -1) * (1 + retries / 4));
        continue;
      }
      po.tau = options.tau;
      bool local = false;
      for (std::size_t c = 0; c < got_chi.size(); ++c)
        if (got_chi[c] != want_chi[c]) {
          component_scale[c] *= 0.9;
          local = true;
        }
      if (!local) h *= 0.95;
      continue;
    }
    const double err =
        options.spacing > 0 ? 0.0 : std::abs(count - double(options.target_vertices)) / double(options.target_vertices);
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
    const bool better = !have || folded.size() < best_bad || (folded.size() == best_bad && err < best_err);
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
    }
    if (refine) {
      ++refinements;
      ++r.fold_refinements;
      if (err > 0.04) h *= std::sqrt(count / double(options.target_vertices));
      continue;
    }
    if (err <= 0.04) break;
    h *= std::sqrt(count / double(options.target_vertices));
  }
  if (!have)
    throw InternalError("no valid output mesh could be built (the flow-line net does not cut the surface into disks); "
                        "try a smaller spacing");
  if ((options.conforming || options.triangulate || options.join_t_junctions) && !best_processed) {
    post_process(m, want_chi, options, skeleton, options.repair_faces ? repair_grid() : nullptr, r);
    timer.done(options.conforming ? "conforming" : options.triangulate ? "triangulate" : "t-junctions",
               std::to_string(r.mesh.num_vertices()) + " vertices, " + std::to_string(r.mesh.num_faces()) + " faces" +
                   (options.conforming ? std::string()
                                       : ", " + std::to_string(r.joined_t_junctions) + " stopped lines joined"));
  }
  if (options.repair_faces) finish_repair(m, want_chi, options, skeleton, repair_grid(), r);
  r.u = std::move(u);
  return r;
}

RemeshField solve_remesh_field(const PreparedMesh& input, const VertexConstraints& constraints,
                               const RemeshOptions& options) {
  check_options(options);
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
