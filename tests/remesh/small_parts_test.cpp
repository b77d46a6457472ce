// Parts smaller than the net (issue 12): a minor part a few spacings
// across gets a spacing of its own and a real net, one far below a spacing
// a minimal mesh of its own, and the target counts them all.
#include <gtest/gtest.h>

#include <map>

#include "component_topology.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/remesh_spacing.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

// Output vertices and signed volume per input component.
struct PartStats {
  std::vector<std::size_t> vertices;
  std::vector<double> volume;
};
PartStats part_stats(const PreparedMesh& pm, const RemeshResult& r) {
  PartStats s;
  s.vertices.assign(pm.mesh.num_components(), 0);
  s.volume.assign(pm.mesh.num_components(), 0);
  for (const SurfacePoint& p : r.vertex_points) ++s.vertices[component_of(pm.mesh, p)];
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index* fv = r.mesh.face(f);
    const Index c = component_of(pm.mesh, r.vertex_points[fv[0]]);
    const Vec3 o = r.mesh.positions[fv[0]];
    for (Index k = 1; k + 1 < r.mesh.face_size(f); ++k)
      s.volume[c] += o.dot(r.mesh.positions[fv[k]].cross(r.mesh.positions[fv[k + 1]])) / 6.0;
  }
  return s;
}

}  // namespace

// A unit sphere with three small spheres (radius 0.06 to 0.1, one to two
// spacings across at 2000 vertices) and three lenses as thin as the
// octopus's eyes. The spheres had nets of 23 to 55 vertices (the cap of
// sqrt(area / 24)), the lenses no net at all (their input triangles, 162
// vertices each). Each now gets about part_vertices.
TEST(SmallParts, LargeSphereWithSmallOnesGivesEachARealNet) {
  shapes::Shape s = shapes::icosphere(4);
  const shapes::Shape small = shapes::icosphere(2);
  for (int k = 0; k < 3; ++k) {
    const double r = 0.06 + 0.02 * k;
    shapes::append(s, small, Vec3(1.5 + 0.3 * k, 0, 0), Vec3(r, r, r));
  }
  for (int k = 0; k < 3; ++k) shapes::append(s, small, Vec3(1.5 + 0.3 * k, 0.5, 0), Vec3(0.1, 0.1, 0.008));
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 7u);
  RemeshOptions o;
  o.target_vertices = 2000;
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints, o);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  expect_oriented_as_input(pm, r.mesh, kWrappedPartsFraction);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 2000.0, 200.0) << "the target counts every part";
  EXPECT_EQ(r.own_spacing_parts, 6u);
  const PartStats st = part_stats(pm, r);
  for (Index c = 0; c < pm.mesh.num_components(); ++c) {
    if (pm.mesh.components()[c].vertices != 162) continue;
    EXPECT_GE(double(st.vertices[c]), 0.5 * o.part_vertices) << "part " << c;
    EXPECT_LE(double(st.vertices[c]), 2.0 * o.part_vertices) << "part " << c;
    EXPECT_GT(st.volume[c], 0) << "part " << c;
  }
}

// Specks far below one spacing (spheres of radius 0.01 to 0.02 beside a
// unit sphere at 5000 vertices, h about 0.05) and tetrahedra: each is a
// minimal mesh of at most minimal_part_vertices vertices, closed, facing
// outwards with a volume. They had nets of 22 to 26 vertices.
TEST(SmallParts, SpecksAreWrittenAsMinimalMeshes) {
  shapes::Shape s = shapes::icosphere(4);
  for (int k = 0; k < 6; ++k) {
    const double r = 0.01 + 0.002 * k;
    shapes::append(s, shapes::icosphere(k % 2 ? 1 : 2), Vec3(1.5 + 0.2 * k, 0, 0.5), Vec3(r, r, r));
  }
  for (int k = 0; k < 2; ++k) shapes::append(s, shapes::tetrahedron(), Vec3(1.5 + 0.2 * k, 0.5, 0), Vec3(0.02, 0.02, 0.02));
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 9u);
  RemeshOptions o;
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints, o);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  expect_oriented_as_input(pm, r.mesh, kWrappedPartsFraction);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 5000.0, 500.0);
  EXPECT_EQ(r.minimal_parts, 8u);
  EXPECT_EQ(r.input_components_kept, 8u);
  const PartStats st = part_stats(pm, r);
  for (Index c = 0; c < pm.mesh.num_components(); ++c) {
    if (pm.mesh.components()[c].vertices > 200) continue;
    EXPECT_LE(st.vertices[c], std::size_t(o.minimal_part_vertices)) << "part " << c;
    EXPECT_GE(st.vertices[c], 4u) << "part " << c;
    EXPECT_GT(st.volume[c], 0) << "part " << c;
  }
}

