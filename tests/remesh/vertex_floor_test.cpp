// The fewest vertices an output can have (vertex_floor.h): the bound per
// component, from its Euler characteristic and rims, and its sum.
#include <gtest/gtest.h>

#include "hquad/mesh/prepare.h"
#include "hquad/vertex_floor.h"
#include "shapes.h"

using namespace hquad;

TEST(VertexFloor, SmallestMeshesOfClosedSurfacesAndSurfacesWithRims) {
  EXPECT_EQ(smallest_mesh_vertices(2, 0), 4u);   // sphere: the tetrahedron
  EXPECT_EQ(smallest_mesh_vertices(0, 0), 7u);   // torus: Csaszar's 7
  EXPECT_EQ(smallest_mesh_vertices(-2, 0), 9u);  // genus 2: Heawood's bound
  EXPECT_EQ(smallest_mesh_vertices(1, 1), 4u);   // disk: never below a tetrahedron's 4
  EXPECT_EQ(smallest_mesh_vertices(0, 2), 6u);   // annulus: two rims of 3
  EXPECT_EQ(smallest_mesh_vertices(-3, 5), 15u); // a sphere with 5 holes: 5 rims of 3
}

TEST(VertexFloor, SumsOverTheComponents) {
  shapes::Shape s = shapes::icosphere(2);
  shapes::append(s, shapes::torus(12, 8), Vec3(4, 0, 0), Vec3(1, 1, 1));
  shapes::append(s, shapes::icosphere(1), Vec3(-4, 0, 0), Vec3(0.1, 0.1, 0.1));
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 3u);
  EXPECT_EQ(vertex_floor(pm.mesh), 4u + 7u + 4u);
}
