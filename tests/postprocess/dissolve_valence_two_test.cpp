#include "hquad/postprocess/dissolve_valence_two.h"

#include <gtest/gtest.h>

#include "hquad/postprocess/check_mesh.h"
#include "hquad/postprocess/valence_stats.h"
#include "../shapes.h"
#include "flat_input.h"

using namespace hquad;

namespace {

using test::flat_input;
using test::tags;

// A 3 x 3 grid of quads over [0.5, 3.5]^2 (vertex (i, j) = 4 j + i), the
// side 6-10 between the centre quad and its right neighbour bent through a
// 17th vertex x, `bend` off the straight side: x has valence two (two
// stopped lines ending at one node).
PolyMesh grid_with_bent_side(double bend = 0.005) {
  PolyMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.positions.push_back(Vec3(0.5 + i, 0.5 + j, 0));
  m.positions.push_back(Vec3(2.5 + bend, 2.0, 0));
  const Index x = 16;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const Index a = Index(4 * j + i);
      if (a == 5)
        m.add_face({5, 6, x, 10, 9});
      else if (a == 6)
        m.add_face({6, 7, 11, 10, x});
      else
        m.add_face({a, a + 1, a + 5, a + 4});
    }
  return m;
}

std::size_t valence_two_count(const PolyMesh& m) {
  const ValenceStats s = valence_stats(m);
  const auto it = s.histogram.find(2);
  return it == s.histogram.end() ? 0 : it->second;
}

}  // namespace

TEST(DissolveValenceTwo, BentSideBetweenTwoQuadsIsStraightened) {
  const TriMesh in = flat_input();
  PolyMesh m = grid_with_bent_side();
  ASSERT_EQ(valence_two_count(m), 1u);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const long chi = check_mesh(m).euler_characteristic();
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr);
  EXPECT_EQ(st.found, 1u);
  EXPECT_EQ(st.dissolved, 1u);
  EXPECT_EQ(st.left, 0u);
  EXPECT_EQ(m.num_vertices(), 16u);
  EXPECT_EQ(m.num_faces(), 9u);
  for (std::size_t f = 0; f < m.num_faces(); ++f) EXPECT_EQ(m.face_size(f), 4u);
  const MeshCheck after = check_mesh(m);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.euler_characteristic(), chi);
  EXPECT_EQ(valence_two_count(m), 0u);
  ASSERT_EQ(pts.size(), m.num_vertices());
  ASSERT_EQ(flags.size(), m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) EXPECT_NE(pts[v].element, 16u);
  EXPECT_TRUE(find_face_defects(in, m).inverted.empty());
}

TEST(DissolveValenceTwo, TriangleOnTheTipGivesItsEdgeToTheFaceBeside) {
  const TriMesh in = flat_input();
  PolyMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.positions.push_back(Vec3(0.5 + i, 0.5 + j, 0));
  m.positions.push_back(Vec3(2.505, 2.0, 0));
  const Index x = 16;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const Index a = Index(4 * j + i);
      if (a == 6) {
        // The right quad folded in round x, a triangle 6-x-10 between it
        // and the centre quad: x is the tip of a spike of valence two.
        m.add_face({6, 7, 11, 10, x});
        m.add_face({6, x, 10});
      } else {
        m.add_face({a, a + 1, a + 5, a + 4});
      }
    }
  ASSERT_TRUE(check_mesh(m).manifold());
  ASSERT_EQ(valence_two_count(m), 1u);
  const long chi = check_mesh(m).euler_characteristic();
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr);
  EXPECT_EQ(st.dissolved, 1u);
  EXPECT_EQ(m.num_vertices(), 16u);
  EXPECT_EQ(m.num_faces(), 9u);
  const MeshCheck after = check_mesh(m);
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.boundary_loops, 1u);
  EXPECT_EQ(after.euler_characteristic(), chi);
  EXPECT_EQ(valence_two_count(m), 0u);
}

TEST(DissolveValenceTwo, FeatureVerticesStay) {
  const TriMesh in = flat_input();
  PolyMesh m = grid_with_bent_side();
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  std::vector<char> keep(m.num_vertices(), 0);
  keep[16] = 1;
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, &keep, {}, nullptr);
  EXPECT_EQ(st.dissolved, 0u);
  EXPECT_EQ(st.left, 1u);
  EXPECT_EQ(m.num_vertices(), 17u);
}

