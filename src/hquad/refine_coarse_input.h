#pragma once
// Upsampling a coarse input: where the input's triangles are many spacings
// wide (a single triangle, a tetrahedron, a low-poly model asked for more
// vertices than it has), flow lines are seeded only where they cross input
// edges, so the net stays sparse and the spacing correction shrinks h without
// end. Splitting every triangle into four (edge midpoints, positions on the
// input surface, the field interpolated linearly, so the surface and u are
// unchanged) gives the seeding the points it needs; output vertices are then
// mapped back onto the input's own faces.
#include <array>
#include <vector>

#include "hquad/mesh/prepare.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

struct CoarseInputOptions {
  /// The input is coarse when its median edge is longer than this many
  /// spacings. Default 6: every shared test mesh at its default target is
  /// at most 3 (eight_hole, the coarsest, 2.98; knot 2.06; the others below
  /// 1.2), a single triangle asked for 5000 vertices is at about 100.
  double coarse_edges = 6.0;
  /// Subdivide until the median edge is at most this many spacings. Default 2.
  double target_edges = 2.0;
  /// Never subdivide beyond this many levels (each multiplies the faces by 4)
  /// or past this many faces. Defaults 8 and 4,000,000.
  int max_levels = 8;
  std::size_t max_faces = 4000000;
};

/// Number of 1-to-4 subdivision levels for spacing h (0: the input is fine
/// enough, or refining it would exceed the limits).
int coarse_input_levels(const TriMesh& m, double h, const CoarseInputOptions& options = {});

/// The input split `levels` times, with where each fine face lies in the input.
struct RefinedInput {
  /// The finer mesh (same origin; the input's vertices keep their ids, edge
  /// midpoints follow), with the input's repair report.
  PreparedMesh prepared;
  /// u interpolated linearly at the new vertices (the same function).
  VertexData<double> u;
  /// Per fine face: the input face it lies in, and its corners' barycentric
  /// coordinates in that face (dyadic fractions, so exact).
  std::vector<Index> parent_face;
  std::vector<std::array<Vec3, 3>> corner_bary;
  /// Per fine vertex: a fine face holding it and its corner there.
  std::vector<std::pair<Index, int>> vertex_corner;
};

/// Throws InternalError if u does not match the input.
RefinedInput refine_input(const PreparedMesh& input, const VertexData<double>& u, int levels);

/// The same point as a point of the input mesh (a vertex, an edge point or a
/// face point of the input, whichever it exactly is).
SurfacePoint to_input_point(const TriMesh& input, const RefinedInput& refined, const SurfacePoint& p);

}  // namespace hquad
