#include "hquad/trace/proximity_grid.h"

#include <algorithm>
#include <cmath>

namespace hquad {

namespace {
// Twelve levels span cell widths of 2^11 = 2048 to one: far more than any
// sizing field the pipeline builds (a refined field spans tens), and a bound
// on the memory a wild pair of widths could ask for.
constexpr std::size_t kMaxLevels = 12;
}  // namespace

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0 ? (p - a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

ProximityGrid::ProximityGrid(double cell) : ProximityGrid(cell, cell) {}

ProximityGrid::ProximityGrid(double coarsest, double finest) {
  double c = coarsest > 0 && std::isfinite(coarsest) ? coarsest : 1.0;
  levels_.emplace_back();
  levels_.back().cell = c;
  // Halve while the next level is still at least twice `finest`: queries
  // scan cells at least twice their radius (see level_for), so no finer
  // level would ever be scanned.
  while (levels_.size() < kMaxLevels && finest > 0 && 0.5 * c >= 2 * finest) {
    c *= 0.5;
    levels_.emplace_back();
    levels_.back().cell = c;
  }
}

std::int64_t ProximityGrid::Level::coord(double x) const { return std::int64_t(std::floor(x / cell)); }

std::uint64_t ProximityGrid::key(std::int64_t x, std::int64_t y, std::int64_t z) {
  // 21 bits per axis: recentred coordinates over cells of about tau*h never
  // come near 2^20. Were two cells to share a key, their lists would merge:
  // queries measure every segment of a list, so only their cost would change.
  const std::uint64_t m = (1u << 21) - 1;
  return (std::uint64_t(x) & m) | ((std::uint64_t(y) & m) << 21) | ((std::uint64_t(z) & m) << 42);
}

void ProximityGrid::add_segment(const Vec3& a, const Vec3& b, const Vec3& normal, Index line_id) {
  const Index id = Index(segments_.size());
  segments_.push_back({a, b, normal, line_id});
  for (Level& l : levels_) {
    const std::int64_t x0 = l.coord(std::min(a.x(), b.x())), x1 = l.coord(std::max(a.x(), b.x()));
    const std::int64_t y0 = l.coord(std::min(a.y(), b.y())), y1 = l.coord(std::max(a.y(), b.y()));
    const std::int64_t z0 = l.coord(std::min(a.z(), b.z())), z1 = l.coord(std::max(a.z(), b.z()));
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y)
        for (std::int64_t z = z0; z <= z1; ++z) l.insert(key(x, y, z)).push_back(id);
  }
}

double ProximityGrid::Level::margin(const Vec3& p) const {
  // Far more than the rounding of floor(q / cell) and of a segment's
  // distance, so a point q of a segment within r of p never lies in a cell
  // whose widened box is r or more away from p.
  return 1e-9 * (cell + p.cwiseAbs().maxCoeff());
}

double ProximityGrid::Level::gap2(double p, double margin, std::int64_t c) const {
  const double lo = double(c) * cell - margin, hi = double(c + 1) * cell + margin;
  const double d = p < lo ? lo - p : p > hi ? p - hi : 0.0;
  return d * d;
}

const std::vector<Index>* ProximityGrid::Level::find(std::uint64_t k) const {
  if (index.empty()) return nullptr;
  const std::size_t s = slot(k);
  return index[s] == kInvalid ? nullptr : &lists[index[s]];
}

std::size_t ProximityGrid::Level::slot(std::uint64_t k) const {
  const std::size_t mask = keys.size() - 1;
  std::size_t s = std::size_t((k * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
  while (index[s] != kInvalid && keys[s] != k) s = (s + 1) & mask;
  return s;
}

std::vector<Index>& ProximityGrid::Level::insert(std::uint64_t k) {
  if (2 * (lists.size() + 1) > keys.size()) {
    // Grow the open-addressing table at half load.
    std::vector<std::uint64_t> old_keys = std::move(keys);
    std::vector<Index> old_index = std::move(index);
    keys.assign(std::max<std::size_t>(64, 2 * old_keys.size()), 0);
    index.assign(keys.size(), kInvalid);
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_index[i] != kInvalid) {
        const std::size_t t = slot(old_keys[i]);
        keys[t] = old_keys[i];
        index[t] = old_index[i];
      }
  }
  const std::size_t s = slot(k);
  if (index[s] == kInvalid) {
    keys[s] = k;
    index[s] = Index(lists.size());
    lists.emplace_back();
  }
  return lists[index[s]];
}

const ProximityGrid::Level& ProximityGrid::level_for(double radius) const {
  // Cells at least twice as wide as the radius: the ball around the point
  // touches about 3 of them on average (27 at most), each holding the
  // segments of a region a few radii across, not of one as wide as the
  // largest spacing. Cells as narrow as the radius would hold a quarter of
  // the segments but the ball would touch about 8, each a table look-up.
  for (std::size_t k = levels_.size(); k-- > 1;)
    if (levels_[k].cell >= 2 * radius) return levels_[k];
  return levels_[0];
}

double ProximityGrid::nearest(const Vec3& p, const Vec3& normal, double radius, Index ignore_line,
                              ProximityQueryCounts* counts) const {
  if (counts) ++counts->queries;
  const Level& l = level_for(radius);
  double best = radius;
  const double eps = l.margin(p);
  const std::int64_t r = std::int64_t(std::ceil(radius / l.cell));
  const std::int64_t cx = l.coord(p.x()), cy = l.coord(p.y()), cz = l.coord(p.z());
  for (std::int64_t x = cx - r; x <= cx + r; ++x) {
    const double gx = l.gap2(p.x(), eps, x);
    for (std::int64_t y = cy - r; y <= cy + r; ++y) {
      const double gxy = gx + l.gap2(p.y(), eps, y);
      for (std::int64_t z = cz - r; z <= cz + r; ++z) {
        // A cell no nearer than the best so far cannot improve it (the
        // minimum does not depend on the order cells are scanned in).
        if (gxy + l.gap2(p.z(), eps, z) >= best * best) continue;
        const std::vector<Index>* ids = l.find(key(x, y, z));
        if (!ids) continue;
        if (counts) ++counts->cells;
        for (Index id : *ids) {
          const Segment& s = segments_[id];
          // Opposite sheets of a thin part have normals pointing apart: they never stop each other.
          if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
          if (counts) ++counts->segments;
          best = std::min(best, point_segment_distance(p, s.a, s.b));
        }
      }
    }
  }
  return best;
}

bool ProximityGrid::any_within(const Vec3& p, const Vec3& normal, double radius, Index ignore_line,
                               ProximityQueryCounts* counts) const {
  // The same scan as nearest(), but it stops at the first segment close
  // enough, nearest cells first. Most of the 26 neighbours lie wholly beyond
  // a radius below the cell width: no segment in them can be within it, so
  // they are skipped by their distance alone.
  if (counts) ++counts->queries;
  const Level& l = level_for(radius);
  const double eps = l.margin(p), radius2 = radius * radius;
  const std::int64_t r = std::int64_t(std::ceil(radius / l.cell));
  const std::int64_t cx = l.coord(p.x()), cy = l.coord(p.y()), cz = l.coord(p.z());
  for (std::int64_t ring = 0; ring <= r; ++ring)
    for (std::int64_t x = cx - ring; x <= cx + ring; ++x) {
      const double gx = l.gap2(p.x(), eps, x);
      if (gx >= radius2) continue;
      for (std::int64_t y = cy - ring; y <= cy + ring; ++y) {
        const double gxy = gx + l.gap2(p.y(), eps, y);
        if (gxy >= radius2) continue;
        const bool on_ring = std::abs(x - cx) == ring || std::abs(y - cy) == ring;
        for (std::int64_t z = cz - ring; z <= cz + ring; z += on_ring || ring == 0 ? 1 : 2 * ring) {
          if (gxy + l.gap2(p.z(), eps, z) >= radius2) continue;
          const std::vector<Index>* ids = l.find(key(x, y, z));
          if (!ids) continue;
          if (counts) ++counts->cells;
          for (Index id : *ids) {
            const Segment& s = segments_[id];
            if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
            if (counts) ++counts->segments;
            if (point_segment_distance(p, s.a, s.b) < radius) return true;
          }
        }
      }
    }
  return false;
}

}  // namespace hquad
