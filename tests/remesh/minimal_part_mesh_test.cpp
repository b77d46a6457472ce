// minimal_part_mesh: a part collapsed onto its own vertices keeps its
// topology and boundary, faces outwards with a volume, and never becomes the
// flat pair of back-to-back triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hquad/errors.h"
#include "hquad/mesh/prepare.h"
#include "hquad/minimal_part_mesh.h"
#include "hquad/postprocess/check_mesh.h"
#include "shapes.h"

using namespace hquad;

namespace {

// The collapsed part as its own mesh (input positions, the triangles given).
PolyMesh as_mesh(const TriMesh& m, const std::vector<Triangle>& tris) {
  PolyMesh p;
  for (Index v = 0; v < m.num_vertices(); ++v) p.positions.push_back(m.position(v) + m.origin());
  for (const Triangle& t : tris) p.add_face({t[0], t[1], t[2]});
  return p;
}

std::size_t used_vertices(const std::vector<Triangle>& tris) {
  std::set<Index> used;
  for (const Triangle& t : tris) used.insert(t.begin(), t.end());
  return used.size();
}

double signed_volume(const TriMesh& m, const std::vector<Triangle>& tris) {
  double v = 0;
  for (const Triangle& t : tris) v += m.position(t[0]).dot(m.position(t[1]).cross(m.position(t[2]))) / 6.0;
  return v;
}

}  // namespace

TEST(MinimalPartMesh, SphereBecomesAClosedOutwardMeshWithVolume) {
  const TriMesh m = shapes::icosphere(3).mesh();
  const std::vector<Triangle> tris = minimal_part_mesh(m, 0);
  EXPECT_EQ(used_vertices(tris), 8u);
  const MeshCheck c = check_mesh(as_mesh(m, tris));
  EXPECT_TRUE(c.manifold() && c.closed());
  EXPECT_EQ(c.euler_characteristic(), 2);
  // An octahedron in the unit sphere holds 0.32 of its volume.
  const double pi = std::acos(-1.0);
  EXPECT_GT(signed_volume(m, tris), 0.25 * 4.0 / 3.0 * pi);
  for (const Triangle& t : tris) {
    const Vec3 n = (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0]));
    EXPECT_GT(n.dot(m.position(t[0]) + m.position(t[1]) + m.position(t[2])), 0) << "a face turned inwards";
  }
  EXPECT_EQ(minimal_part_mesh(m, 0), tris) << "not deterministic";
}

// A pebble ten times thinner than wide: a face across it from rim to rim
// would face sideways against the rim's normal; none does, and it keeps a
// volume.
TEST(MinimalPartMesh, FlatPartKeepsFacingTheInputAtEveryCorner) {
  shapes::Shape s = shapes::icosphere(3);
  for (Vec3& p : s.positions) p.z() *= 0.1;
  const TriMesh m = s.mesh();
  const std::vector<Triangle> tris = minimal_part_mesh(m, 0);
  EXPECT_LE(used_vertices(tris), 40u);  // 30: the rim's normals stop what flattens it further
  EXPECT_LT(used_vertices(tris), m.num_vertices() / 10);
  EXPECT_GT(signed_volume(m, tris), 0);
  std::vector<Vec3> normal(m.num_vertices(), Vec3::Zero());
  for (Index f = 0; f < m.num_faces(); ++f)
    for (Index v : m.triangle(f)) normal[v] += m.face_vector_area(f);
  for (const Triangle& t : tris) {
    const Vec3 n = (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0]));
    for (Index v : t) EXPECT_GT(n.dot(normal[v]), 0);
  }
  EXPECT_TRUE(check_mesh(as_mesh(m, tris)).manifold());
}

