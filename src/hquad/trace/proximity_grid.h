#pragma once
// A uniform hash grid of line segments for the "too close to a line of the
// same family" test of evenly spaced line placement (paper section 5.2).
#include <cstdint>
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

  std::size_t num_segments() const { return segments_; }

 private:
  struct Segment {
    Vec3 a, b, n;
    Index line;
  };
  std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const;
  std::int64_t coord(double x) const;
  // Squared distance from p to cell c along one axis, the cell widened by
  // `margin` on both sides; margin(p) makes it a lower bound despite rounding.
  double margin(const Vec3& p) const;
  double gap2(double p, double margin, std::int64_t c) const;
  // The segments of the cell with key k (null if none), and the list to add to.
  // A ball around a segment (its midpoint, half its length): a query first
  // reads these, 32 bytes a segment, and only the segments whose ball is
  // within reach.
  struct Ball {
    Vec3 c;
    double r;
  };
  struct Cell {
    std::vector<Ball> balls;
    std::vector<Segment> segments;  // the same order as balls
  };
  const Cell* cell(std::uint64_t k) const;
  Cell& cell_for_insert(std::uint64_t k);
  std::size_t slot(std::uint64_t k) const;
  double cell_;
  std::size_t segments_ = 0;
  // Cells in an open-addressing table (a power of two of slots, at most half
  // full): keys_ and index_ per slot (index_ kInvalid where empty), lists_
  // per cell. Queries only ask whether or how near, so the order of the lists
  // does not matter; they are kept in insertion order all the same.
  // A cell holds copies of its segments, not their ids: a query then reads
  // each cell's segments in sequence, where loading them through ids from
  // one array of all segments was most of its time (cache misses; a segment
  // in two cells is stored twice). Their balls come first and rule most of
  // them out.
  std::vector<std::uint64_t> keys_;
  std::vector<Index> index_;
  std::vector<Cell> lists_;
};

/// Distance from p to segment a-b.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace hquad
