#pragma once
// The exact mirror check of a symmetric output (issue 17): every vertex's
// mirror image is a vertex (to 1e-9 of the diagonal), faces map to faces
// (reversed), and the vertices that are their own image lie on the plane
// exactly (axis planes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad::testing_util {

// The plane x_axis = offset, as the CLI's --symmetry makes it.
inline SymmetryPlane axis_plane(int axis, double offset) {
  SymmetryPlane p;
  p.axis = axis;
  p.normal = Vec3::Unit(axis);
  p.offset = offset;
  return p;
}

// The cyclic corner sequence rotated to start at its smallest index.
inline std::vector<Index> canonical_cycle(std::vector<Index> c) {
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}

inline void expect_exact_mirror(const PolyMesh& mesh, const SymmetryPlane& plane) {
  const std::size_t n = mesh.num_vertices();
  ASSERT_GT(n, 0u);
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-9 * (hi - lo).norm();
  // Vertices binned by position in cells of 100 tol: a match lies in the
  // cell of the image or a neighbour.
  const double cell = 100 * tol;
  auto key = [&](const Vec3& p) {
    return std::make_tuple(static_cast<long long>(std::floor(p.x() / cell)), static_cast<long long>(std::floor(p.y() / cell)),
                           static_cast<long long>(std::floor(p.z() / cell)));
  };
  std::map<std::tuple<long long, long long, long long>, std::vector<Index>> bins;
  for (std::size_t v = 0; v < n; ++v) bins[key(mesh.positions[v])].push_back(Index(v));
  std::vector<Index> image(n, kInvalid);
  std::size_t unmatched = 0, off_plane = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 q = plane.mirror(mesh.positions[v]);
    const auto [i, j, k] = key(q);
    double best = tol;
    for (long long di = -1; di <= 1; ++di)
      for (long long dj = -1; dj <= 1; ++dj)
        for (long long dk = -1; dk <= 1; ++dk) {
          auto it = bins.find({i + di, j + dj, k + dk});
          if (it == bins.end()) continue;
          for (Index w : it->second)
            if ((mesh.positions[w] - q).norm() <= best) {
              best = (mesh.positions[w] - q).norm();
              image[v] = w;
            }
        }
    if (image[v] == kInvalid) ++unmatched;
    if (image[v] == Index(v) && plane.axis >= 0 && mesh.positions[v][plane.axis] != plane.offset) ++off_plane;
  }
  EXPECT_EQ(unmatched, 0u) << "vertices whose mirror image is no vertex";
  EXPECT_EQ(off_plane, 0u) << "vertices on the plane not exactly on it";
  if (unmatched) return;
  std::set<std::vector<Index>> faces;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    faces.insert(canonical_cycle(std::vector<Index>(mesh.face(f), mesh.face(f) + mesh.face_size(f))));
  std::size_t missing = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    std::vector<Index> c(mesh.face(f), mesh.face(f) + mesh.face_size(f));
    std::reverse(c.begin(), c.end());
    for (Index& v : c) v = image[v];
    if (!faces.count(canonical_cycle(c))) ++missing;
  }
  EXPECT_EQ(missing, 0u) << "faces whose mirror image is no face";
}

}  // namespace hquad::testing_util
