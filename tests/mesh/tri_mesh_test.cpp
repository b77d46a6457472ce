#include "hquad/mesh/tri_mesh.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <string>

#include "hquad/errors.h"
#include "shapes.h"

using namespace hquad;

namespace {

void expect_valid_connectivity(const TriMesh& m) {
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    const Index t = m.twin(h);
    if (t == kInvalid) continue;
    EXPECT_EQ(m.twin(t), h);
    EXPECT_EQ(m.from(t), m.to(h));
    EXPECT_EQ(m.to(t), m.from(h));
  }
  for (Index v = 0; v < m.num_vertices(); ++v)
    m.for_each_outgoing(v, [&](Index h) { EXPECT_EQ(m.from(h), v); });
}

}  // namespace

TEST(TriMesh, SphereIsClosedGenusZero) {
  const TriMesh m = shapes::uv_sphere(12, 16).mesh();
  expect_valid_connectivity(m);
  ASSERT_EQ(m.num_components(), 1u);
  EXPECT_EQ(m.components()[0].euler_characteristic, 2);
  EXPECT_EQ(m.components()[0].genus, 0);
  EXPECT_TRUE(m.boundary_loops().empty());
  EXPECT_EQ(m.valence(0), 16u);
}

TEST(TriMesh, TorusAndSlabs) {
  const TriMesh t = shapes::torus(20, 10).mesh();
  expect_valid_connectivity(t);
  EXPECT_EQ(t.components()[0].genus, 1);
  for (int g = 1; g <= 3; ++g) {
    const TriMesh s = shapes::slab_with_holes(g, 2).mesh();
    expect_valid_connectivity(s);
    ASSERT_EQ(s.num_components(), 1u);
    EXPECT_EQ(s.components()[0].genus, g);
    EXPECT_TRUE(s.boundary_loops().empty());
  }
}

TEST(TriMesh, CylinderHasTwoBoundaryLoops) {
  const TriMesh m = shapes::cylinder(16, 5).mesh();
  expect_valid_connectivity(m);
  ASSERT_EQ(m.boundary_loops().size(), 2u);
  EXPECT_EQ(m.boundary_loops()[0].size(), 16u);
  EXPECT_EQ(m.components()[0].euler_characteristic, 0);
  EXPECT_EQ(m.components()[0].genus, 0);
  for (Index v = 0; v < 16; ++v) {
    EXPECT_TRUE(m.is_boundary_vertex(v));
    EXPECT_EQ(m.valence(v), 4u);
  }
}

TEST(TriMesh, GridBoundaryWalk) {
  const TriMesh m = shapes::grid(4, 3).mesh();
  ASSERT_EQ(m.boundary_loops().size(), 1u);
  EXPECT_EQ(m.boundary_loops()[0].size(), 14u);
  EXPECT_EQ(m.components()[0].euler_characteristic, 1);
  EXPECT_NEAR(m.bbox_diagonal(), std::sqrt(2.0), 1e-15);
}

TEST(TriMesh, RejectsNonManifoldEdge) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  EXPECT_THROW(TriMesh::build(p, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), TopologyError);
}

TEST(TriMesh, RejectsInconsistentOrientationAndBowtie) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  EXPECT_THROW(TriMesh::build(p, {{0, 1, 2}, {0, 1, 3}}), TopologyError);
  std::vector<Vec3> q = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  EXPECT_THROW(TriMesh::build(q, {{0, 1, 2}, {0, 3, 4}}), TopologyError);
}

TEST(TriMesh, RejectsBadIndices) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(TriMesh::build(p, {{0, 1, 3}}), InputError);
  EXPECT_THROW(TriMesh::build(p, {{0, 1, 1}}), InputError);
}

// The twins and the vertex fans are found on several threads: the mesh and
// the error (the first problem in index order) are those of one thread.
TEST(TriMesh, SameConnectivityAndErrorOnAnyThreadCount) {
  const shapes::Shape g = shapes::grid(120, 120);  // 28,800 triangles: many blocks
  auto build_in = [](int threads, const shapes::Shape& s, std::vector<Triangle> extra) {
    std::vector<Triangle> tris = s.triangles;
    tris.insert(tris.end(), extra.begin(), extra.end());
    tbb::task_arena arena(threads);
    return arena.execute([&] { return TriMesh::build(s.positions, tris); });
  };
  const TriMesh one = build_in(1, g, {}), four = build_in(4, g, {});
  expect_valid_connectivity(four);
  for (Index h = 0; h < one.num_halfedges(); ++h) ASSERT_EQ(one.twin(h), four.twin(h));
  for (Index v = 0; v < one.num_vertices(); ++v) ASSERT_EQ(one.vertex_halfedge(v), four.vertex_halfedge(v));
  EXPECT_EQ(one.boundary_loops(), four.boundary_loops());
  // A third face on two edges far apart: both runs name the first one.
  const Triangle a = g.triangles[100], b = g.triangles[20000];
  const std::vector<Triangle> extra = {{b[1], b[0], b[2]}, {a[1], a[0], a[2]}};
  std::string first, again;
  try {
    build_in(1, g, extra);
  } catch (const TopologyError& e) {
    first = e.what();
  }
  try {
    build_in(4, g, extra);
  } catch (const TopologyError& e) {
    again = e.what();
  }
  bool names_a = false;  // an edge of the lower face a, not of b
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      names_a = names_a || first.find("edge (" + std::to_string(a[i]) + ", " + std::to_string(a[j]) + ")") !=
                               std::string::npos;
  EXPECT_TRUE(names_a) << first;
  EXPECT_EQ(first, again);
}
