#include "hquad/mesh/triangulate_polygon.h"

#include <cmath>

namespace hquad {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Point p strictly inside or on the triangle (a, b, c), which is CCW.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(b - a, p - a) >= 0 && cross2(c - b, p - b) >= 0 && cross2(a - c, p - c) >= 0;
}

}  // namespace

std::vector<Triangle> triangulate_polygon(const std::vector<Vec3>& positions, const Index* v,
                                          std::size_t n) {
  std::vector<Triangle> out;
  if (n < 3) return out;
  out.reserve(n - 2);
  if (n == 3) {
    out.push_back({v[0], v[1], v[2]});
    return out;
  }
  Vec3 normal = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) normal += positions[v[i]].cross(positions[v[(i + 1) % n]]);
  const double len = normal.norm();
  auto fan = [&] {
    out.clear();
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({v[0], v[i], v[i + 1]});
    return out;
  };
  if (!(len > 0) || !std::isfinite(len)) return fan();
  normal /= len;
  const Vec3 ax = (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
  const Vec3 ay = normal.cross(ax);
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = Vec2(positions[v[i]].dot(ax), positions[v[i]].dot(ay));

  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  // O(n^2) clipping is fine: input polygons and output faces have few corners.
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t best = m;
    double best_quality = -1;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
      const Vec2 &a = p[ia], &b = p[ib], &c = p[ic];
      const double area2 = cross2(b - a, c - a);
      if (area2 <= 0) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const std::size_t q = ring[j];
        if (q == ia || q == ib || q == ic) continue;
        if (in_triangle(p[q], a, b, c)) empty = false;
      }
      if (!empty) continue;
      // Prefer the best-shaped ear (largest min angle proxy: area over longest edge squared).
      const double l = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      const double quality = area2 / l;
      if (quality > best_quality) {
        best_quality = quality;
        best = k;
      }
    }
    if (best == m) {
      // No ear (self-intersecting or degenerate polygon): fan the rest so the
      // result still covers the polygon's corners with consistent orientation.
      for (std::size_t i = 1; i + 1 < ring.size(); ++i)
        out.push_back({v[ring[0]], v[ring[i]], v[ring[i + 1]]});
      return out;
    }
    out.push_back({v[ring[(best + m - 1) % m]], v[ring[best]], v[ring[(best + 1) % m]]});
    ring.erase(ring.begin() + static_cast<long>(best));
  }
  out.push_back({v[ring[0]], v[ring[1]], v[ring[2]]});
  return out;
}

}  // namespace hquad
