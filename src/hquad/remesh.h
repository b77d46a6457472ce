#pragma once
// The remeshing pipeline: field -> gradient -> spacing -> flow lines ->
// extraction -> checks. Each stage is its own module; this file only chains
// them and times each one.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hquad/postprocess/check_mesh.h"
#include "hquad/postprocess/conforming.h"
#include "hquad/extract/flow_graph.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/postprocess/simplify_chain_faces.h"
#include "hquad/postprocess/pair_odd_faces.h"
#include "hquad/postprocess/split_into_quads.h"
#include "hquad/field/critical_points.h"
#include "hquad/field/harmonic.h"
#include "hquad/mesh/prepare.h"
#include "hquad/refine_coarse_input.h"
#include "hquad/spacing/curvature.h"
#include "hquad/trace/seeding.h"

namespace hquad {

struct RemeshOptions {
  /// Isotropic spacing h in model units. 0 = choose h so the output has about
  /// `target_vertices` vertices. Default 0.
  double spacing = 0;
  /// Wanted output vertex count when `spacing` is 0 (hit within 10% by
  /// estimating h from the area and correcting). Default 5000.
  std::size_t target_vertices = 5000;
  /// A sizing field: the wanted spacing at each vertex of the prepared mesh
  /// (#V values in model units, finite and > 0), replacing the constant h
  /// (paper section 5.3; alpha still applies on top, eq. 13). Empty (the
  /// default) = one h everywhere. With `target_vertices` > 0 the whole field
  /// is scaled (ratios kept) to hit that count; with `target_vertices` 0 it
  /// is used as given. Not with `spacing`.
  VertexData<double> sizing;
  /// With a sizing field: a line running into a coarser region stops when
  /// its neighbours are this many times h away (PlacementOptions::growing_tau)
  /// rather than tau times, so the spacing follows the field there too.
  /// Default 0.75. Without a sizing field tau applies throughout.
  double sizing_growing_tau = 0.9;
  /// Curvature sensitivity alpha of paper eq. 13; 0 = isotropic. Default 1:
  /// at the same vertex count it brings the Hausdorff distance to the input
  /// down by a third on the shared meshes (docs/PERFORMANCE.md).
  double alpha = 1;
  /// Stop distance factor tau (paper: 0.5). Default 0.5.
  double tau = 0.5;
  /// Laplacian weights of the harmonic field. Default cotan.
  LaplacianWeights weights = LaplacianWeights::Cotan;
  /// When cotan weights create extrema at unconstrained vertices (negative
  /// weights on obtuse triangles, paper section 9.3), solve again with
  /// mean-value weights, which cannot. Default true.
  bool mean_value_fallback = true;
  /// Near critical points h is multiplied by this (paper section 5.3). Default 0.8.
  double critical_factor = 0.8;
  /// Keep sharp features (paper section 5.4): input edges whose dihedral
  /// angle exceeds feature_angle_deg are followed by output edges and their
  /// corners are output vertices. Default true.
  bool features = true;
  /// Dihedral angle threshold in degrees for feature edges. Default 40.
  double feature_angle_deg = 40.0;
  /// Feature chains shorter than this many times h that end at a dart (or are
  /// closed) are noise and ignored. Default 2.
  double feature_min_chain = 2.0;
  /// Post-process to a conforming mesh of quads and triangles (paper 6.2):
  /// T-junctions resolved, polygons beyond four sides cut. Default false.
  bool conforming = false;
  /// Split or collapse output faces that are inverted relative to the input
  /// surface or degenerate, right after extraction (postprocess/repair_faces.h).
  /// Default true.
  bool repair_faces = true;
  RepairFacesOptions repair;
  /// When faces stay folded after the repair (a net coarser than a thin part
  /// under it; with `conforming`, after the conforming step and its repair),
  /// trace again with the spacing 0.7 times finer within 1.5 h of them, at
  /// most this many times; the output with the fewest folded faces (then
  /// nearest the target count) is kept. 0 = never. Default 3.
  std::size_t max_fold_refinements = 3;
  ConformOptions conform;
  /// Relative distance to target_vertices within which a round counts as on
  /// target: such a round is kept over one off target even with more faces
  /// left folded. Default 0.08 (the joined T-junctions add a few percent
  /// after the round is chosen; the promise is 10%).
  double target_band = 0.08;
  /// When the output after the post-processes is still more than
  /// `final_count_tolerance` off target (the passes after the rounds add or
  /// remove vertices), the rounds run again once for a target scaled by
  /// that miss, and the output nearer the target is kept (not after a run
  /// that used more than half of max_attempts, unless quads_only).
  /// Default 0.09.
  double final_count_tolerance = 0.09;
  /// Tracing rounds at most (spacing corrections, topology retries and fold
  /// refinements together). Default 16.
  int max_attempts = 16;
  /// Rounds whose output failed the topology check, at most, before the
  /// best one is completed with input triangles (below). Default 10.
  int max_topology_retries = 10;
  /// With features, after this many failed rounds in a row the chains are
  /// dropped (reported as features_dropped). Default 6.
  int feature_retries = 6;
  /// The spacing correction keeps h within this factor of the first
  /// estimate (either way): the vertex count goes as 1 / h^2, so 4 allows
  /// 16 times the estimated density; a net that stays far off the target
  /// beyond that (a surface the net cannot follow) is not traced ever finer.
  /// Default 4.
  double max_spacing_change = 4.0;
  /// A component whose net fails the topology check and which is tiny
  /// (fewer input vertices than `small_component_vertices`, or less area
  /// than `small_component_area` h^2: no room for a net of its own) is
  /// output as its own input triangles instead of failing the round; so is
  /// any component still failing when the topology retries run out, in the
  /// round that failed on the fewest (report: input_components_kept).
  /// Larger parts are first traced again finer. Defaults 24 and 4.
  Index small_component_vertices = 24;
  double small_component_area = 4.0;
  /// A minor part (an input component with at most `minor_part_area` of
  /// the largest component's area) whose net at the round's spacing would
  /// have fewer than `part_vertices` vertices (the integral of
  /// 1.08 / (h1 h2) over it) is traced with a spacing of its own, the
  /// round's field on it scaled to about that many, so it gets a real net
  /// rather than a few large faces wrapped round it (the octopus's eyes).
  /// Its vertices do not follow h: the first estimate and the count
  /// correction leave them out, and the other parts are made coarser to
  /// pay for them. 0 = off (also the minimal meshes below: small parts no
  /// net fits keep all their input triangles); off with quads_only, whose
  /// split or pairing of the minimal meshes' triangles and coarser main net
  /// undid the gain (parts are spaced as before there). Defaults 64 (a cube-like net of 3 by 3 quads
  /// a side has 56) and 0.25.
  double part_vertices = 64;
  double minor_part_area = 0.25;
  /// A minor part whose net faces as the input on less than this fraction
  /// of its area (wrapped round a part whose sheets are closer than the
  /// lines' stop distance) is written as a minimal mesh of the net's vertex
  /// count instead (minimal_part_mesh.h); so is a part with a spacing of
  /// its own whose net has less than half its count. Default 0.95.
  double minor_net_facing = 0.95;
  /// A minor part whose net would have fewer than `minimal_part_below`
  /// vertices at the largest part's mean spacing, isotropic (its area
  /// below about 3 of those spacings squared: a sphere less than one
  /// across) is
  /// written as a minimal mesh of its own instead of a net: its input
  /// triangles collapsed onto input vertices (minimal_part_mesh.h) down to
  /// `minimal_part_vertices` vertices, closed, outward facing and with
  /// volume where the part has (report: minimal_parts). Small parts whose
  /// net fails are written the same way, with about the vertices a net
  /// would give them. Defaults 3 and 8.
  double minimal_part_below = 3.0;
  Index minimal_part_vertices = 8;
  /// After a round whose output is not a manifold, from the
  /// `defect_refinement_after`-th failed round on, make the spacing 0.8
  /// times finer within 1.5 h of the offending vertices (cumulative, at
  /// most 0.3 times) instead of making their whole component finer. The
  /// earlier rounds perturb the net and refine whole components, as before
  /// (on the octopus, refining around the defects from the first failure
  /// trades 0.6% of quads and 0.35 degrees of angle deviation for a lower
  /// Hausdorff distance). Defaults true and 6.
  bool refine_around_defects = true;
  int defect_refinement_after = 6;
  /// After a failed round on an input with boundary loops, make the
  /// spacing 0.8 times finer within 1.5 h of the failure at once, where it
  /// lies within 1.5 h of a boundary loop: the output's non-manifold
  /// vertices or, in an output that is a manifold with the wrong Euler
  /// characteristic, the corners of its faces turned against the input
  /// (lines ending on a loop smaller than h that cross each other). Such a
  /// round perturbs nothing else (report: boundary_refinements). Default
  /// true.
  bool refine_near_boundary_defects = true;
  /// Dissolve the output's interior vertices of valence two (a bend in the
  /// common side of two faces; postprocess/dissolve_valence_two.h) where
  /// that keeps the topology and turns no face against the input; feature
  /// vertices stay. Not with quads_only or triangulate. Report:
  /// valence_two_dissolved. Default true.
  bool dissolve_valence_two = true;
  /// After a failed round whose output is a manifold without a non-manifold
  /// vertex to point at, make the components whose Euler characteristic is
  /// off 0.8 times finer at once (a handle or tube no line went round),
  /// instead of a round with a perturbed stop distance first. Default true.
  bool refine_unlocated_handles = true;
  /// Split the input's triangles 1-to-4 first where they are many spacings
  /// wide (refine_coarse_input.h), so the net can be seeded densely enough;
  /// the output still lies on (and refers to) the input. Default true.
  bool refine_coarse_input = true;
  CoarseInputOptions coarse_input;
  /// Without `conforming`: carry stopped flow lines on through the quads
  /// beyond to another stopped line (or the boundary) where they meet end to
  /// end, so both T-junctions become proper corners and the pentagons quads
  /// (the strips of the conforming step, nothing else of it). Default true.
  bool join_t_junctions = true;
  /// Split every face into triangles at the end (quads along the shorter
  /// diagonal), after the conforming step when both are asked. Default false.
  bool triangulate = false;
  /// Every output face a quad, all new vertices on the input surface (on
  /// the chain or boundary for edges along one). The net is made conforming
  /// first (as with `conforming`, which it implies), made all quads as
  /// `quads_method` says, and the target count steers on the final vertex
  /// count. Contradicts `triangulate` (OptionError). Default false.
  bool quads_only = false;
  /// How quads_only makes every face a quad.
  enum class QuadsMethod {
    /// The net at twice the spacing; every polygon split into quads around
    /// its centre through its edge midpoints (postprocess/split_into_quads.h):
    /// fewer irregular vertices than the default output. The default.
    SplitEveryFace,
    /// The net at the count the output's steering leaves room for (the
    /// strips add 29-56% on the shared meshes); its conforming mesh's
    /// triangles paired through strips of quads (postprocess/pair_odd_faces.h):
    /// fewer folded faces than the split and mostly a lower Hausdorff
    /// distance, but more irregular vertices than the default output
    /// (docs/PERFORMANCE.md). `--quads-method pair`.
    PairTriangles,
  };
  QuadsMethod quads_method = QuadsMethod::SplitEveryFace;
  SplitIntoQuadsOptions quads_split;
  PairOddFacesOptions quads_pairing;
  PlacementOptions placement;
  ExtractOptions extraction;
  /// Triangles and pentagons left where feature chains cut the net are made
  /// quads by moving net vertices onto the chains and dropping chain and
  /// boundary nodes where those stay straight (postprocess/simplify_chain_faces.h;
  /// with features only). Default true.
  bool simplify_chain_faces = true;
  ChainSimplifyOptions chain_simplify;
  /// A bound on the two-sided Hausdorff distance between input and output,
  /// as a fraction of the input's bounding-box diagonal (measured on
  /// `deviation_samples` points of each surface,
  /// postprocess/surface_deviation.h; the rounds aim at 0.9 of it, as
  /// another sample can find a peak higher). The first round uses the spacing or
  /// target given; each further round shrinks a sizing field around the
  /// input faces where the measured distance exceeds the bound (by about the
  /// square root of bound / distance, graded so it changes by at most
  /// 0.3 h per unit of length), until it holds. 0 (default) = no bound.
  double max_deviation = 0;
  /// Vertex budget of the bound: an output with more vertices that still
  /// misses it is an OptionError naming the deviation reached. 0 (default)
  /// = 10 times the target count (or the first round's count when a spacing
  /// or a sizing field sets it).
  std::size_t max_vertices = 0;
  /// Rounds of the bound at most (default 12; the knot needs 9 to 10).
  int max_deviation_rounds = 12;
  /// Sample points per surface for the bound (default 200000, qmeval's).
  std::size_t deviation_samples = 200000;
  /// Called after each stage with its name and seconds (the CLI prints these).
  std::function<void(const std::string& stage, double seconds, const std::string& detail)> progress;
  /// Asked at every stage boundary and before every tracing round; when it
  /// returns true the remesh stops by throwing Cancelled (a front end that
  /// replaces a running remesh by a newer one). Empty: never. The output of
  /// a run that is not cancelled does not depend on it.
  std::function<bool()> cancelled;
  /// Keep the flow lines of the net the output was built from in
  /// RemeshResult::flow_lines (a viewer's overlay). Default false: they cost
  /// memory and nothing else reads them.
  bool keep_flow_lines = false;
  /// The curvature of the prepared mesh the remesh is given, when it was
  /// estimated already (the API estimates it beside the field solve, which
  /// it does not depend on); empty = estimated here. It must be of that
  /// mesh: one with another vertex count is an InternalError. Not an input
  /// a user sets: the output is the same with or without it.
  std::shared_ptr<const CurvatureField> curvature;
  /// The input's triangles in a grid for the face repair's closest-triangle
  /// queries, when it was built already (the API builds it beside the field
  /// solve, which it does not depend on); empty, or one built on another
  /// mesh = built here when the repair first needs it. Not an input a user
  /// sets: the output is the same with or without it.
  std::shared_ptr<const InputTriangleGrid> input_grid;
};

/// One traced flow line as a polyline, for display.
struct TracedLine {
  int family = 0;                ///< 0 = gradient line, 1 = isoline
  std::vector<Vec3> points;      ///< model coordinates, in tracing order
};

struct RemeshResult {
  PolyMesh mesh;                            ///< model coordinates
  std::vector<SurfacePoint> vertex_points;  ///< each output vertex as a point of the input surface
  std::vector<char> straight_vertices;      ///< 1 at ends of stopped lines (T-junctions, L corners)
  double spacing = 0;                       ///< the h used
  CriticalCounts critical;                  ///< of the field
  MeshCheck check;                          ///< topology of the output
  ExtractStats extraction;
  /// Feature skeleton used (empty when features are off).
  std::size_t feature_chains = 0, feature_corners = 0, feature_edges = 0;
  /// True when no valid net could be built with the feature chains, so the
  /// output was built without them.
  bool features_dropped = false;
  ChainSimplifyStats chain_simplify;  ///< of the pass along feature chains
  ConformStats conform;  ///< of the conforming step, when it ran
  std::size_t joined_t_junctions = 0;  ///< strips joining stopped lines (join_t_junctions)
  SplitIntoQuadsStats quads_split;     ///< of the split into quads, with quads_only (SplitEveryFace)
  PairOddFacesStats quads_pairing;     ///< of the pairing of triangles, with quads_only (PairTriangles)
  RepairFacesStats repair;  ///< of the face repair of the output kept
  std::size_t gradient_lines = 0, isolines = 0;
  int attempts = 0;                         ///< tracing rounds (spacing corrections and retries)
  std::size_t fold_refinements = 0;         ///< rounds made finer around faces left folded
  std::size_t boundary_refinements = 0;     ///< failed rounds made finer around a failure near a boundary loop
  std::size_t valence_two_dissolved = 0;    ///< interior vertices of valence two removed from the output
  /// Input components written from their input triangles, all of them or
  /// collapsed to a minimal mesh (minimal_parts): no net fitted them.
  std::size_t input_components_kept = 0;
  /// Of those, components that are not small but whose net failed in every
  /// round (a warning: the output is not remeshed there).
  std::size_t failed_components_kept = 0;
  /// Of input_components_kept, parts written as a minimal mesh of their own
  /// (collapsed input triangles) rather than all their input triangles.
  std::size_t minimal_parts = 0;
  /// Minor parts traced with a spacing of their own (RemeshOptions::part_vertices).
  std::size_t own_spacing_parts = 0;
  /// The fewest vertices any valid output of the input has (vertex_floor.h:
  /// every component at least its smallest valid mesh); a target below it
  /// cannot be met, and the CLI warns.
  std::size_t vertex_floor = 0;
  /// With RemeshOptions::max_deviation: the two-sided distance measured on
  /// the output, as fractions of the bounding-box diagonal, and the rounds
  /// it took (0 and 0 without a bound).
  double deviation_input_to_output = 0, deviation_output_to_input = 0;
  int deviation_rounds = 0;
  /// 1-to-4 splits of a coarse input before tracing (0: none).
  int input_subdivisions = 0;
  std::vector<std::pair<std::string, double>> stage_seconds;
  VertexData<double> u;                     ///< the field on the input mesh
  LaplacianWeights weights_used = LaplacianWeights::Cotan;
  Index spurious_extrema = 0;               ///< unconstrained extrema of the first (cotan) field
  /// The net of the output kept (with RemeshOptions::keep_flow_lines; empty
  /// otherwise, and for the rare output completed from a failed round).
  std::vector<TracedLine> flow_lines;
};

/// The harmonic field as remesh() computes it: with options.weights, and
/// again with mean-value weights when cotan weights give extrema at
/// unconstrained vertices (and options.mean_value_fallback is set).
struct RemeshField {
  VertexData<double> u;
  LaplacianWeights weights_used = LaplacianWeights::Cotan;
  Index spurious_extrema = 0;  ///< unconstrained extrema of the cotan field
  double seconds = 0;
};
RemeshField solve_remesh_field(const PreparedMesh& input, const VertexConstraints& constraints,
                               const RemeshOptions& options = {});

/// Throws OptionError for options remesh() refuses (spacing, target count,
/// alpha, tau, feature angle, ... out of range), before any work: what a
/// front end checks when it accepts a request and runs it later.
void check_remesh_options(const RemeshOptions& options);

/// Remeshes the prepared input under the given constraints (already resolved
/// to mesh vertices; see resolve_constraints / diameter_constraints).
/// Throws OptionError on bad options, ConstraintError / SolverError from the
/// field, InternalError when no valid output could be built.
RemeshResult remesh(const PreparedMesh& input, const VertexConstraints& constraints, const RemeshOptions& options = {});

/// The spacing h the first tracing round starts from at each vertex of the
/// prepared mesh (model units): the constant h for `options.spacing` or the
/// target count (with alpha, scaled as the pipeline does so the count comes
/// out right), or the sizing field, scaled to the target when one is set;
/// before eq. 13 and the critical-point factor, which apply on top. Written
/// as a sizing file it gives the same output as the options it came from
/// with the same target count. Throws as remesh_with_field does.
VertexData<double> pipeline_sizing(const PreparedMesh& input, const VertexData<double>& u,
                                   const RemeshOptions& options = {});

/// Remeshes with an already computed field u (e.g. one read back from a file).
RemeshResult remesh_with_field(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& options = {});

}  // namespace hquad
