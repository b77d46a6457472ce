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
  const Segment seg{a, b, normal, line_id};
  const Ball ball{0.5 * (a + b), 0.5 * (b - a).norm()};
  ++segments_;
  const std::int64_t x0 = coord(std::min(a.x(), b.x())), x1 = coord(std::max(a.x(), b.x()));
  const std::int64_t y0 = coord(std::min(a.y(), b.y())), y1 = coord(std::max(a.y(), b.y()));
  const std::int64_t z0 = coord(std::min(a.z(), b.z())), z1 = coord(std::max(a.z(), b.z()));
  for (std::int64_t x = x0; x <= x1; ++x)
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t z = z0; z <= z1; ++z) {
        Cell& c = cell_for_insert(key(x, y, z));
        c.balls.push_back(ball);
        c.segments.push_back(seg);
      }
}

double ProximityGrid::margin(const Vec3& p) const {
  // Far more than the rounding of floor(q / cell) and of a segment's
  // distance, so a point q of a segment within r of p never lies in a cell
  // whose widened box is r or more away from p.
  return 1e-9 * (cell_ + p.cwiseAbs().maxCoeff());
}

double ProximityGrid::gap2(double p, double margin, std::int64_t c) const {
  const double lo = double(c) * cell_ - margin, hi = double(c + 1) * cell_ + margin;
  const double d = p < lo ? lo - p : p > hi ? p - hi : 0.0;
  return d * d;
}

const ProximityGrid::Cell* ProximityGrid::cell(std::uint64_t k) const {
  if (index_.empty()) return nullptr;
  const std::size_t s = slot(k);
  return index_[s] == kInvalid ? nullptr : &lists_[index_[s]];
}

std::size_t ProximityGrid::slot(std::uint64_t k) const {
  const std::size_t mask = keys_.size() - 1;
  std::size_t s = std::size_t((k * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
  while (index_[s] != kInvalid && keys_[s] != k) s = (s + 1) & mask;
  return s;
}

ProximityGrid::Cell& ProximityGrid::cell_for_insert(std::uint64_t k) {
  if (2 * (lists_.size() + 1) > keys_.size()) {
    // Grow the open-addressing table at half load.
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<Index> index = std::move(index_);
    keys_.assign(std::max<std::size_t>(64, 2 * keys.size()), 0);
    index_.assign(keys_.size(), kInvalid);
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (index[i] != kInvalid) {
        const std::size_t t = slot(keys[i]);
        keys_[t] = keys[i];
        index_[t] = index[i];
      }
  }
  const std::size_t s = slot(k);
  if (index_[s] == kInvalid) {
    keys_[s] = k;
    index_[s] = Index(lists_.size());
    lists_.emplace_back();
  }
  return lists_[index_[s]];
}

double ProximityGrid::nearest(const Vec3& p, const Vec3& normal, double radius, Index ignore_line) const {
  double best = radius;
  const double eps = margin(p);
  const std::int64_t r = std::int64_t(std::ceil(radius / cell_));
  const std::int64_t cx = coord(p.x()), cy = coord(p.y()), cz = coord(p.z());
  for (std::int64_t x = cx - r; x <= cx + r; ++x) {
    const double gx = gap2(p.x(), eps, x);
    for (std::int64_t y = cy - r; y <= cy + r; ++y) {
      const double gxy = gx + gap2(p.y(), eps, y);
      for (std::int64_t z = cz - r; z <= cz + r; ++z) {
        // A cell no nearer than the best so far cannot improve it (the
        // minimum does not depend on the order cells are scanned in).
        if (gxy + gap2(p.z(), eps, z) >= best * best) continue;
        const Cell* c = cell(key(x, y, z));
        if (!c) continue;
        for (std::size_t k = 0; k < c->balls.size(); ++k) {
          // A segment whose ball is no nearer than the best so far (widened
          // by the margin, far beyond the rounding of both distances) cannot
          // improve it.
          const Ball& ball = c->balls[k];
          const double reach = best + eps + ball.r;
          if ((p - ball.c).squaredNorm() >= reach * reach) continue;
          const Segment& s = c->segments[k];
          // Opposite sheets of a thin part have normals pointing apart: they never stop each other.
          if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
          best = std::min(best, point_segment_distance(p, s.a, s.b));
        }
      }
    }
  }
  return best;
}

bool ProximityGrid::any_within(const Vec3& p, const Vec3& normal, double radius, Index ignore_line) const {
  // The same scan as nearest(), but it stops at the first segment close
  // enough, nearest cells first. Most of the 26 neighbours lie wholly beyond
  // a radius below the cell width: no segment in them can be within it, so
  // they are skipped by their distance alone.
  const double eps = margin(p), radius2 = radius * radius;
  const std::int64_t r = std::int64_t(std::ceil(radius / cell_));
  const std::int64_t cx = coord(p.x()), cy = coord(p.y()), cz = coord(p.z());
  for (std::int64_t ring = 0; ring <= r; ++ring)
    for (std::int64_t x = cx - ring; x <= cx + ring; ++x) {
      const double gx = gap2(p.x(), eps, x);
      if (gx >= radius2) continue;
      for (std::int64_t y = cy - ring; y <= cy + ring; ++y) {
        const double gxy = gx + gap2(p.y(), eps, y);
        if (gxy >= radius2) continue;
        const bool on_ring = std::abs(x - cx) == ring || std::abs(y - cy) == ring;
        for (std::int64_t z = cz - ring; z <= cz + ring; z += on_ring || ring == 0 ? 1 : 2 * ring) {
          if (gxy + gap2(p.z(), eps, z) >= radius2) continue;
          const Cell* c = cell(key(x, y, z));
          if (!c) continue;
          for (std::size_t k = 0; k < c->balls.size(); ++k) {
            // Ruled out by its ball, as in nearest().
            const Ball& ball = c->balls[k];
            const double reach = radius + eps + ball.r;
            if ((p - ball.c).squaredNorm() >= reach * reach) continue;
            const Segment& s = c->segments[k];
            if (s.line == ignore_line || s.n.dot(normal) < -0.3) continue;
            if (point_segment_distance(p, s.a, s.b) < radius) return true;
          }
        }
      }
    }
  return false;
}

}  // namespace hquad
