// The checks of remesh_checks.h can fail: each is fed a mesh broken in the
// one way it looks for and must report exactly that.
#include "remesh_checks.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "hquad/field/resolve_constraints.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

PolyMesh flipped(PolyMesh m) {
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    std::reverse(m.face_vertices.begin() + m.face_start[f], m.face_vertices.begin() + m.face_start[f + 1]);
  return m;
}

PolyMesh without_face(const PolyMesh& m, std::size_t drop) {
  PolyMesh out;
  out.positions = m.positions;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    if (f != drop) out.add_face(m.face(f), m.face_size(f));
  return out;
}

shapes::Shape moved(shapes::Shape s, const Vec3& by, double scale = 1.0) {
  for (Vec3& p : s.positions) p = scale * p + by;
  return s;
}

shapes::Shape joined(const shapes::Shape& a, const shapes::Shape& b) {
  shapes::Shape s = a;
  const Index off = Index(a.positions.size());
  s.positions.insert(s.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return s;
}

}  // namespace

TEST(RemeshChecks, AcceptTheInputItself) {
  for (const shapes::Shape& s : {shapes::icosphere(3), shapes::torus(40, 16), shapes::cylinder(24, 10),
                                 joined(shapes::icosphere(2), moved(shapes::slab_with_holes(2, 3), {10, 0, 0}))}) {
    const PreparedMesh pm = prepare_mesh(s.poly());
    expect_valid_mesh(pm, s.poly());
  }
}

TEST(RemeshChecks, AGloballyFlippedOutputIsNotOrientedAsTheInput) {
  const shapes::Shape s = shapes::torus(40, 16);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const PolyMesh f = flipped(s.poly());
  // Consistently oriented, same topology: only the orientation check sees it.
  expect_manifold_and_consistent(f);
  expect_boundary_like_input(pm, f);
  expect_euler_per_component(pm, f);
  EXPECT_NONFATAL_FAILURE(expect_oriented_as_input(pm, f), "not oriented as the input");
  EXPECT_NONFATAL_FAILURE(expect_valid_mesh(pm, f), "not oriented as the input");
}

TEST(RemeshChecks, OneFlippedComponentOfTwoIsFound) {
  const shapes::Shape a = shapes::icosphere(2), b = moved(shapes::icosphere(2), {5, 0, 0});
  const PreparedMesh pm = prepare_mesh(joined(a, b).poly());
  shapes::Shape b_flipped = b;
  for (Triangle& t : b_flipped.triangles) std::swap(t[1], t[2]);
  const PolyMesh out = joined(a, b_flipped).poly();
  expect_manifold_and_consistent(out);
  EXPECT_NONFATAL_FAILURE(expect_oriented_as_input(pm, out), "component 1");
}

TEST(RemeshChecks, OneFlippedFaceIsInconsistent) {
  const shapes::Shape s = shapes::icosphere(2);
  shapes::Shape bad = s;
  std::swap(bad.triangles[7][1], bad.triangles[7][2]);
  EXPECT_NONFATAL_FAILURE(expect_manifold_and_consistent(bad.poly()), "inconsistently oriented edges 3");
}

TEST(RemeshChecks, AHoleChangesTheBoundary) {
  const shapes::Shape s = shapes::icosphere(2);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const PolyMesh holed = without_face(s.poly(), 5);
  expect_manifold_and_consistent(holed);
  EXPECT_NONFATAL_FAILURE(expect_boundary_like_input(pm, holed), "boundary loops");
  EXPECT_NONFATAL_FAILURE(expect_euler_per_component(pm, holed), "chi 1, want 2");
  // And an open input whose output is closed.
  const shapes::Shape c = shapes::cylinder(24, 10);
  EXPECT_NONFATAL_FAILURE(expect_boundary_like_input(prepare_mesh(c.poly()), s.poly()), "boundary loops");
}

