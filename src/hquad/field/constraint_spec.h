#pragma once
// Constraints as the user states them (paper section 7), before they are
// tied to mesh vertices. Vertex indices are 0-based into the input file's
// vertex list as read, before any preparation step.
#include <optional>
#include <string>
#include <vector>

#include "hquad/types.h"

namespace hquad {

/// A constraint value: a number, or the global minimum (0) / maximum (1).
struct ConstraintValue {
  enum class Kind { Number, Min, Max } kind = Kind::Number;
  double number = 0.0;
  /// The value the harmonic field takes: "min" is 0, "max" is 1.
  double resolve() const { return kind == Kind::Min ? 0.0 : kind == Kind::Max ? 1.0 : number; }
};

/// One point: a vertex index, or a 3-D position snapped to the nearest
/// surface point's closest vertex.
struct PointConstraint {
  std::optional<std::size_t> vertex;
  std::optional<Vec3> position;
  ConstraintValue value;
};

/// A curve (open) or loop (closed): vertex indices or 3-D positions, with
/// consecutive ones joined by shortest edge paths.
struct CurveConstraint {
  std::vector<std::size_t> vertices;
  std::vector<Vec3> positions;
  ConstraintValue value;
};

struct ConstraintSpec {
  std::vector<PointConstraint> points;
  std::vector<CurveConstraint> curves;
  std::vector<CurveConstraint> loops;
  bool empty() const { return points.empty() && curves.empty() && loops.empty(); }
};

}  // namespace hquad
