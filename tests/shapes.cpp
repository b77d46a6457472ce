#include "shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

namespace hquad::shapes {

std::vector<double> Shape::xyz() const {
  std::vector<double> out;
  out.reserve(3 * positions.size());
  for (const Vec3& p : positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

std::vector<std::vector<Index>> Shape::face_lists() const {
  std::vector<std::vector<Index>> out;
  out.reserve(triangles.size());
  for (const Triangle& t : triangles) out.push_back({t[0], t[1], t[2]});
  return out;
}

PolyMesh Shape::poly() const {
  PolyMesh p;
  p.positions = positions;
  for (const Triangle& t : triangles) p.add_face({t[0], t[1], t[2]});
  return p;
}

Shape grid(int nx, int ny, double w, double h, bool alternate) {
  Shape s;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) s.positions.emplace_back(w * i / nx, h * j / ny, 0.0);
  auto id = [&](int i, int j) { return Index(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (!alternate || (i + j) % 2 == 0) {
        s.triangles.push_back({a, b, c});
        s.triangles.push_back({a, c, d});
      } else {
        s.triangles.push_back({a, b, d});
        s.triangles.push_back({b, c, d});
      }
    }
  return s;
}

Shape uv_sphere(int n_lat, int n_lon, double r) {
  Shape s;
  const double pi = M_PI;
  s.positions.emplace_back(0, 0, -r);
  for (int k = 1; k < n_lat; ++k) {
    const double th = -pi / 2 + pi * k / n_lat;
    for (int i = 0; i < n_lon; ++i) {
      const double ph = 2 * pi * i / n_lon;
      s.positions.emplace_back(r * std::cos(th) * std::cos(ph), r * std::cos(th) * std::sin(ph), r * std::sin(th));
    }
  }
  s.positions.emplace_back(0, 0, r);
  const Index top = Index(s.positions.size() - 1);
  auto id = [&](int k, int i) { return Index(1 + (k - 1) * n_lon + (i % n_lon)); };
  for (int i = 0; i < n_lon; ++i) s.triangles.push_back({0, id(1, i + 1), id(1, i)});
  for (int k = 1; k + 1 < n_lat; ++k)
    for (int i = 0; i < n_lon; ++i) {
      s.triangles.push_back({id(k, i), id(k, i + 1), id(k + 1, i + 1)});
      s.triangles.push_back({id(k, i), id(k + 1, i + 1), id(k + 1, i)});
    }
  for (int i = 0; i < n_lon; ++i) s.triangles.push_back({id(n_lat - 1, i), id(n_lat - 1, i + 1), top});
  return s;
}

Shape icosphere(int levels) {
  Shape s;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  s.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : s.positions) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.positions.push_back((s.positions[a] + s.positions[b]).normalized());
      return mid[key] = Index(s.positions.size() - 1);
    };
    std::vector<Triangle> next;
    for (const Triangle& f : s.triangles) {
      const Index a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    s.triangles = std::move(next);
  }
  return s;
}

Shape cylinder(int n_around, int n_along, double radius, double height) {
  Shape s;
  for (int k = 0; k <= n_along; ++k)
    for (int i = 0; i < n_around; ++i) {
      const double ph = 2 * M_PI * i / n_around;
      s.positions.emplace_back(radius * std::cos(ph), radius * std::sin(ph), height * k / n_along);
    }
  auto id = [&](int k, int i) { return Index(k * n_around + (i % n_around)); };
  for (int k = 0; k < n_along; ++k)
    for (int i = 0; i < n_around; ++i) {
      s.triangles.push_back({id(k, i), id(k, i + 1), id(k + 1, i + 1)});
      s.triangles.push_back({id(k, i), id(k + 1, i + 1), id(k + 1, i)});
    }
  return s;
}

Shape torus(int n_major, int n_minor, double R, double r) {
  Shape s;
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      const double u = 2 * M_PI * i / n_major, v = 2 * M_PI * j / n_minor;
      s.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                               r * std::sin(v));
    }
  auto id = [&](int i, int j) { return Index((i % n_major) * n_minor + (j % n_minor)); };
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