TEST(RemeshChecks, NonManifoldEdgesAndPinchedVerticesAreFound) {
  const shapes::Shape s = shapes::icosphere(2);
  {
    // A third face on an edge.
    PolyMesh m = s.poly();
    const Triangle t = s.triangles[0];
    m.positions.push_back(Vec3(3, 3, 3));
    m.add_face({t[1], t[0], Index(m.positions.size() - 1)});
    EXPECT_NONFATAL_FAILURE(expect_manifold_and_consistent(m), "nonmanifold edges 1");
  }
  {
    // Two spheres sharing one vertex: every edge fine, the vertex pinched.
    shapes::Shape two = joined(s, moved(s, {2, 0, 0}));
    const Index shared = 0, other = Index(s.positions.size());
    for (Triangle& t : two.triangles)
      for (Index& v : t)
        if (v == other) v = shared;
    EXPECT_NONFATAL_FAILURE(expect_manifold_and_consistent(two.poly()), "pinched vertices 1");
  }
  {
    PolyMesh m = s.poly();
    m.positions.push_back(Vec3(5, 5, 5));
    EXPECT_NONFATAL_FAILURE(expect_manifold_and_consistent(m), "unused vertices 1");
  }
  {
    PolyMesh m = s.poly();
    const Triangle t = s.triangles[0];
    m.face_vertices[1] = t[0];  // face 0 becomes (a, a, c)
    EXPECT_NONFATAL_FAILURE(expect_manifold_and_consistent(m), "repeated-vertex faces 1");
  }
}

TEST(RemeshChecks, EulerCharacteristicIsComparedPerComponent) {
  // Input: a sphere (chi 2) and a genus-2 slab (chi -2) far from it.
  const shapes::Shape sphere = shapes::icosphere(2);
  const shapes::Shape slab = moved(shapes::slab_with_holes(2, 3), {10, 0, 0});
  const PreparedMesh pm = prepare_mesh(joined(sphere, slab).poly());
  ASSERT_EQ(pm.mesh.num_components(), 2u);
  // Output: a torus inside each (chi 0 and 0). The total, 0, is the input's.
  const shapes::Shape t1 = moved(shapes::torus(20, 8), {0, 0, 0}, 0.2);
  const shapes::Shape t2 = moved(shapes::torus(20, 8), {12.5, 1.5, 0.5}, 0.1);
  const PolyMesh out = joined(t1, t2).poly();
  const PolyTopology topo = poly_topology(out);
  ASSERT_EQ(topo.component_chi.size(), 2u);
  EXPECT_EQ(topo.component_chi[0] + topo.component_chi[1],
            pm.mesh.components()[0].euler_characteristic + pm.mesh.components()[1].euler_characteristic);
  EXPECT_NONFATAL_FAILURE(expect_euler_per_component(pm, out), "want");
  // A missing component.
  EXPECT_NONFATAL_FAILURE(expect_euler_per_component(pm, sphere.poly()), "has 0 output components");
  // Two output components near one input component.
  EXPECT_NONFATAL_FAILURE(
      expect_euler_per_component(pm, joined(joined(sphere, moved(sphere, {0.1, 0, 0}, 0.5)), slab).poly()),
      "has 2 output components");
}

TEST(RemeshChecks, ExpectValidRejectsAFlippedRemesh) {
  const shapes::Shape s = shapes::icosphere(4);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 800;
  RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  expect_valid(pm, r);
  // The library's own verdict does not see a flip; the independent check does.
  r.mesh = flipped(r.mesh);
  EXPECT_NONFATAL_FAILURE(expect_valid(pm, r), "not oriented as the input");
}

TEST(RemeshChecks, NearestTriangleAgreesWithAScanOverAllFaces) {
  for (const shapes::Shape& s : {shapes::icosphere(3), shapes::slab_with_holes(2, 3), shapes::cylinder(30, 4, 1.0, 0.1)}) {
    const TriMesh m = s.mesh();
    const testing_util::detail::NearestTriangle nearest(m);
    Vec3 lo = m.position(0), hi = lo;
    for (Index v = 0; v < m.num_vertices(); ++v) {
      lo = lo.cwiseMin(m.position(v));
      hi = hi.cwiseMax(m.position(v));
    }
    // Points in and well outside the bounding box, deterministic.
    unsigned x = 12345;
    auto next = [&] {
      x = x * 1103515245u + 12345u;
      return double((x >> 8) & 0xffff) / 65535.0;
    };
    for (int k = 0; k < 300; ++k) {
      const Vec3 t(next(), next(), next());
      const Vec3 p = lo - 0.5 * (hi - lo) + 2.0 * t.cwiseProduct(hi - lo);
      const ClosestPoint scan = closest_point(m, p);
      const Triangle& tri = m.triangle(nearest.face(p));
      const Vec3 w = closest_point_on_triangle(p, m.position(tri[0]), m.position(tri[1]), m.position(tri[2]));
      const Vec3 q = w[0] * m.position(tri[0]) + w[1] * m.position(tri[1]) + w[2] * m.position(tri[2]);
      ASSERT_NEAR((q - p).norm(), scan.distance, 1e-12) << "point " << k;
    }
  }
}
