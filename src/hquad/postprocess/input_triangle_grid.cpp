#include "hquad/postprocess/input_triangle_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hquad/mesh/closest_point.h"

namespace hquad {

namespace {

// The cells of the grid that the bounding box of triangle f reaches, in the
// order the lists are filled (x, then y, then z).
template <class Grid, class Visit>
void for_each_cell(const TriMesh& m, Index f, const Grid& cell_of, Visit&& visit) {
  Vec3 lo = m.position(m.triangle(f)[0]), hi = lo;
  for (int i = 1; i < 3; ++i) {
    lo = lo.cwiseMin(m.position(m.triangle(f)[i]));
    hi = hi.cwiseMax(m.position(m.triangle(f)[i]));
  }
  const auto a = cell_of(lo), b = cell_of(hi);
  // A triangle much larger than the cell (rare: cell is twice the mean edge)
  // is still registered everywhere it reaches.
  for (std::int64_t x = a[0]; x <= b[0]; ++x)
    for (std::int64_t y = a[1]; y <= b[1]; ++y)
      for (std::int64_t z = a[2]; z <= b[2]; ++z) visit(x, y, z);
}

}  // namespace

InputTriangleGrid::InputTriangleGrid(const TriMesh& m) : m_(m) {
  double total = 0;
  std::size_t count = 0;
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      total += (m.position(m.triangle(f)[i]) - m.position(m.triangle(f)[(i + 1) % 3])).norm();
      ++count;
    }
  cell_ = std::max(count ? 2.0 * total / double(count) : 1.0, 1e-9 * std::max(m.bbox_diagonal(), 1e-300));

  // Two passes over the same registrations: the first numbers the cells and
  // counts their triangles, the second fills each cell's slice in triangle
  // order (a triangle twice in one list where two of its cells' keys collide,
  // as a map of vectors keyed the same way held them).
  const auto cell_of_p = [this](const Vec3& p) { return cell_of(p); };
  // A cell is about four mean edges wide on the surface, so it holds a few
  // triangles: half a slot per triangle is room for the cells at half load
  // on most inputs (the table doubles when it is not).
  std::size_t capacity = 64;
  while (capacity < std::size_t(m.num_faces()) / 2) capacity *= 2;
  keys_.assign(capacity, 0);
  index_.assign(capacity, kInvalid);
  std::vector<std::uint32_t> counts;
  for (Index f = 0; f < m.num_faces(); ++f)
    for_each_cell(m, f, cell_of_p, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::uint64_t k = key(x, y, z);
      std::size_t s = slot(k);
      if (index_[s] == kInvalid) {
        if (2 * (ranges_.size() + 1) > keys_.size()) {
          grow();
          s = slot(k);
        }
        keys_[s] = k;
        index_[s] = std::uint32_t(ranges_.size());
        ranges_.emplace_back();
        counts.push_back(0);
      }
      ++counts[index_[s]];
    });
  std::uint32_t offset = 0;
  for (std::size_t c = 0; c < ranges_.size(); ++c) {
    ranges_[c] = {offset, offset};
    offset += counts[c];
  }
  tris_.resize(offset);
  // Bounding spheres in floats, widened by the centre's rounding and by far
  // more than the rounding of the distances they are compared with, so that
  // |p - centre| - radius is never above a triangle's computed distance.
  spheres_.resize(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const auto& t = m.triangle(f);
    const Vec3 c = (m.position(t[0]) + m.position(t[1]) + m.position(t[2])) / 3.0;
    double r = 0;
    for (int i = 0; i < 3; ++i) r = std::max(r, (m.position(t[i]) - c).norm());
    const float cf[3] = {float(c[0]), float(c[1]), float(c[2])};
    const double err = (Vec3(cf[0], cf[1], cf[2]) - c).norm();
    spheres_[f] = {cf[0], cf[1], cf[2], float((r + err + 1e-9 * c.norm()) * (1 + 1e-5) + 1e-30)};
  }
  for (Index f = 0; f < m.num_faces(); ++f)
    for_each_cell(m, f, cell_of_p, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      Range& r = ranges_[index_[slot(key(x, y, z))]];
      tris_[r.end++] = f;
    });
}

std::array<std::int64_t, 3> InputTriangleGrid::cell_of(const Vec3& p) const {
  return {std::int64_t(std::floor(p[0] / cell_)), std::int64_t(std::floor(p[1] / cell_)),
          std::int64_t(std::floor(p[2] / cell_))};
}

