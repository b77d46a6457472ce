#include "hquad/symmetry/mirror_distance.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hquad/mesh/closest_point.h"

namespace hquad {
namespace {

// Faces binned by their bounding boxes into a box of about one cell per
// face, so a query looks at the faces near it and a far one at most at all.
class FaceGrid {
 public:
  explicit FaceGrid(const TriMesh& m) : m_(m) {
    lo_ = hi_ = m.position(0);
    for (const Vec3& p : m.positions()) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
    const Vec3 ext = (hi_ - lo_).cwiseMax(Vec3::Constant(1e-12 * std::max(1.0, m.bbox_diagonal())));
    const double volume = ext.x() * ext.y() * ext.z();
    cell_ = std::max(std::cbrt(volume / double(m.num_faces())), 1e-3 * ext.maxCoeff());
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, int(std::ceil(ext[a] / cell_)));
    cells_.assign(std::size_t(dims_[0]) * dims_[1] * dims_[2], {});
    for (Index f = 0; f < m.num_faces(); ++f) {
      Vec3 a = m.position(m.triangle(f)[0]), b = a;
      for (int i = 1; i < 3; ++i) {
        a = a.cwiseMin(m.position(m.triangle(f)[i]));
        b = b.cwiseMax(m.position(m.triangle(f)[i]));
      }
      const auto i0 = cell_of(a), i1 = cell_of(b);
      for (int i = i0[0]; i <= i1[0]; ++i)
        for (int j = i0[1]; j <= i1[1]; ++j)
          for (int k = i0[2]; k <= i1[2]; ++k) cells_[index(i, j, k)].push_back(f);
    }
  }

  // Distance from p (mesh coordinates) to the surface: the faces of a box
  // of half-width r round p, r doubled until the best distance is within it
  // (then no face outside the box can be nearer).
  double distance(const Vec3& p) const {
    double r = cell_;
    for (;;) {
      const auto i0 = cell_of(p - Vec3::Constant(r)), i1 = cell_of(p + Vec3::Constant(r));
      double best = std::numeric_limits<double>::infinity();
      for (int i = i0[0]; i <= i1[0]; ++i)
        for (int j = i0[1]; j <= i1[1]; ++j)
          for (int k = i0[2]; k <= i1[2]; ++k)
            for (Index f : cells_[index(i, j, k)]) best = std::min(best, face_distance(f, p));
      const bool whole_grid = i0[0] == 0 && i0[1] == 0 && i0[2] == 0 && i1[0] == dims_[0] - 1 &&
                              i1[1] == dims_[1] - 1 && i1[2] == dims_[2] - 1;
      if (best <= r || whole_grid) return best;
      r *= 2;
    }
  }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double x = std::floor((p[a] - lo_[a]) / cell_);
      c[a] = int(std::clamp(x, 0.0, double(dims_[a] - 1)));
    }
    return c;
  }
  std::size_t index(int i, int j, int k) const { return (std::size_t(i) * dims_[1] + j) * dims_[2] + k; }
  double face_distance(Index f, const Vec3& p) const {
    const Vec3& a = m_.position(m_.triangle(f)[0]);
    const Vec3& b = m_.position(m_.triangle(f)[1]);
    const Vec3& c = m_.position(m_.triangle(f)[2]);
    const Vec3 w = closest_point_on_triangle(p, a, b, c);
    return (w[0] * a + w[1] * b + w[2] * c - p).norm();
  }

  const TriMesh& m_;
  Vec3 lo_, hi_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::vector<Index>> cells_;
};

}  // namespace

MirrorDistance mirror_distance(const TriMesh& mesh, const SymmetryPlane& plane) {
  MirrorDistance out;
  const Index nv = mesh.num_vertices();
  if (mesh.num_faces() == 0 || nv == 0) return out;
  const FaceGrid grid(mesh);
  double sum = 0;
  for (Index v = 0; v < nv; ++v) {
    // The plane is in model coordinates, the mesh recentred.
    const Vec3 image = plane.mirror(mesh.position(v) + mesh.origin()) - mesh.origin();
    const double d = grid.distance(image);
    sum += d;
    if (out.worst_vertex == kInvalid || d > out.max_distance) {
      out.max_distance = d;
      out.worst_vertex = v;
    }
  }
  out.mean_distance = sum / double(nv);
  return out;
}

}  // namespace hquad
