#include "hquad/trace/proximity_grid.h"

#include <algorithm>
#include <cmath>

namespace hquad {

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0 ? (p - a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

ProximityGrid::ProximityGrid(double cell) : cell_(cell > 0 ? cell : 1.0) {}

std::int64_t ProximityGrid::coord(double x) const { return std::int64_t(std::floor(x / cell_)); }

std::uint64_t ProximityGrid::key(std::int64_t x, std::int64_t y, std::int64_t z) const {
  // 21 bits per axis: recentred coordinates over cells of about tau*h never come near 2^20.
  const std::uint64_t m = (1u << 21) - 1;
  return (std::uint64_t(x) & m) | ((std::uint64_t(y) & m) << 21) | ((std::uint64_t(z) & m) << 42);
}

void ProximityGrid::add_segment(const Vec3& a, const Vec3& b, const Vec3& normal, Index line_id) {
  const Index id = Index(segments_.size());
  segments_.push_back({a, b, normal, line_id});
  const std::int64_t x0 = coord(std::min(a.x(), b.x())), x1 = coord(std::max(a.x(), b.x()));
  const std::int64_t y0 = coord(std::min(a.y(), b.y())), y1 = coord(std::max(a.y(), b.y()));
  const std::int64_t z0 = coord(std::min(a.z(), b.z())), z1 = coord(std::max(a.z(), b.z()));
  for (std::int64_t x = x0; x <= x1; ++x)
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t z = z0; z <= z1; ++z) cells_[key(x, y, z)].push_back(id);
}

double ProximityGrid::nearest(const Vec3& p, const Vec3& normal, double radius, Index ignore_line) const {
  double best = radius;
  const std::int64_t r = std::int64_t(std::ceil(radius / cell_));
  const std::int64_t cx = coord(p.x()), cy = coord(p.y()), cz = coord(p.z());
  for (std::int64_t x = cx - r; x <= cx + r; ++x)
    for (std::int64_t y = cy - r; y <= cy + r; ++y)
      for (std::int64_t z = cz - r; z <= cz + r; ++z) {
        auto it = cells_.find(key(x, y, z));
        if (it == cells_.end()) continue;
        for (Index id : it->second) {
          const Segment& s = segments_[id];
          // Opposite sheets of a thin part have normals pointing apart: they never stop each other.
          if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
          best = std::min(best, point_segment_distance(p, s.a, s.b));
        }
      }
  return best;
}

bool ProximityGrid::any_within(const Vec3& p, const Vec3& normal, double radius, Index ignore_line) const {
  // The same scan as nearest(), but it stops at the first segment close enough,
  // nearest cells first.
  const std::int64_t r = std::int64_t(std::ceil(radius / cell_));
  const std::int64_t cx = coord(p.x()), cy = coord(p.y()), cz = coord(p.z());
  for (std::int64_t ring = 0; ring <= r; ++ring)
    for (std::int64_t x = cx - ring; x <= cx + ring; ++x)
      for (std::int64_t y = cy - ring; y <= cy + ring; ++y)
        for (std::int64_t z = cz - ring; z <= cz + ring; ++z) {
          if (std::max({std::abs(x - cx), std::abs(y - cy), std::abs(z - cz)}) != ring) continue;
          auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (Index id : it->second) {
            const Segment& s = segments_[id];
            if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
            if (point_segment_distance(p, s.a, s.b) < radius) return true;
          }
        }
  return false;
}

}  // namespace hquad