std::uint64_t InputTriangleGrid::key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (std::uint64_t(x) * 73856093ULL) ^ (std::uint64_t(y) * 19349663ULL * 1024ULL) ^
         (std::uint64_t(z) * 83492791ULL * 1048576ULL);
}

std::size_t InputTriangleGrid::slot(std::uint64_t k) const {
  // The key's own bits are a poor spread (products of small primes): mix
  // them before taking the slot, then probe linearly.
  const std::size_t mask = keys_.size() - 1;
  std::size_t s = std::size_t((k * 0x9E3779B97F4A7C15ULL) >> 17) & mask;
  while (index_[s] != kInvalid && keys_[s] != k) s = (s + 1) & mask;
  return s;
}

const InputTriangleGrid::Range* InputTriangleGrid::find(std::uint64_t k) const {
  const std::size_t s = slot(k);
  return index_[s] == kInvalid ? nullptr : &ranges_[index_[s]];
}

void InputTriangleGrid::grow() {
  std::vector<std::uint64_t> keys = std::move(keys_);
  std::vector<std::uint32_t> index = std::move(index_);
  keys_.assign(2 * keys.size(), 0);
  index_.assign(2 * keys.size(), kInvalid);
  for (std::size_t s = 0; s < keys.size(); ++s)
    if (index[s] != kInvalid) {
      const std::size_t t = slot(keys[s]);
      keys_[t] = keys[s];
      index_[t] = index[s];
    }
}

Index InputTriangleGrid::closest(const Vec3& p, double bound, std::vector<Index>* ties) const {
  std::vector<std::pair<double, Index>> seen;
  const auto c = cell_of(p);
  Index best = kInvalid;
  double best_d = std::numeric_limits<double>::infinity();
  const std::int64_t kmax = std::int64_t(std::ceil(bound / cell_)) + 1;
  // Distance from p to the nearest side of its own cell.
  double inner = cell_;
  for (int i = 0; i < 3; ++i) {
    const double lo = p[i] - double(c[i]) * cell_;
    inner = std::min({inner, lo, cell_ - lo});
  }
  inner = std::max(inner, 0.0);
  // Twice the tie tolerance below: distances are compared after rounding.
  const auto slack = [this](double d) { return 2e-9 * d + 2e-12 * cell_; };
  const auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const Range* r = find(key(c[0] + x, c[1] + y, c[2] + z));
    if (!r) return;
    for (std::uint32_t i = r->begin; i < r->end; ++i) {
      const Index f = tris_[i];
      // A triangle whose sphere is farther than the best so far plus the tie
      // tolerance can neither be closer nor tie: skipping it changes neither
      // the answer nor the ties (and so not which of equals comes first).
      const Sphere& sp = spheres_[f];
      const double dx = p[0] - double(sp.x), dy = p[1] - double(sp.y), dz = p[2] - double(sp.z);
      const double lower = std::sqrt(dx * dx + dy * dy + dz * dz) - double(sp.r);
      if (lower > best_d + slack(best_d)) continue;
      const auto& t = m_.triangle(f);
      const Vec3 &a = m_.position(t[0]), &b = m_.position(t[1]), &cc = m_.position(t[2]);
      const Vec3 w = closest_point_on_triangle(p, a, b, cc);
      const double d = (w[0] * a + w[1] * b + w[2] * cc - p).norm();
      if (ties) seen.emplace_back(d, f);
      if (d < best_d) {
        best_d = d;
        best = f;
      }
    }
  };
  for (std::int64_t k = 0; k <= kmax; ++k) {
    // The shell at Chebyshev distance k, by increasing x, y, z: where neither
    // x nor y is on the shell, only z = -k and z = k are.
    for (std::int64_t x = -k; x <= k; ++x)
      for (std::int64_t y = -k; y <= k; ++y) {
        if (std::abs(x) == k || std::abs(y) == k) {
          for (std::int64_t z = -k; z <= k; ++z) visit(x, y, z);
        } else {
          visit(x, y, -k);
          if (k > 0) visit(x, y, k);
        }
      }
    // Every triangle not yet seen lies outside the box of cells searched,
    // which reaches k cells beyond p's own cell on every side.
    if (best != kInvalid && best_d <= inner + double(k) * cell_) break;
  }
  if (ties) {
    ties->clear();
    const double tol = 1e-9 * best_d + 1e-12 * cell_;  // below slack(best_d)
    for (const auto& [d, f] : seen)
      if (d <= best_d + tol) ties->push_back(f);
  }
  return best;
}

}  // namespace hquad
