#pragma once
// Ties user constraints (input-file vertex ids, 3-D positions, curves and
// loops) to vertices of the prepared mesh.
#include "hquad/field/constraint_spec.h"
#include "hquad/field/harmonic.h"
#include "hquad/mesh/prepare.h"

namespace hquad {

struct ResolveOptions {
  /// A position farther than this fraction of the bounding-box diagonal from
  /// the surface is an error (it was probably meant for another model or
  /// coordinate system). Default 0.02.
  double max_distance = 0.02;
};

/// Resolves every point, curve and loop to constrained mesh vertices. Curve
/// and loop vertices (or snapped positions) are joined by shortest edge paths;
/// a loop is closed from its last vertex back to its first.
/// Throws ConstraintError naming the item ("points[1]", "loops[0]") when a
/// vertex does not exist or belongs to no face, a position is far from the
/// surface, a curve crosses between components, or one vertex is given two
/// different values.
VertexConstraints resolve_constraints(const ConstraintSpec& spec, const PreparedMesh& prepared,
                                      const ResolveOptions& options = {});

/// Two constraints per connected component: the minimum (0) and maximum (1)
/// at the two ends of an approximate surface diameter (double Dijkstra sweep).
VertexConstraints diameter_constraints(const TriMesh& mesh);

}  // namespace hquad