// With relax_turn the pebble above goes on past the 60 degree bound
// towards the vertices asked for (a small target's share), every face
// facing the mean of the input's normals at its corners, closed and with a
// quarter of the volume the strict collapses left at least.
TEST(MinimalPartMesh, RelaxedTurnGoesOnTowardsTheTarget) {
  shapes::Shape s = shapes::icosphere(3);
  for (Vec3& p : s.positions) p.z() *= 0.1;
  const TriMesh m = s.mesh();
  MinimalPartOptions o;
  o.target_vertices = 4;
  const std::vector<Triangle> strict = minimal_part_mesh(m, 0, o);
  o.relax_turn = true;
  const std::vector<Triangle> tris = minimal_part_mesh(m, 0, o);
  EXPECT_LT(used_vertices(tris), used_vertices(strict) / 2)
      << "stopped at " << used_vertices(strict) << " without relax_turn";
  EXPECT_GT(signed_volume(m, tris), 0.25 * signed_volume(m, strict));
  std::vector<Vec3> normal(m.num_vertices(), Vec3::Zero());
  for (Index f = 0; f < m.num_faces(); ++f)
    for (Index v : m.triangle(f)) normal[v] += m.face_vector_area(f).normalized();
  for (const Triangle& t : tris) {
    const Vec3 n = (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0]));
    Vec3 mean = Vec3::Zero();
    for (Index v : t) mean += normal[v].normalized();
    EXPECT_GT(n.dot(mean), 0);
  }
  const MeshCheck c = check_mesh(as_mesh(m, tris));
  EXPECT_TRUE(c.manifold() && c.closed());
  EXPECT_EQ(c.euler_characteristic(), 2);
  EXPECT_EQ(minimal_part_mesh(m, 0, o), tris) << "not deterministic";
}

// The tetrahedron is as small as a closed mesh gets: collapsing an edge
// would leave two coincident triangles. A single triangle stays.
TEST(MinimalPartMesh, TetrahedronAndTriangleStayAsTheyAre) {
  const TriMesh tet = shapes::tetrahedron().mesh();
  EXPECT_EQ(minimal_part_mesh(tet, 0).size(), 4u);
  shapes::Shape one;
  one.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  one.triangles = {{0, 1, 2}};
  EXPECT_EQ(minimal_part_mesh(one.mesh(), 0).size(), 1u);
}

TEST(MinimalPartMesh, TorusKeepsItsGenusAndADiskItsBoundary) {
  const TriMesh torus = shapes::torus(24, 8).mesh();
  const std::vector<Triangle> t = minimal_part_mesh(torus, 0);
  const MeshCheck ct = check_mesh(as_mesh(torus, t));
  EXPECT_TRUE(ct.manifold() && ct.closed());
  EXPECT_EQ(ct.euler_characteristic(), 0);
  EXPECT_LT(used_vertices(t), torus.num_vertices());
  const TriMesh disk = shapes::grid(10, 10).mesh();
  const std::vector<Triangle> d = minimal_part_mesh(disk, 0);
  const MeshCheck cd = check_mesh(as_mesh(disk, d));
  EXPECT_TRUE(cd.manifold());
  EXPECT_EQ(cd.boundary_loops, 1u);
  EXPECT_EQ(cd.euler_characteristic(), 1);
  EXPECT_LT(used_vertices(d), disk.num_vertices());
}

// Only the component asked for is collapsed.
TEST(MinimalPartMesh, OnlyTheComponentAskedFor) {
  shapes::Shape s = shapes::icosphere(2);
  const shapes::Shape b = shapes::tetrahedron();
  const Index base = Index(s.positions.size());
  for (const Vec3& p : b.positions) s.positions.push_back(p + Vec3(5, 0, 0));
  for (const Triangle& t : b.triangles) s.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const TriMesh m = s.mesh();
  const Index c = m.vertex_component(base);
  const std::vector<Triangle> tris = minimal_part_mesh(m, c);
  ASSERT_EQ(tris.size(), 4u);
  for (const Triangle& t : tris)
    for (Index v : t) EXPECT_GE(v, base);
  EXPECT_THROW(minimal_part_mesh(m, 7), InternalError);
}

// pair_triangles_into_quads (issue 13): the minimal meshes' triangles cost
// the octopus quad fraction and irregular vertices.
namespace {

PolyMesh as_poly(const TriMesh& m, const std::vector<std::vector<Index>>& faces) {
  PolyMesh p;
  for (Index v = 0; v < m.num_vertices(); ++v) p.positions.push_back(m.position(v) + m.origin());
  for (const std::vector<Index>& f : faces) p.add_face(f);
  return p;
}

std::size_t quads_in(const std::vector<std::vector<Index>>& faces) {
  return std::size_t(std::count_if(faces.begin(), faces.end(), [](const auto& f) { return f.size() == 4; }));
}

}  // namespace

