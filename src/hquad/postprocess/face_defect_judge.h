#pragma once
// Internal to the face repair, not a public header: the defect tests
// (degenerate, inverted) that find_face_defects and FaceDefectTest expose
// and the repair (repair_faces.cpp) asks about every face it would make.
#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include "hquad/postprocess/face_edits.h"
#include "hquad/postprocess/input_triangle_grid.h"
#include "hquad/postprocess/repair_faces.h"

namespace hquad::repair_detail {

using Face = face_edits::Face;

// Output geometry and the defect tests (the definitions of find_face_defects).
class Judge {
 public:
  Judge(const TriMesh& m, const PolyMesh& mesh, const RepairFacesOptions& o,
        std::shared_ptr<const InputTriangleGrid> grid = nullptr)
      : m_(m), grid_(grid ? std::move(grid) : make_input_triangle_grid(m)), opt_(o) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    std::vector<char> used(mesh.num_vertices(), 0);
    for (Index v : mesh.face_vertices) used[v] = 1;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      if (used[v]) {
        lo = lo.cwiseMin(mesh.positions[v]);
        hi = hi.cwiseMax(mesh.positions[v]);
      }
    diag_ = used.empty() || !(hi[0] >= lo[0]) ? 0.0 : (hi - lo).norm();
  }

  bool degenerate(const std::vector<Vec3>& pos, const Face& f) const {
    const std::size_t n = f.size();
    if (n < 3) return true;
    Face s = f;
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end()) return true;
    double lmax = 0, lmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double l = (pos[f[(i + 1) % n]] - pos[f[i]]).norm();
      lmax = std::max(lmax, l);
      lmin = std::min(lmin, l);
    }
    auto tri = [&](Index a, Index b, Index c) { return 0.5 * (pos[b] - pos[a]).cross(pos[c] - pos[a]).norm(); };
    double area = 0;
    if (n == 4) {
      if ((pos[f[0]] - pos[f[2]]).norm() <= (pos[f[1]] - pos[f[3]]).norm())
        area = tri(f[0], f[1], f[2]) + tri(f[0], f[2], f[3]);
      else
        area = tri(f[1], f[2], f[3]) + tri(f[1], f[3], f[0]);
    } else {
      for (std::size_t i = 1; i + 1 < n; ++i) area += tri(f[0], f[i], f[i + 1]);
    }
    return lmin <= opt_.degenerate_length * diag_ || area <= opt_.degenerate_area * lmax * lmax;
  }

  bool inverted(const std::vector<Vec3>& pos, const Face& f) const {
    const std::size_t n = f.size();
    if (n < 3) return false;
    Vec3 c = Vec3::Zero();
    for (Index v : f) c += pos[v];
    c /= double(n);
    Vec3 normal = Vec3::Zero();
    double bound = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      normal += (pos[f[i]] - c).cross(pos[f[(i + 1) % n]] - c);
      bound = std::min(bound, (pos[f[i]] - c).norm());
    }
    const Vec3 q = c - m_.origin();
    // Where the closest point is a vertex or on an edge of the input, any
    // triangle there may be taken as "the" closest one (an evaluator picks
    // one): the face is inverted when any of them faces the other way.
    std::vector<Index> ties;
    const Index t = grid_->closest(q, bound, &ties);
    if (t == kInvalid) return false;
    for (Index u : ties)
      if (normal.dot(m_.face_vector_area(u)) < 0) return true;
    return false;
  }

  bool bad(const std::vector<Vec3>& pos, const Face& f) const { return degenerate(pos, f) || inverted(pos, f); }
  double diagonal() const { return diag_; }
  /// The input triangle closest to p (model coordinates), searched within `bound` first.
  Index closest_triangle(const Vec3& p, double bound) const { return grid_->closest(p - m_.origin(), bound); }

 private:
  const TriMesh& m_;
  std::shared_ptr<const InputTriangleGrid> grid_;
  RepairFacesOptions opt_;
  double diag_ = 0;
};

// The degenerate and inverted faces among `faces`, in increasing face order.
// Every face's test is independent of the others' (one closest-triangle
// query each, most of a repair's time on a net with few defects), so blocks
// of faces are judged on all cores and the lists gathered in face order
// afterwards: the same lists whatever the thread count.
FaceDefects scan_defects(const Judge& judge, const std::vector<Vec3>& pos, const std::vector<Face>& faces);

}  // namespace hquad::repair_detail
