#pragma once
// Flow lines (paper section 5.1): polylines on the surface whose points lie
// on mesh vertices or edges (or inside a face where a line starts), with the
// face each segment crosses.
#include <vector>

#include "hquad/trace/surface_point.h"

namespace hquad {

enum class Family : std::uint8_t { Gradient = 0, Isoline = 1 };

/// Why a traced flow line ended at one of its ends.
enum class StopReason : std::uint8_t {
  None,            ///< not ended (still being traced)
  ReachedExtremum, ///< gradient line at a local minimum/maximum (vertex or flat set)
  HitBoundary,     ///< reached a boundary edge or vertex
  TooClose,        ///< came within tau * h of another line of its family
  Closed,          ///< isoline closed on itself
  MaxLength,       ///< walked the requested length (orthogonal walks for seeding)
  Stalled,         ///< no progress possible (zero gradient, step limit)
};

struct FlowLine {
  Family family = Family::Gradient;
  double level = 0.0;                ///< isolines: the value of u along the line
  std::vector<SurfacePoint> points;  ///< at least 2 for a usable line
  std::vector<double> u;             ///< u at each point
  std::vector<Index> faces;          ///< faces[i] contains the segment points[i] -> points[i+1]
  bool closed = false;               ///< isoline loop: the last point equals the first
  StopReason start_reason = StopReason::None, end_reason = StopReason::None;

  std::size_t num_segments() const { return faces.size(); }
  /// Total length in mesh units.
  double length(const TriMesh& m) const;
};

}  // namespace hquad
