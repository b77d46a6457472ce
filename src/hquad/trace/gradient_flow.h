#pragma once
// Gradient flow lines (paper section 5.1.1): follow g1 = grad u triangle by
// triangle, with the vertex rule (leave through the steepest option) and the
// converging-edge rule (slide along the edge towards larger u).
#include <functional>
#include <limits>

#include "hquad/trace/flow_line.h"

namespace hquad {

/// Decides whether a line may continue to point p (mesh coordinates), whose
/// segment lies in `face`. Returning false stops the line (StopReason::TooClose).
using PointFilter = std::function<bool(const Vec3& p, Index face)>;

struct TraceOptions {
  /// Stop after this arc length (the end point is cut exactly); infinity = no limit.
  double max_length = std::numeric_limits<double>::infinity();
  /// Proximity filters sample long segments every `sample_step` (mesh units; 0 = endpoints only).
  double sample_step = 0.0;
  /// Faces where |grad u| is below this count as flat: gradient lines and
  /// isolines end there (0 = never). See flat_gradient_threshold().
  double min_gradient = 0.0;
};

/// A gradient magnitude that is flat to rounding for field u on this mesh:
/// 1e-7 of the field's range over the bounding-box diagonal. Where |grad u|
/// is below it (a dead-end protrusion far from every constraint) the direction
/// is noise and a line there would wander.
double flat_gradient_threshold(const TriMesh& mesh, const VertexData<double>& u);

/// Counts of the special cases met, so tests can check each one is exercised.
struct GradientTraceStats {
  std::size_t vertex_passes = 0;   ///< the line met a vertex (vertex rule)
  std::size_t edge_slides = 0;     ///< converging case: followed an edge
  std::size_t face_steps = 0;      ///< regular triangle crossings
};

/// Traces a half gradient line from `start` (vertex, edge or face point)
/// ascending (`sign` = +1) or descending (-1). The result starts at `start`.
/// `allowed_first` restricts the first step from a vertex start to the
/// outgoing halfedges in that CCW range [first, last] of the vertex fan (and
/// the corners of their faces); the range may wrap past the vertex's first
/// halfedge. Used to leave a saddle into one sector; pass {kInvalid, kInvalid}
/// for none. A line that reaches a saddle vertex other than its start (one
/// whose neighbours change between above and below at least 4 times, no ties;
/// 3 runs at a boundary vertex) ends there with ReachedExtremum: it is a
/// separatrix of that saddle, and no line passes through a saddle (section 5.2).
/// A line the filter stops (TooClose) ends inside the face where it first
/// fails, at a face point within options.sample_step / 32 of that place (the
/// segment's length / 32 without sampling), not at the last edge it crossed.
FlowLine trace_gradient(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1,
                        const SurfacePoint& start, int sign, const TraceOptions& options = {},
                        const PointFilter& filter = nullptr, GradientTraceStats* stats = nullptr,
                        std::pair<Index, Index> allowed_first = {kInvalid, kInvalid});

}  // namespace hquad