Shape slab_with_holes(int genus, int sub) {
  const int nx = 2 * genus + 1, ny = 3;
  auto filled = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z != 0 || x >= nx || y >= ny) return false;
    return !(y == 1 && x % 2 == 1);
  };
  Shape s;
  std::map<std::tuple<int, int, int>, Index> ids;
  auto vid = [&](int x, int y, int z) {
    auto key = std::make_tuple(x, y, z);
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    s.positions.emplace_back(double(x) / sub, double(y) / sub, double(z) / sub);
    return ids[key] = Index(s.positions.size() - 1);
  };
  // For each filled voxel and each of its 6 sides facing an empty voxel, emit
  // a sub x sub grid of squares whose normal points out of the voxel.
  const int dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y) {
      if (!filled(x, y, 0)) continue;
      for (const auto& d : dirs) {
        if (filled(x + d[0], y + d[1], d[2])) continue;
        const int axis = d[0] ? 0 : d[1] ? 1 : 2;
        const int sign = d[0] + d[1] + d[2];
        const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
        int base[3] = {x * sub, y * sub, 0};
        if (sign > 0) base[axis] += sub;
        for (int i = 0; i < sub; ++i)
          for (int j = 0; j < sub; ++j) {
            Index q[4];
            const int du[4] = {i, i + 1, i + 1, i}, dv[4] = {j, j, j + 1, j + 1};
            for (int c = 0; c < 4; ++c) {
              int p[3] = {base[0], base[1], base[2]};
              p[ua] += du[c];
              p[va] += dv[c];
              q[c] = vid(p[0], p[1], p[2]);
            }
            // (ua, va, axis) is right-handed, so q is CCW seen from +axis.
            if (sign > 0) {
              s.triangles.push_back({q[0], q[1], q[2]});
              s.triangles.push_back({q[0], q[2], q[3]});
            } else {
              s.triangles.push_back({q[0], q[2], q[1]});
              s.triangles.push_back({q[0], q[3], q[2]});
            }
          }
      }
    }
  return s;
}

Shape box(int n, double size, double noise, unsigned seed) {
  Shape s;
  std::map<std::tuple<int, int, int>, Index> ids;
  std::vector<std::array<int, 3>> lattice;
  auto vid = [&](const int p[3]) {
    auto key = std::make_tuple(p[0], p[1], p[2]);
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    s.positions.emplace_back(size * p[0] / n, size * p[1] / n, size * p[2] / n);
    lattice.push_back({p[0], p[1], p[2]});
    return ids[key] = Index(s.positions.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          Index q[4];
          const int du[4] = {i, i + 1, i + 1, i}, dv[4] = {j, j, j + 1, j + 1};
          for (int c = 0; c < 4; ++c) {
            int p[3] = {0, 0, 0};
            p[axis] = sign > 0 ? n : 0;
            p[ua] = du[c];
            p[va] = dv[c];
            q[c] = vid(p);
          }
          // (ua, va, axis) is right-handed, so q is CCW seen from +axis.
          if (sign > 0) {
            s.triangles.push_back({q[0], q[1], q[2]});
            s.triangles.push_back({q[0], q[2], q[3]});
          } else {
            s.triangles.push_back({q[0], q[2], q[1]});
            s.triangles.push_back({q[0], q[3], q[2]});
          }
        }
    }
  if (noise > 0.0) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    for (std::size_t v = 0; v < s.positions.size(); ++v) {
      int extremal = 0, axis = 0;
      for (int c = 0; c < 3; ++c)
        if (lattice[v][c] == 0 || lattice[v][c] == n) ++extremal, axis = c;
      const double offset = noise * size / n * d(rng);  // drawn for every vertex: stable sequence
      if (extremal == 1) s.positions[v][axis] += offset;
    }
  }
  return s;
}

