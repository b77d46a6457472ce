#pragma once
// Isoline flow lines (paper section 5.1.2): the exact level set u = level,
// traced edge to edge. With the tie-break "u(v) >= level counts as above" an
// isoline never passes through a vertex, crosses each triangle in exactly one
// segment, and closes on itself exactly on a closed surface.
#include "hquad/trace/gradient_flow.h"

namespace hquad {

/// True when the level set `level` crosses edge (a, b) under the tie-break.
inline bool level_crosses(double ua, double ub, double level) { return (ua >= level) != (ub >= level); }

/// Where the level set crosses halfedge h, as the parameter along h, kept a
/// hair inside (0, 1) so an isoline never touches a vertex.
double level_parameter(const TriMesh& mesh, const VertexData<double>& u, Index h, double level);

/// Traces the isoline through `start` (an edge point on an edge the level
/// crosses, or a face point; the level is u at `start` unless `level` is
/// given) in both directions. The result is closed (last point == first) when
/// the level set closes, otherwise it runs between its two stop points.
FlowLine trace_isoline(const TriMesh& mesh, const VertexData<double>& u, const SurfacePoint& start, double level,
                       const TraceOptions& options = {}, const PointFilter& filter = nullptr);

/// One direction only: from `start` into the face of halfedge `into` (which
/// must be a halfedge of the start point's edge, or the face containing a face
/// point, given as any halfedge of that face). Used for walks of a set length.
FlowLine trace_isoline_half(const TriMesh& mesh, const VertexData<double>& u, const SurfacePoint& start,
                            double level, Index into, const TraceOptions& options = {},
                            const PointFilter& filter = nullptr);

}  // namespace hquad
