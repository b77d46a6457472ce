#include "hquad/postprocess/surface_deviation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "hquad/mesh/closest_point.h"

namespace hquad {
namespace {

using Tri = std::array<Vec3, 3>;

// Triangles in a uniform grid of cells about twice their mean edge; a query
// scans shells of cells outwards until no closer triangle can be in the
// next shell.
class TriangleGrid {
 public:
  explicit TriangleGrid(const std::vector<Tri>& tris) : tris_(tris) {
    double total = 0;
    lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo_;
    for (const Tri& t : tris) {
      for (int i = 0; i < 3; ++i) {
        total += (t[i] - t[(i + 1) % 3]).norm();
        lo_ = lo_.cwiseMin(t[i]);
        hi = hi.cwiseMax(t[i]);
      }
    }
    const double diag = tris.empty() ? 1.0 : (hi - lo_).norm();
    cell_ = std::max(tris.empty() ? 1.0 : 2.0 * total / (3.0 * double(tris.size())),
                     1e-9 * std::max(diag, 1e-300));
    // At most about 2^21 cells per axis (keys), and never finer than needed.
    cell_ = std::max(cell_, diag / 1e6);
    for (std::size_t k = 0; k < tris.size(); ++k) {
      const Tri& t = tris[k];
      const auto a = cell_of(t[0].cwiseMin(t[1]).cwiseMin(t[2])),
                 b = cell_of(t[0].cwiseMax(t[1]).cwiseMax(t[2]));
      for (std::int64_t x = a[0]; x <= b[0]; ++x)
        for (std::int64_t y = a[1]; y <= b[1]; ++y)
          for (std::int64_t z = a[2]; z <= b[2]; ++z) cells_[key(x, y, z)].push_back(Index(k));
    }
    hi_cell_ = cell_of(hi);
  }

  /// Distance from p to the nearest triangle and that triangle's index.
  std::pair<double, Index> nearest(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    Index which = kInvalid;
    if (tris_.empty()) return {best, which};
    const auto c = cell_of(p);
    // Far enough to reach every occupied cell from c.
    std::int64_t reach = 2;
    for (int i = 0; i < 3; ++i)
      reach = std::max({reach, std::abs(c[i]) + 2, std::abs(c[i] - hi_cell_[i]) + 2});
    // How far p is inside its own cell, per side: shell r (the cells r
    // steps away) is no nearer than r - 1 cells plus the least of these.
    const Vec3 q = (p - lo_) / cell_;
    double inside = 1.0;
    for (int i = 0; i < 3; ++i)
      inside = std::min({inside, q[i] - double(c[std::size_t(i)]), double(c[std::size_t(i)] + 1) - q[i]});
    for (std::int64_t r = 0; r <= reach; ++r) {
      if (r > 0 && (double(r - 1) + inside) * cell_ > best) break;
      for (std::int64_t x = c[0] - r; x <= c[0] + r; ++x)
        for (std::int64_t y = c[1] - r; y <= c[1] + r; ++y)
          for (std::int64_t z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            const auto it = cells_.find(key(x, y, z));
            if (it == cells_.end()) continue;
            for (Index k : it->second) {
              const Tri& t = tris_[k];
              const Vec3 b = closest_point_on_triangle(p, t[0], t[1], t[2]);
              const double d = (b[0] * t[0] + b[1] * t[1] + b[2] * t[2] - p).norm();
              if (d < best || (d == best && k < which)) {
                best = d;
                which = k;
              }
            }
          }
    }
    return {best, which};
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    const Vec3 q = (p - lo_) / cell_;
    return {std::int64_t(std::floor(q.x())), std::int64_t(std::floor(q.y())),
            std::int64_t(std::floor(q.z()))};
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x) & 0x1fffff) | ((std::uint64_t(y) & 0x1fffff) << 21) |
           ((std::uint64_t(z) & 0x1fffff) << 42);
  }
  const std::vector<Tri>& tris_;
  Vec3 lo_;
  double cell_ = 1;
  std::array<std::int64_t, 3> hi_cell_{};
  std::unordered_map<std::uint64_t, std::vector<Index>> cells_;
};

double area_of(const Tri& t) { return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm(); }

