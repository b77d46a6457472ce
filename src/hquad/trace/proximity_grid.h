#pragma once
// A hash grid of line segments for the "too close to a line of the same
// family" test of evenly spaced line placement (paper section 5.2). Where the
// spacing varies widely (a refined sizing field), one cell width cannot suit
// every query: cells as wide as the largest radius hold many segments each in
// the finest parts. The grid then keeps several levels of cells, each half as
// wide as the one above, and a query scans the level matched to its radius.
#include <cstdint>
#include <vector>

#include "hquad/types.h"

namespace hquad {

/// Work done by proximity queries, counted where a caller asks for it (tests
/// and benchmarks; the counts are deterministic, unlike timings).
struct ProximityQueryCounts {
  std::uint64_t queries = 0;   ///< calls of any_within / nearest
  std::uint64_t cells = 0;     ///< non-empty cells whose segments were examined
  std::uint64_t segments = 0;  ///< segments whose distance to the query point was computed
};

class ProximityGrid {
 public:
  /// One level of cells `cell` wide, in mesh units (about the largest query radius).
  explicit ProximityGrid(double cell);

  /// Levels of cells from `coarsest` wide (about the largest query radius)
  /// halving down to the last one at least twice `finest` (about the
  /// smallest query radius; a segment is entered in every cell of every
  /// level its bounding box touches, so not far below a segment's length).
  /// A query scans the finest level at least twice its radius wide.
  /// finest >= coarsest / 4 gives the one-level grid. At most 12 levels.
  ProximityGrid(double coarsest, double finest);

  /// Adds segment a-b of line `line_id`; `normal` is the unit normal of the
  /// face the segment lies in (segments on a sheet facing away are ignored by
  /// queries, so two sides of a thin part do not stop each other's lines).
  void add_segment(const Vec3& a, const Vec3& b, const Vec3& normal, Index line_id);

  /// True when some segment whose normal does not point away from `normal` lies
  /// within `radius` of p. Segments of `ignore_line` are skipped. The answer
  /// does not depend on the levels; `counts` (if given) adds the work done.
  bool any_within(const Vec3& p, const Vec3& normal, double radius, Index ignore_line = kInvalid,
                  ProximityQueryCounts* counts = nullptr) const;

  /// Distance from p to the nearest such segment, at most `radius` (returns radius if none is closer).
  double nearest(const Vec3& p, const Vec3& normal, double radius, Index ignore_line = kInvalid,
                 ProximityQueryCounts* counts = nullptr) const;

  std::size_t num_segments() const { return segments_.size(); }
  std::size_t num_levels() const { return levels_.size(); }

 private:
  struct Segment {
    Vec3 a, b, n;
    Index line;
  };
  // One level: cells `cell` wide in an open-addressing table (a power of two
  // of slots, at most half full): keys and index per slot (index kInvalid
  // where empty), lists per cell. Queries only ask whether or how near, so
  // the order of the lists does not matter; they are kept in insertion order
  // all the same.
  struct Level {
    double cell = 1.0;
    std::vector<std::uint64_t> keys;
    std::vector<Index> index;
    std::vector<std::vector<Index>> lists;

    std::int64_t coord(double x) const;
    // Squared distance from p to cell c along one axis, the cell widened by
    // `margin` on both sides; margin(p) makes it a lower bound despite rounding.
    double margin(const Vec3& p) const;
    double gap2(double p, double margin, std::int64_t c) const;
    // The segments of the cell with key k (null if none), and the list to add to.
    const std::vector<Index>* find(std::uint64_t k) const;
    std::vector<Index>& insert(std::uint64_t k);
    std::size_t slot(std::uint64_t k) const;
  };
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z);
  // The finest level whose cells are at least 2 * radius wide (the coarsest if none is).
  const Level& level_for(double radius) const;
  std::vector<Segment> segments_;
  std::vector<Level> levels_;  // coarsest first
};

/// Distance from p to segment a-b.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace hquad
