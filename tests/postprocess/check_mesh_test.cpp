#include "hquad/postprocess/check_mesh.h"

#include <gtest/gtest.h>

using namespace hquad;

TEST(CountTJunctions, VertexOnAnotherFacesEdgeIsOne) {
  // Two quads side by side, the right one split in two: vertex 6 lies on
  // the left quad's edge 1-2 without being its corner (a crack).
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0), Vec3(0, 2, 0), Vec3(2, 0, 0), Vec3(2, 2, 0),
                 Vec3(1, 1, 0), Vec3(2, 1, 0)};
  m.add_face({0, 1, 2, 3});
  m.add_face({1, 4, 7, 6});
  m.add_face({6, 7, 5, 2});
  EXPECT_EQ(count_t_junctions(m), 1u);
  // With 6 as a corner of the left face (a straight angle), there is no crack.
  PolyMesh c;
  c.positions = m.positions;
  c.add_face({0, 1, 6, 2, 3});
  c.add_face({1, 4, 7, 6});
  c.add_face({6, 7, 5, 2});
  EXPECT_EQ(count_t_junctions(c), 0u);
}