Shape capped_cylinder(int n_around, int n_along, int n_cap, double radius, double height) {
  Shape s = cylinder(n_around, n_along, radius, height);
  auto add_quad = [&](Index a, Index b, Index c, Index d, bool up) {  // a b c d CCW seen from +z
    if (up) {
      s.triangles.push_back({a, b, c});
      s.triangles.push_back({a, c, d});
    } else {
      s.triangles.push_back({a, c, b});
      s.triangles.push_back({a, d, c});
    }
  };
  for (bool up : {false, true}) {
    const double z = up ? height : 0.0;
    std::vector<Index> outer(n_around);
    for (int i = 0; i < n_around; ++i) outer[i] = Index((up ? n_along : 0) * n_around + i);
    for (int m = n_cap - 1; m >= 1; --m) {
      std::vector<Index> inner(n_around);
      for (int i = 0; i < n_around; ++i) {
        const double ph = 2 * M_PI * i / n_around, r = radius * m / n_cap;
        s.positions.emplace_back(r * std::cos(ph), r * std::sin(ph), z);
        inner[i] = Index(s.positions.size() - 1);
      }
      for (int i = 0; i < n_around; ++i) {
        const int k = (i + 1) % n_around;
        add_quad(outer[i], outer[k], inner[k], inner[i], up);
      }
      outer = inner;
    }
    s.positions.emplace_back(0.0, 0.0, z);
    const Index centre = Index(s.positions.size() - 1);
    for (int i = 0; i < n_around; ++i) {
      const Index a = outer[i], b = outer[(i + 1) % n_around];
      if (up)
        s.triangles.push_back({centre, a, b});
      else
        s.triangles.push_back({centre, b, a});
    }
  }
  return s;
}

Shape ridge_sheet(int nx, int ny, const std::vector<Segment2>& segments, double slope, double width) {
  Shape s = grid(nx, ny, nx, ny, true);
  for (Vec3& p : s.positions) {
    const Vec2 q(p.x(), p.y());
    double d = std::numeric_limits<double>::infinity();
    for (const Segment2& g : segments) {
      const Vec2 e = g.b - g.a;
      const double t = std::clamp((q - g.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (q - g.a - t * e).norm());
    }
    p.z() = slope * std::max(0.0, width - d);
  }
  return s;
}

Shape perturbed(Shape s, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  double scale = 0;
  for (const Triangle& t : s.triangles) scale += (s.positions[t[0]] - s.positions[t[1]]).norm();
  scale /= std::max<std::size_t>(1, s.triangles.size());
  for (Vec3& p : s.positions) p += amplitude * scale * Vec3(d(rng), d(rng), d(rng));
  return s;
}

Shape with_holes(Shape s, int holes, double radius) {
  if (holes == 0 || s.positions.empty()) return s;
  Vec3 lo = s.positions[0], hi = lo;
  for (const Vec3& p : s.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double r = radius * (hi - lo).norm();
  std::vector<Index> centres{0};
  std::vector<double> d(s.positions.size());
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = (s.positions[v] - s.positions[0]).norm();
  while (int(centres.size()) < holes) {
    const Index c = Index(std::max_element(d.begin(), d.end()) - d.begin());
    centres.push_back(c);
    for (std::size_t v = 0; v < d.size(); ++v) d[v] = std::min(d[v], (s.positions[v] - s.positions[c]).norm());
  }
  std::vector<Triangle> kept;
  for (const Triangle& t : s.triangles) {
    const Vec3 m = (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3.0;
    bool cut = false;
    for (Index c : centres) cut = cut || (m - s.positions[c]).norm() < r;
    if (!cut) kept.push_back(t);
  }
  s.triangles = std::move(kept);
  return s;
}

Shape tetrahedron() {
  Shape s;
  s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return s;
}

void append(Shape& a, const Shape& b, const Vec3& offset, const Vec3& scale) {
  const Index base = Index(a.positions.size());
  for (const Vec3& p : b.positions) a.positions.push_back(offset + scale.cwiseProduct(p));
  for (const Triangle& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace hquad::shapes
