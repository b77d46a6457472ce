#pragma once
// What line placement keeps between calls on one mesh: the rounds of the
// vertex-count correction place lines on the same mesh and field with
// another spacing. The smoothed face normals depend on the mesh alone and
// are computed once; the per-face spacing, the median's scratch and the gap
// pass's cell keys depend on the spacing, and their buffers are reused, so a
// later round computes and faults in none of them afresh (at 1M vertices
// they were about 130 MB of fresh memory a round; a fresh page costs about
// 10 us to fault in and zero on the project's VM). Reusing them changes no
// value: every entry is written before it is read.
#include <cstdint>
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

/// Normals smoothed over each face's vertex rings: the proximity tests
/// compare them to tell the two sides of a thin part apart, and slivers,
/// whose own normals can point anywhere, then do not hide lines from each
/// other. #F unit vectors (a face whose smoothed sum vanishes keeps its own
/// normal).
FaceData<Vec3> smoothed_face_normals(const TriMesh& m);

/// One family's buffers in a PlacementWorkspace (contents are scratch,
/// rewritten by every placement).
struct FamilyPlacementBuffers {
  FaceData<double> face_h;                 ///< #F, the family's spacing per face
  std::vector<double> spacing_scratch;     ///< #V, a copy of the spacing for its median
  std::vector<std::uint64_t> cell_keys;    ///< #F, the gap pass's grid cell per face
};

/// Handed to place_flow_lines by a caller that places lines on the same mesh
/// more than once. Serves the mesh it was made for only (place_flow_lines
/// throws InternalError on another), which must outlive it. Not for two
/// placements at the same time.
class PlacementWorkspace {
 public:
  explicit PlacementWorkspace(const TriMesh& mesh) : mesh_(&mesh) {}

  const TriMesh& mesh() const { return *mesh_; }
  /// smoothed_face_normals(mesh()), computed at the first call.
  const FaceData<Vec3>& face_normals();
  /// The buffers of family 0 (gradient lines) or 1 (isolines).
  FamilyPlacementBuffers& family(int f) { return family_[f]; }

 private:
  const TriMesh* mesh_;
  bool have_normals_ = false;
  FaceData<Vec3> face_normals_;
  FamilyPlacementBuffers family_[2];
};

}  // namespace hquad