TEST(DissolveValenceTwo, TipFarFromItsChordStays) {
  // A bend of 0.3 on a model 4.2 across: 7% of the diagonal, a tentacle's
  // tip the chord would cut off.
  const TriMesh in = flat_input();
  PolyMesh m = grid_with_bent_side(0.3);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr);
  EXPECT_EQ(st.dissolved, 0u);
  EXPECT_EQ(st.kept_deviation, 1u);
  EXPECT_EQ(m.num_vertices(), 17u);
}

TEST(DissolveValenceTwo, NoFaceIsTurnedAgainstTheSurface) {
  // a = (2,1), b = (2,3), v = (1,2). The notched face a-v-b-e-f west of the
  // path and the dart b-v-a-c whose fourth corner c = (1.5, 2) lies west of
  // the line a-b: without v the dart b-a-c winds the other way.
  const TriMesh in = flat_input();
  PolyMesh m;
  m.positions = {Vec3(2, 1, 0), Vec3(2, 3, 0), Vec3(1, 2, 0), Vec3(1.5, 2, 0), Vec3(0, 3, 0), Vec3(0, 1, 0)};
  const Index a = 0, b = 1, v = 2, c = 3, e = 4, f = 5;
  m.add_face({a, v, b, e, f});
  m.add_face({b, v, a, c});
  ASSERT_TRUE(find_face_defects(in, m).inverted.empty());
  ASSERT_EQ(valence_two_count(m), 1u);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  DissolveValenceTwoOptions o;
  o.max_deviation = 10.0;  // only the inverted-face test decides
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr, o);
  EXPECT_EQ(st.dissolved, 0u);
  EXPECT_EQ(st.kept_geometry, 1u);
  EXPECT_EQ(m.num_vertices(), 6u);
  EXPECT_TRUE(find_face_defects(in, m).inverted.empty());
}

TEST(DissolveValenceTwo, NoQuadIsLeftATriangleForNothing) {
  // The quad a-v-b-c beside the hexagon b-v-a-d-e-f: without v a triangle
  // and a pentagon, one quad fewer.
  const TriMesh in = flat_input();
  PolyMesh m;
  m.positions = {Vec3(2, 1, 0), Vec3(2.002, 2, 0), Vec3(2, 3, 0), Vec3(1, 2, 0),
                 Vec3(3, 1, 0), Vec3(3.5, 2, 0), Vec3(3, 3, 0)};
  const Index a = 0, v = 1, b = 2, c = 3, d = 4, e = 5, f = 6;
  m.add_face({a, v, b, c});
  m.add_face({b, v, a, d, e, f});
  ASSERT_TRUE(find_face_defects(in, m).inverted.empty());
  ASSERT_EQ(valence_two_count(m), 1u);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr);
  EXPECT_EQ(st.dissolved, 0u);
  EXPECT_EQ(st.kept_quads, 1u);
  EXPECT_EQ(m.num_vertices(), 7u);
}

// A sliver triangle a-v-b on the open side of a pentagon b-v-a-y-z: v has
// valence two and goes with the triangle; a and b, later in the same pass,
// still list the emptied triangle as one of their two faces. Taking its
// size as a modulus divided by zero (SIGFPE on the octopus about y).
TEST(DissolveValenceTwo, FaceEmptiedEarlierInThePassIsNoCandidate) {
  const TriMesh in = flat_input();
  PolyMesh m;
  m.positions = {Vec3(2, 1.001, 0), Vec3(1, 1, 0), Vec3(3, 1, 0), Vec3(3, 3, 0), Vec3(1, 3, 0)};
  m.add_face({2, 0, 1});
  m.add_face({1, 0, 2, 3, 4});
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const DissolveValenceTwoStats st = dissolve_valence_two(in, m, pts, flags, nullptr, {}, nullptr);
  EXPECT_EQ(st.dissolved, 1u);
  ASSERT_EQ(m.num_faces(), 1u);
  EXPECT_EQ(m.face_size(0), 4u);
  EXPECT_EQ(check_mesh(m).euler_characteristic(), 1);
}
