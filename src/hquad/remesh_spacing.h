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

namespace hquad::remesh_detail {

/// Seeds for the placement from the critical sets of u (a saddle plateau is
/// seeded at its vertex with the most sign changes).
CriticalSeeds seeds_from(const TriMesh& m, const CriticalPoints& cp, const VertexData<double>& u);

/// Per-vertex spacings h1, h2 for spacing h (curvature optional), capped on
/// small components so each still gets a few rings of lines, times
/// scale[component] and local[v] (optional; empty = 1). `sizing` (optional;
/// empty = 1) is the user's field relative to h (sizing_factors): it
/// multiplies h before the cap, as a finer or coarser h there would.
SpacingField spacing_for(const TriMesh& m, const CurvatureField* curvature, const GradientField& grad, double h,
                         const CriticalSeeds& seeds, const RemeshOptions& o, const std::vector<double>& scale,
                         const std::vector<double>* local = nullptr, const std::vector<double>* sizing = nullptr);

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

}  // namespace hquad::remesh_detail
