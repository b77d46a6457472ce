#pragma once
// Two-sided Hausdorff distance between the input surface and an output
// polygon mesh, measured on a dense deterministic sample of both surfaces
// (every vertex, plus points spread over each triangle by area; output
// quads split along their shorter diagonal and other polygons fanned from
// their first corner, as triangulate_faces and the evaluator do).
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct SurfaceDeviationOptions {
  /// Sample points per surface, spread by area (>= 1; default 200000, as
  /// qmeval samples by default); each surface's vertices are sampled too.
  std::size_t samples = 200000;
  /// Samples farther than this (model units) from the other surface are
  /// listed in SurfaceDeviation::far_input_faces (0 = none listed).
  double far_distance = 0;
};

struct SurfaceDeviation {
  /// Largest distance (model units) from a sample of the input to the
  /// output surface, and from a sample of the output to the input.
  double input_to_output = 0, output_to_input = 0;
  /// Input faces holding, or nearest to, a sample of either surface that is
  /// farther than options.far_distance from the other (ascending, unique),
  /// with the largest such distance at each (model units).
  std::vector<Index> far_input_faces;
  std::vector<double> far_distances;
};

/// Measures how far `output` (model coordinates) and the input `m` (whose
/// positions are recentred: model = position + origin) stray from each
/// other. An empty output gives infinite distances. Deterministic (no
/// random numbers) and independent of the thread count.
SurfaceDeviation measure_surface_deviation(const TriMesh& m, const PolyMesh& output,
                                           const SurfaceDeviationOptions& options = {});

}  // namespace hquad
