#pragma once
// A uniform hash grid of line segments for the "too close to a line of the
// same family" test of evenly spaced line placement (paper section 5.2).
#include <unordered_map>
#include <vector>

#include "hquad/types.h"

namespace hquad {

class ProximityGrid {
 public:
  /// `cell` is the grid spacing in mesh units (about the largest query radius).
  explicit ProximityGrid(double cell);

  /// Adds segment a-b of line `line_id`; `normal` is the unit normal of the
  /// face the segment lies in (segments on a sheet facing away are ignored by
  /// queries, so two sides of a thin part do not stop each other's lines).
  void add_segment(const Vec3& a, const Vec3& b, const Vec3& normal, Index line_id);

  /// True when some segment whose normal does not point away from `normal` lies
  /// within `radius` of p. Segments of `ignore_line` are skipped.
  bool any_within(const Vec3& p, const Vec3& normal, double radius, Index ignore_line = kInvalid) const;

  /// Distance from p to the nearest such segment, at most `radius` (returns radius if none is closer).
  double nearest(const Vec3& p, const Vec3& normal, double radius, Index ignore_line = kInvalid) const;

  std::size_t num_segments() const { return segments_.size(); }

 private:
  struct Segment {
    Vec3 a, b, n;
    Index line;
  };
  std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const;
  std::int64_t coord(double x) const;
  double cell_;
  std::vector<Segment> segments_;
  std::unordered_map<std::uint64_t, std::vector<Index>> cells_;
};

/// Distance from p to segment a-b.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace hquad
