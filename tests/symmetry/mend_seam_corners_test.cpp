// mend_seam_corners (issue 17): an inner vertex of a part's output on the
// cut is made a seam vertex or taken out, so that no mirror copy lands on
// it; the mirrored mesh is then a manifold and exactly symmetric.
#include <gtest/gtest.h>

#include "hquad/postprocess/check_mesh.h"
#include "hquad/symmetry/mend_seam_corners.h"
#include "hquad/symmetry/mirror_and_weld.h"
#include "symmetry_checks.h"

using namespace hquad;
using namespace hquad::testing_util;

// The part's output boundary s1-s0 cuts across the corner v (on the plane,
// inside the output: faces Q, T and R round it). Q loses s1, so the
// boundary runs s0-v-s1 and v becomes a seam vertex.
TEST(MendSeamCorners, TheBoundaryEdgeAcrossACornerIsShortenedThroughIt) {
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0),       // 0 s0
                 Vec3(0, 1, 0),       // 1 s1
                 Vec3(0, 0.5, 0.5),   // 2 v, on the plane at the corner
                 Vec3(1, 0.3, 0.3),   // 3 a
                 Vec3(1, 0.7, 0.3),   // 4 b
                 Vec3(1, 1, 0)};      // 5 c
  m.add_face({0, 3, 2, 1});  // Q: s0 a v s1, its edge s1-s0 on the boundary
  m.add_face({2, 3, 4});     // T
  m.add_face({1, 2, 4, 5});  // R
  std::vector<std::uint8_t> seam = {1, 1, 0, 0, 0, 0}, inner = {0, 0, 1, 0, 0, 0};
  {
    // Unmended, v's copy lands on v.
    const MirroredMesh bad = mirror_and_weld(m, seam, {}, axis_plane(0, 0), 0);
    int at_v = 0;
    for (const Vec3& p : bad.mesh.positions) at_v += p == m.positions[2];
    EXPECT_EQ(at_v, 2);
  }
  const MendedSeamCorners r = mend_seam_corners(m, seam, inner);
  EXPECT_EQ(r.corners_cut, 1u);
  EXPECT_EQ(r.vertices_dissolved, 0u);
  EXPECT_EQ(r.left, 0u);
  EXPECT_EQ(seam[2], 1u);
  ASSERT_EQ(m.num_faces(), 3u);
  EXPECT_EQ(m.face_size(0), 3u) << "Q without s1";
  const MirroredMesh w = mirror_and_weld(m, seam, {}, axis_plane(0, 0), 0);
  EXPECT_EQ(w.seam_vertices, 3u);
  const MeshCheck c = check_mesh(w.mesh);
  EXPECT_TRUE(c.manifold());
  EXPECT_EQ(c.boundary_loops, 1u);
  expect_exact_mirror(w.mesh, axis_plane(0, 0));
}

// A second node v at the place of the seam vertex s, inside with two
// faces: it is taken out of both, which keep 3 and 4 corners.
TEST(MendSeamCorners, ASecondNodeAtACornersPlaceIsTakenOut) {
  PolyMesh m;
  m.positions = {Vec3(0, 1, 1),      // 0 s, the corner
                 Vec3(0, 1, 1),      // 1 v, at its very place
                 Vec3(0.3, 1.2, 1),  // 2
                 Vec3(0.2, 0.8, 1),  // 3
                 Vec3(0, 0.9, 1),    // 4 seam
                 Vec3(0.5, 1.4, 1)}; // 5
  m.add_face({2, 1, 3, 4, 0});  // s .. v not next to each other
  m.add_face({1, 2, 5, 3});
  std::vector<std::uint8_t> seam = {1, 0, 0, 0, 1, 0}, inner = {0, 1, 0, 0, 0, 0};
  const MendedSeamCorners r = mend_seam_corners(m, seam, inner);
  EXPECT_EQ(r.vertices_dissolved, 1u);
  EXPECT_EQ(r.corners_cut, 0u);
  ASSERT_EQ(m.num_faces(), 2u);
  EXPECT_EQ(m.face_size(0), 4u);
  EXPECT_EQ(m.face_size(1), 3u);
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (Index i = 0; i < m.face_size(f); ++i) EXPECT_NE(m.face(f)[i], 1u);
  const MirroredMesh w = mirror_and_weld(m, seam, {}, axis_plane(0, 0), 0);
  EXPECT_EQ(w.mesh.num_vertices(), 2u * 5u - 2u) << "v dropped, s and the other seam vertex shared";
  expect_exact_mirror(w.mesh, axis_plane(0, 0));
}

TEST(MendSeamCorners, WithoutInnerVerticesOnTheCutTheMeshIsUntouched) {
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.add_face({0, 1, 2, 3});
  std::vector<std::uint8_t> seam = {1, 0, 0, 1}, inner(4, 0);
  const PolyMesh before = m;
  const MendedSeamCorners r = mend_seam_corners(m, seam, inner);
  EXPECT_EQ(r.corners_cut + r.vertices_dissolved + r.left, 0u);
  EXPECT_EQ(m.face_vertices, before.face_vertices);
  EXPECT_EQ(m.face_start, before.face_start);
}