// The minimal meshes of the specks above were all triangles (octopus at
// 5000: its eyes cost quad fraction 0.892 -> 0.864, irregular vertices
// 554 -> 653); their well shaped pairs are quads now, each still closed and
// facing outwards (the test above checks the volumes and the orientation).
TEST(SmallParts, MinimalMeshesOfSpheresHaveQuads) {
  shapes::Shape s = shapes::icosphere(4);
  for (int k = 0; k < 4; ++k) {
    const double r = 0.01 + 0.002 * k;
    shapes::append(s, shapes::icosphere(2), Vec3(1.5 + 0.2 * k, 0, 0.5), Vec3(r, r, r));
  }
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 5u);
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints, RemeshOptions{});
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_EQ(r.minimal_parts, 4u);
  std::vector<std::size_t> quads(pm.mesh.num_components(), 0), faces(pm.mesh.num_components(), 0);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index c = component_of(pm.mesh, r.vertex_points[r.mesh.face(f)[0]]);
    ++faces[c];
    quads[c] += r.mesh.face_size(f) == 4;
  }
  std::size_t part_quads = 0, part_faces = 0;
  for (Index c = 0; c < pm.mesh.num_components(); ++c) {
    if (pm.mesh.components()[c].vertices > 200) continue;
    EXPECT_GT(quads[c], 0u) << "part " << c << " (" << faces[c] << " faces)";
    part_quads += quads[c];
    part_faces += faces[c];
  }
  EXPECT_GE(4 * part_quads, part_faces) << "a quarter of the parts' faces quads (10 of 38)";
}

// The vertex-count correction pays for the parts' own spacing with the
// rest: a finer spacing for such parts alone overshot the target (2482 for
// 2000 on the octopus). Many small spheres at a low target.
TEST(SmallParts, TheTargetCountsPartsWithASpacingOfTheirOwn) {
  shapes::Shape s = shapes::icosphere(4);
  for (int k = 0; k < 10; ++k) {
    const double r = 0.08 + 0.005 * k;
    shapes::append(s, shapes::icosphere(2), Vec3(1.5 + 0.3 * (k % 5), 0.3 * (k / 5), 0), Vec3(r, r, r));
  }
  const PreparedMesh pm = prepare_mesh(s.poly());
  for (std::size_t target : {std::size_t(1500), std::size_t(3000)}) {
    RemeshOptions o;
    o.target_vertices = target;
    SCOPED_TRACE(target);
    const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints, o);
    expect_valid(pm, r);
    EXPECT_GT(r.own_spacing_parts, 0u);
    EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
  }
}

// The target counts every part, also where the specks' minimal meshes of
// minimal_part_vertices would take more than it: 40 specks of 8 vertices
// are 320 of a target of 300 (the sphere got a net of 81 vertices, 401 in
// all). Each speck gets its share down to a tetrahedron, and the sphere
// the rest.
TEST(SmallParts, ManySpecksAtASmallTargetShareItWithTheRest) {
  shapes::Shape s = shapes::icosphere(4);
  for (int k = 0; k < 40; ++k)
    shapes::append(s, shapes::icosphere(2), Vec3(1.5 + 0.2 * (k % 10), 0.2 * (k / 10), 0.5), Vec3(0.015, 0.015, 0.015));
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 41u);
  RemeshOptions o;
  o.target_vertices = 300;
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints, o);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_EQ(r.minimal_parts, 40u);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 300.0, 30.0) << "the target counts every part";
  EXPECT_EQ(r.vertex_floor, 41u * 4u);
  const PartStats st = part_stats(pm, r);
  for (Index c = 0; c < pm.mesh.num_components(); ++c) {
    if (pm.mesh.components()[c].vertices > 200) continue;
    EXPECT_GE(st.vertices[c], 4u) << "part " << c;
    EXPECT_GT(st.volume[c], 0) << "part " << c;
  }
}

// The spacing correction leaves out the vertices of small components kept
// after a failed net. Minimal meshes (spaces_parts) keep their count
// whatever h does, so the rest keeps at least a quarter of the target. Input
// triangles (spaces_parts off: a symmetric part, quads only) are failures a
// finer net can still trace: the correction aims at the plain rest, which
// at 0 or less refines h. A quarter of the target there coarsened h past
// the part's size (the octopus about y at 200 vertices: a half eye of 935
// input vertices kept at a part target of 230, h doubled from 0.12 to 0.33,
// an edge across the part between two seam vertices in every run).
TEST(SmallParts, KeptInputTrianglesGetNoQuarterOfTheTarget) {
  RemeshOptions o;
  o.target_vertices = 230;
  ASSERT_TRUE(remesh_detail::spaces_parts(o));
  EXPECT_DOUBLE_EQ(remesh_detail::correction_target_vertices(o, 935.0), 57.5);
  EXPECT_DOUBLE_EQ(remesh_detail::correction_target_vertices(o, 100.0), 130.0);
  RemeshOptions part = o;
  part.part_vertices = 0;  // as part_options sets it for a symmetric part
  ASSERT_FALSE(remesh_detail::spaces_parts(part));
  EXPECT_DOUBLE_EQ(remesh_detail::correction_target_vertices(part, 935.0), 230.0 - 935.0);
  EXPECT_DOUBLE_EQ(remesh_detail::correction_target_vertices(part, 100.0), 130.0);
  RemeshOptions quads = o;
  quads.quads_only = true;
  EXPECT_DOUBLE_EQ(remesh_detail::correction_target_vertices(quads, 935.0), 230.0 - 935.0);
}
