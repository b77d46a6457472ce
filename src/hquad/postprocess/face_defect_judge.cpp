#include "hquad/postprocess/face_defect_judge.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace hquad {

namespace repair_detail {

FaceDefects scan_defects(const Judge& judge, const std::vector<Vec3>& pos, const std::vector<Face>& faces) {
  const std::size_t count = faces.size();
  // Per face: bit 0 degenerate, bit 1 inverted.
  std::vector<unsigned char> flag(count, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      flag[f] = (judge.degenerate(pos, faces[f]) ? 1 : 0) | (judge.inverted(pos, faces[f]) ? 2 : 0);
    }
  });
  FaceDefects d;
  for (std::size_t f = 0; f < count; ++f) {
    if (flag[f] & 1) d.degenerate.push_back(Index(f));
    if (flag[f] & 2) d.inverted.push_back(Index(f));
  }
  return d;
}

}  // namespace repair_detail

using repair_detail::Face;
using repair_detail::Judge;

std::shared_ptr<const InputTriangleGrid> make_input_triangle_grid(const TriMesh& m) {
  return std::make_shared<const InputTriangleGrid>(m);
}

FaceDefects find_face_defects(const TriMesh& m, const PolyMesh& mesh, const RepairFacesOptions& options,
                              std::shared_ptr<const InputTriangleGrid> grid) {
  const Judge judge(m, mesh, options, std::move(grid));
  std::vector<Face> faces;
  faces.reserve(mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) faces.emplace_back(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  return repair_detail::scan_defects(judge, mesh.positions, faces);
}

struct FaceDefectTest::Impl {
  Judge judge;
};

FaceDefectTest::FaceDefectTest(const TriMesh& m, const PolyMesh& mesh, const RepairFacesOptions& options,
                               std::shared_ptr<const InputTriangleGrid> grid)
    : impl_(new Impl{Judge(m, mesh, options, std::move(grid))}) {}

FaceDefectTest::~FaceDefectTest() = default;

bool FaceDefectTest::bad(const std::vector<Vec3>& positions, const std::vector<Index>& f) const {
  return impl_->judge.bad(positions, f);
}

double FaceDefectTest::diagonal() const { return impl_->judge.diagonal(); }

}  // namespace hquad
