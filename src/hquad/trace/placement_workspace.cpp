#include "hquad/trace/placement_workspace.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace hquad {

FaceData<Vec3> smoothed_face_normals(const TriMesh& m) {
  // The per-vertex sums are added in face order (their bits depend on it),
  // so that loop stays serial; the per-face step is independent per face.
  std::vector<Vec3> vn(m.num_vertices(), Vec3::Zero());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3 a = m.face_vector_area(f);
    for (Index v : m.triangle(f)) vn[v] += a;
  }
  FaceData<Vec3> face_n(m.num_faces());
  tbb::parallel_for(tbb::blocked_range<Index>(0, m.num_faces(), 8192), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f != r.end(); ++f) {
      const Triangle& t = m.triangle(f);
      const Vec3 n = vn[t[0]].normalized() + vn[t[1]].normalized() + vn[t[2]].normalized();
      face_n[f] = n.norm() > 0 ? Vec3(n.normalized()) : m.face_normal(f);
    }
  });
  return face_n;
}

const FaceData<Vec3>& PlacementWorkspace::face_normals() {
  if (!have_normals_) {
    face_normals_ = smoothed_face_normals(*mesh_);
    have_normals_ = true;
  }
  return face_normals_;
}

}  // namespace hquad
