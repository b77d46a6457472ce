#pragma once
// The spacing the pipeline traces with: the seeds of the field's critical
// structure, the per-vertex spacings h1, h2 of each round (paper section
// 5.3, with the per-component and local refinement factors of earlier
// rounds), and the local refinement around output vertices.
// Internal to the pipeline (remesh.cpp), not part of the library's API.
#include <vector>

#include "hquad/remesh.h"
#include "hquad/field/gradient.h"
#include "hquad/spacing/curvature.h"
#include "hquad/spacing/spacing_field.h"

namespace hquad {

/// The input's surface area (model units^2): the sum of its face areas, in
/// face order (so every caller gets the same bits).
double surface_area(const TriMesh& m);

/// The isotropic first estimate of the spacing (model units) of a net with
/// `vertices` vertices on `area`: a net of spacing h has about area / h^2
/// crossings, plus the ends of stopped lines and fan centres, about 8% more
/// on the shared test meshes: sqrt(1.08 * area / vertices). The one formula
/// behind the first round's h, the coarse-input test and the default
/// cluster radius of the automatic constraints (5 of it).
double area_spacing(double area, double vertices);

}  // namespace hquad

namespace hquad::remesh_detail {

/// Seeds for the placement from the critical sets of u (a saddle plateau is
/// seeded at its vertex with the most sign changes).
CriticalSeeds seeds_from(const TriMesh& m, const CriticalPoints& cp, const VertexData<double>& u);

/// The directional curvature (eq. 13's h-independent part) of the field's
/// gradient `grad` with the spacing's default smoothing: estimated once per
/// field for all rounds and the first estimate (spacing_for). `given`
/// (optional) is the mesh's curvature when the caller already estimated it.
DirectionalCurvature spacing_curvature(const TriMesh& m, const GradientField& grad,
                                       const CurvatureField* given = nullptr);

/// How spacing_for spaces an input component.
enum class PartSpacing : char {
  Shared,   ///< the round's spacing (capped so each part gets a few rings of lines)
  Own,      ///< a minor part with a spacing of its own (RemeshOptions::part_vertices)
  Minimal,  ///< a minor part far below one spacing: a minimal mesh, no net (minimal_part_below)
};

/// Per input component: how it is spaced and the vertices its net should
/// get (1.08 times the integral of 1 / (h1 h2) over it, with its own
/// spacing where it has one).
struct PartSpacings {
  std::vector<PartSpacing> kind;
  std::vector<double> net_vertices;
  /// 1 for a minor part (at most RemeshOptions::minor_part_area of the
  /// largest component's area), whatever its kind.
  std::vector<char> minor;
  /// The vertices a part would get at the largest part's mean spacing,
  /// isotropic (its share of the target by area; 0 when not classified).
  std::vector<double> shared_vertices;
  /// The vertices of the Own and Minimal parts together (the net's count for
  /// the first, minimal_part_vertices for the second): the count that does
  /// not follow h.
  double fixed_vertices() const;
  bool any() const;
};

/// Per-vertex spacings h1, h2 for spacing h (curvature optional: the
/// directional curvature of the field's g1, g2, computed once for every
/// round, see DirectionalCurvature), capped on
/// small components so each still gets a few rings of lines, times
/// scale[component] and local[v] (optional; empty = 1). `sizing` (optional;
/// empty = 1) is the user's field relative to h (sizing_factors): it
/// multiplies h before the cap, as a finer or coarser h there would.
/// Minor parts whose net would get fewer than o.part_vertices vertices
/// are scaled to about that many (not capped; at most half the target's
/// count for all of them together) or, below o.minimal_part_below, marked
/// for a minimal mesh: `parts` (optional) receives how each component was
/// spaced. A single component is always Shared, so is every part with
/// o.part_vertices 0.
SpacingField spacing_for(const TriMesh& m, const DirectionalCurvature* curvature, double h,
                         const CriticalSeeds& seeds, const RemeshOptions& o, const std::vector<double>& scale,
                         const std::vector<double>* local = nullptr, const std::vector<double>* sizing = nullptr,
                         PartSpacings* parts = nullptr);

/// A sizing field (#V, model units) as factors of its reference spacing
/// `*reference`: the constant h with the same vertex count (the area over
/// the integral of 1 / h^2), so the pipeline's h-based lengths (stop
/// distances, merge radii) keep their meaning. A constant field gives
/// factors of exactly 1 and its value as reference. Empty in, empty out.
std::vector<double> sizing_factors(const TriMesh& m, const VertexData<double>& sizing, double* reference);

/// Multiplies local[v] by `factor` (at least 0.3 in all) within `radius`
/// along the input's edges of the given output vertices (`points[k]` on the
/// input); `local` is sized to the input on first use.
void refine_around(const TriMesh& m, const std::vector<SurfacePoint>& points, const std::vector<Index>& vertices,
                   double radius, double factor, std::vector<double>& local);

/// Those of the given output vertices (`points[k]` on the input) within
/// `radius` along the input's edges of a boundary vertex of the input, in
/// the order given.
std::vector<Index> near_input_boundary(const TriMesh& m, const std::vector<SurfacePoint>& points,
                                       const std::vector<Index>& vertices, double radius);

/// The vertices the parts that follow h should get when `fixed` of the
/// `target` go to parts that do not (spacings of their own, minimal
/// meshes): the rest, but at least a quarter of the target and at least
/// `floor` (their vertex floor, vertex_floor.h). Where the fixed parts take
/// nearly all of it (a target near the input's vertex floor) the rest still
/// gets a net of its own instead of a spacing ever coarser (the beetle's
/// body with 35 rims at 28 vertices: every round failed and refined to
/// 486), or a spacing correction with nothing to aim at.
double shared_target_vertices(double target, double fixed, double floor = 0);

/// The vertices the spacing correction of the rounds aims the net at when
/// `fixed` of the output's vertices belong to small components that failed
/// and were kept: shared_target_vertices of o.target_vertices where those
/// are minimal meshes (spaces_parts(o)), whose counts stay what they are
/// whatever h does; the plain rest, o.target_vertices - fixed, where they
/// are kept as their input triangles (spaces_parts off: quads only, and a
/// symmetric part, RemeshOptions::part_vertices 0). A finer net can still
/// trace such a component and drop its input triangles, a coarser one fails
/// on it again: a rest of 0 or less refines h (the correction's factor 0.5),
/// where a quarter of the target coarsened it past the part's size (the
/// octopus about y at 200 vertices: a half eye of 935 input vertices kept,
/// h from 0.12 to 0.33 in two rounds, faces of 17 and 21 corners across the part
/// with an edge between seam vertices that no mirror welds).
double correction_target_vertices(const RemeshOptions& o, double fixed);

/// Minor parts get spacings of their own and minimal meshes
/// (RemeshOptions::part_vertices > 0), not with quads_only: its split or
/// pairing of the minimal meshes' triangles and its coarser main net undid
/// what they gain (the octopus: T-junctions, the pairing's count off by a
/// half), so there parts are spaced as before.
bool spaces_parts(const RemeshOptions& o);

/// With quads_only and the split of every face (the default method).
bool split_every_face(const RemeshOptions& o);
/// With quads_only and the pairing of triangles (--quads-method pair).
bool pairs_triangles(const RemeshOptions& o);

/// The vertex count the net itself should have for the target: with
/// quads_only every polygon is split into quads afterwards, V + E + F
/// vertices, about four times the net's (E ~ 2V and F ~ V in a quad net).
/// With the pairing of triangles the net is the output's, a few percent
/// short of it (the strips' new vertices), which quads_only_count includes.
double net_target_vertices(const RemeshOptions& o);

/// The output's vertex count with quads_only, exact for a conforming mesh
/// (`marks`: its feature vertices, or null).
double quads_only_count(const PolyMesh& mesh, const std::vector<char>* marks, const RemeshOptions& o);

/// h stays as given (no correction towards a count): a spacing, or a sizing
/// field without a target.
bool fixed_spacing(const RemeshOptions& o);

/// The spacing the first round traces with: the one given, the sizing
/// field's reference when it is used as given, or the estimate for the
/// target count (`sizing`: the field's factors, empty = none; `curvature`:
/// see spacing_curvature, null with alpha 0).
double first_spacing(const TriMesh& m, const DirectionalCurvature* curvature, const CriticalSeeds& seeds,
                     const std::vector<double>& sizing, double sizing_reference, const RemeshOptions& options);

}  // namespace hquad::remesh_detail
