// The last resort of a symmetric remesh against an edge inside the part
// between two seam vertices (octopus about y at 200 vertices: every finer
// net had one, and the run ended in exit 4).
#include <gtest/gtest.h>

#include "hquad/errors.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/symmetry/merge_across_seam_edges.h"
#include "hquad/symmetry/mirror_and_weld.h"
#include "symmetry_checks.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

// The octopus's pattern: face A runs along the seam x = 0 out to a tip t
// and back to s2; face B, beside it, shares the edge t-s2 between two seam
// vertices, inside the half. Each of t and s2 also lies on a seam stretch
// of the boundary (s1-t, t-s4; s2-s3). The half is a disk.
struct Finger {
  PolyMesh mesh;
  std::vector<std::uint8_t> flags;
};
Finger finger() {
  enum : Index { p, s0, s1, t, s2, s3, s4, q };
  Finger f;
  f.mesh.positions = {Vec3(0.5, 0, 0), Vec3(0, 0, 0),   Vec3(0, 1, 0),   Vec3(0, 2, 0.1),
                      Vec3(0, 1.1, 0), Vec3(0, 0.5, 0), Vec3(0, 2.5, 0), Vec3(0.5, 2.2, 0)};
  f.mesh.add_face({p, s0, s1, t, s2, s3});
  f.mesh.add_face({s2, t, s4, q});
  f.flags = {0, 1, 1, 1, 1, 1, 1, 0};
  return f;
}

}  // namespace

TEST(MergeAcrossSeamEdges, TheTwoFacesOnAnInnerSeamEdgeBecomeOneThatMirrors) {
  Finger f = finger();
  EXPECT_THROW(mirror_and_weld(f.mesh, f.flags, {}, axis_plane(0, 0), 0), InnerSeamEdgeError) << "as it was";
  const MeshCheck before = check_mesh(f.mesh);
  const MergedSeamEdges m = merge_across_inner_seam_edges(f.mesh, f.flags, 0);
  EXPECT_EQ(m.merged, 1u);
  EXPECT_EQ(m.left, 0u);
  ASSERT_EQ(f.mesh.num_faces(), 1u);
  EXPECT_EQ(f.mesh.face_size(0), 8u) << "6 + 4 corners less the edge's two ends";
  const MeshCheck after = check_mesh(f.mesh);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic()) << "one edge and one face less";
  EXPECT_EQ(after.boundary_loops, 1u);
  MirroredMesh w;
  ASSERT_NO_THROW(w = mirror_and_weld(f.mesh, f.flags, {}, axis_plane(0, 0), 0));
  const MeshCheck c = check_mesh(w.mesh);
  EXPECT_TRUE(c.manifold()) << "consistently oriented, no edge with four faces, no pinch";
  EXPECT_EQ(w.mesh.num_faces(), 2u);
}

TEST(MergeAcrossSeamEdges, FacesInThePlaneAndPinchesAreLeftAlone) {
  // An ear 0-3-4 with every corner on the seam shares 0-3 with 0-2-3: it is
  // dropped by mirror_and_weld, so 0-3 is no inner edge of what is mirrored.
  PolyMesh ear;
  ear.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0.5, 0.1)};
  ear.add_face({0, 1, 2});
  ear.add_face({0, 2, 3});
  ear.add_face({0, 3, 4});
  const PolyMesh ear_before = ear;
  const MergedSeamEdges e = merge_across_inner_seam_edges(ear, {1, 0, 0, 1, 1}, 0);
  EXPECT_EQ(e.merged, 0u);
  EXPECT_EQ(ear.face_vertices, ear_before.face_vertices);
  // The diagonal 0-2 of a square, with 0 and 2 the only seam vertices:
  // merged, the copies would meet at two points only (pinches).
  PolyMesh square;
  square.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  square.add_face({0, 1, 2});
  square.add_face({0, 2, 3});
  const MergedSeamEdges d = merge_across_inner_seam_edges(square, {1, 0, 1, 0}, 0);
  EXPECT_EQ(d.merged, 0u);
  EXPECT_EQ(d.left, 1u);
  EXPECT_EQ(square.num_faces(), 2u);
  // Two faces sharing a corner besides the edge's ends: the merged face
  // would repeat it.
  Finger f = finger();
  PolyMesh shared;
  shared.positions = f.mesh.positions;
  shared.add_face({0, 1, 2, 3, 4, 5});
  shared.add_face({4, 3, 6, 0});
  const MergedSeamEdges s = merge_across_inner_seam_edges(shared, f.flags, 0);
  EXPECT_EQ(s.merged, 0u);
  EXPECT_EQ(s.left, 1u);
}