// Points of each triangle on a barycentric lattice of n + 1 points a side,
// n chosen per triangle so the lattice holds about area / total * samples
// points (at least its corners); with each triangle's index.
std::vector<std::pair<Vec3, Index>> sample(const std::vector<Tri>& tris, std::size_t samples) {
  double total = 0;
  for (const Tri& t : tris) total += area_of(t);
  std::vector<std::pair<Vec3, Index>> out;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const Tri& t = tris[k];
    const double want = total > 0 ? area_of(t) / total * double(samples) : 1.0;
    // (n + 1)(n + 2) / 2 lattice points.
    const int n = std::clamp(int(std::ceil((std::sqrt(8.0 * want + 1.0) - 3.0) / 2.0)), 1, 200);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double a = double(i) / n, b = double(j) / n;
        out.push_back({(1.0 - a - b) * t[0] + a * t[1] + b * t[2], Index(k)});
      }
  }
  return out;
}

constexpr std::size_t kGrain = 4096;

}  // namespace

SurfaceDeviation measure_surface_deviation(const TriMesh& m, const PolyMesh& output,
                                           const SurfaceDeviationOptions& options) {
  SurfaceDeviation out;
  std::vector<Tri> in_tris(m.num_faces()), out_tris;
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) in_tris[f][std::size_t(i)] = m.position(m.triangle(f)[i]) + m.origin();
  for (std::size_t f = 0; f < output.num_faces(); ++f) {
    const Index n = output.face_size(f);
    const Index* v = output.face(f);
    const std::vector<Vec3>& p = output.positions;
    if (n == 4) {
      // A quad along its shorter diagonal, as triangulate_faces and qmeval
      // split it (a quad that is not flat has two surfaces; this is the one
      // every triangle consumer of the output sees).
      if ((p[v[0]] - p[v[2]]).norm() <= (p[v[1]] - p[v[3]]).norm()) {
        out_tris.push_back({p[v[0]], p[v[1]], p[v[2]]});
        out_tris.push_back({p[v[0]], p[v[2]], p[v[3]]});
      } else {
        out_tris.push_back({p[v[1]], p[v[2]], p[v[3]]});
        out_tris.push_back({p[v[1]], p[v[3]], p[v[0]]});
      }
      continue;
    }
    for (Index k = 1; k + 1 < n; ++k) out_tris.push_back({p[v[0]], p[v[k]], p[v[k + 1]]});
  }
  if (out_tris.empty()) {
    out.input_to_output = out.output_to_input = std::numeric_limits<double>::infinity();
    return out;
  }
  const TriangleGrid in_grid(in_tris), out_grid(out_tris);
  const std::vector<std::pair<Vec3, Index>> in_samples = sample(in_tris, options.samples);
  const std::vector<std::pair<Vec3, Index>> out_samples = sample(out_tris, options.samples);
  // Per sample: its distance to the other surface, and the input face it
  // belongs to (its own for input samples, the nearest for output samples).
  std::vector<double> d_in(in_samples.size()), d_out(out_samples.size());
  std::vector<Index> near_face(out_samples.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, in_samples.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k)
                        d_in[k] = out_grid.nearest(in_samples[k].first).first;
                    });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out_samples.size(), kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) {
                        const auto [d, f] = in_grid.nearest(out_samples[k].first);
                        d_out[k] = d;
                        near_face[k] = f;
                      }
                    });
  // Maxima are exact whatever the split (no sums).
  for (double d : d_in) out.input_to_output = std::max(out.input_to_output, d);
  for (double d : d_out) out.output_to_input = std::max(out.output_to_input, d);
  if (options.far_distance > 0) {
    std::vector<double> far(m.num_faces(), 0.0);
    for (std::size_t k = 0; k < in_samples.size(); ++k)
      if (d_in[k] > options.far_distance)
        far[in_samples[k].second] = std::max(far[in_samples[k].second], d_in[k]);
    for (std::size_t k = 0; k < out_samples.size(); ++k)
      if (d_out[k] > options.far_distance && near_face[k] != kInvalid)
        far[near_face[k]] = std::max(far[near_face[k]], d_out[k]);
    for (Index f = 0; f < m.num_faces(); ++f)
      if (far[f] > 0) {
        out.far_input_faces.push_back(f);
        out.far_distances.push_back(far[f]);
      }
  }
  return out;
}

}  // namespace hquad