TEST(PairTrianglesIntoQuads, AFlatTriangulatedGridBecomesQuadsWithItsOrientation) {
  const TriMesh m = shapes::grid(5, 4).mesh();
  std::vector<Triangle> tris;
  for (Index f = 0; f < m.num_faces(); ++f) tris.push_back(m.triangle(f));
  const std::vector<std::vector<Index>> faces = pair_triangles_into_quads(m, tris);
  EXPECT_EQ(quads_in(faces), tris.size() / 2) << "every triangle of a grid of right triangles pairs";
  EXPECT_EQ(faces.size(), tris.size() / 2);
  const MeshCheck before = check_mesh(as_mesh(m, tris)), after = check_mesh(as_poly(m, faces));
  EXPECT_TRUE(after.manifold());
  EXPECT_EQ(after.euler_characteristic(), before.euler_characteristic());
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.vertices, before.vertices);
  // Oriented as the triangles: each quad's corners turn the same way round
  // the grid's normal as the triangles did.
  const Vec3 up = (m.position(tris[0][1]) - m.position(tris[0][0])).cross(m.position(tris[0][2]) - m.position(tris[0][0]));
  for (const std::vector<Index>& f : faces) {
    Vec3 n = Vec3::Zero();
    for (std::size_t i = 0; i < f.size(); ++i) n += m.position(f[i]).cross(m.position(f[(i + 1) % f.size()]));
    EXPECT_GT(n.dot(up), 0) << "a face turned over";
  }
  EXPECT_EQ(pair_triangles_into_quads(m, tris), faces) << "not deterministic";
}

TEST(PairTrianglesIntoQuads, FoldedOrBadlyShapedPairsStayTriangles) {
  // A tetrahedron's faces meet at 109 degrees between normals: no quad.
  const TriMesh tet = shapes::tetrahedron().mesh();
  std::vector<Triangle> t4;
  for (Index f = 0; f < tet.num_faces(); ++f) t4.push_back(tet.triangle(f));
  EXPECT_EQ(quads_in(pair_triangles_into_quads(tet, t4)), 0u);
  // Two flat triangles whose quad would have a corner of 170 degrees.
  PolyMesh thin;
  thin.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0.05, 0), Vec3(1, 1, 0)};
  thin.add_face({0, 1, 3});
  thin.add_face({1, 2, 3});
  const TriMesh tm = prepare_mesh(thin).mesh;
  std::vector<Triangle> t2;
  for (Index f = 0; f < tm.num_faces(); ++f) t2.push_back(tm.triangle(f));
  EXPECT_EQ(quads_in(pair_triangles_into_quads(tm, t2)), 0u) << "the corner at vertex 1 is nearly flat";
  QuadPairingOptions bad;
  bad.max_corner_deviation_deg = 90;
  EXPECT_THROW(pair_triangles_into_quads(tm, t2, bad), InternalError);
}

TEST(PairTrianglesIntoQuads, AMinimalSphereKeepsItsTopologyAndFacesOutwards) {
  const TriMesh m = shapes::icosphere(3).mesh();
  const std::vector<Triangle> tris = minimal_part_mesh(m, 0);
  const std::vector<std::vector<Index>> faces = pair_triangles_into_quads(m, tris);
  EXPECT_GT(quads_in(faces), 0u);
  const MeshCheck c = check_mesh(as_poly(m, faces));
  EXPECT_TRUE(c.manifold() && c.closed());
  EXPECT_EQ(c.euler_characteristic(), 2);
  for (const std::vector<Index>& f : faces) {
    Vec3 n = Vec3::Zero(), centre = Vec3::Zero();
    for (std::size_t i = 0; i < f.size(); ++i) {
      n += m.position(f[i]).cross(m.position(f[(i + 1) % f.size()]));
      centre += m.position(f[i]);
    }
    EXPECT_GT(n.dot(centre), 0) << "a face turned inwards";
  }
}
