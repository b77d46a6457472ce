#include "hquad/mesh/prepare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "hquad/errors.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Every triangle gets its own three vertices, as in an STL file.
PolyMesh soup(const shapes::Shape& s) {
  PolyMesh p;
  for (const Triangle& t : s.triangles) {
    const Index base = Index(p.positions.size());
    for (Index v : t) p.positions.push_back(s.positions[v]);
    p.add_face({base, base + 1, base + 2});
  }
  return p;
}

PolyMesh cube_quads() {
  PolyMesh p;
  for (int i = 0; i < 8; ++i) p.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  p.add_face({0, 2, 3, 1});
  p.add_face({4, 5, 7, 6});
  p.add_face({0, 1, 5, 4});
  p.add_face({2, 6, 7, 3});
  p.add_face({0, 4, 6, 2});
  p.add_face({1, 3, 7, 5});
  return p;
}

}  // namespace

TEST(Prepare, CleanMeshIsUnchanged) {
  const auto s = shapes::icosphere(2);
  const PreparedMesh pm = prepare_mesh(s.poly());
  EXPECT_EQ(pm.mesh.num_vertices(), s.positions.size());
  EXPECT_EQ(pm.mesh.num_faces(), s.triangles.size());
  EXPECT_EQ(pm.repairs.welded + pm.repairs.degenerate_faces + pm.repairs.flipped + pm.repairs.unreferenced +
                pm.repairs.split_vertices,
            0u);
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) {
    EXPECT_EQ(pm.input_to_mesh[v], v);
    EXPECT_LT((pm.mesh.position(v) + pm.mesh.origin() - s.positions[v]).norm(), 1e-15);
  }
}

TEST(Prepare, WeldsTriangleSoup) {
  const auto s = shapes::uv_sphere(10, 12);
  const PreparedMesh pm = prepare_mesh(soup(s));
  EXPECT_EQ(pm.mesh.num_vertices(), s.positions.size());
  EXPECT_EQ(pm.repairs.welded, 3 * s.triangles.size() - s.positions.size());
  ASSERT_EQ(pm.mesh.num_components(), 1u);
  EXPECT_EQ(pm.mesh.components()[0].euler_characteristic, 2);
}

TEST(Prepare, WeldFindsCopiesAcrossCellSides) {
  // Each triangle's copies of a vertex jittered by up to a third of the weld
  // tolerance: many copies of one vertex then fall into different cells of
  // the weld's bucketing (16 tolerances wide), and every copy must still be
  // welded. The vertex count shows a missed neighbour cell.
  const auto s = shapes::grid(60, 60, 1.0, 1.0);
  PolyMesh p = soup(s);
  const double tol = 1e-7 * std::sqrt(2.0);  // the default, relative to the bounding-box diagonal
  std::uint32_t state = 12345;
  auto jitter = [&] {
    state = state * 1664525u + 1013904223u;
    return (double(state >> 8) / double(1u << 24) - 0.5) * (2.0 / 3.0) * tol / std::sqrt(3.0);
  };
  for (Vec3& q : p.positions) q += Vec3(jitter(), jitter(), jitter());
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.mesh.num_vertices(), s.positions.size());
  EXPECT_EQ(pm.repairs.welded, 3 * s.triangles.size() - s.positions.size());
}

TEST(Prepare, WeldIsRelativeToTheModelSize) {
  for (double scale : {1e-4, 1.0, 1e5}) {
    auto s = shapes::torus(16, 8);
    for (Vec3& p : s.positions) p = p * scale + Vec3(1e6, -2e6, 3e6) * (scale > 1 ? 1.0 : 0.0);
    const PreparedMesh pm = prepare_mesh(soup(s));
    EXPECT_EQ(pm.mesh.num_vertices(), s.positions.size()) << scale;
    EXPECT_EQ(pm.mesh.components()[0].genus, 1) << scale;
  }
}

TEST(Prepare, NoWeldWithZeroTolerance) {
  const auto s = shapes::uv_sphere(6, 8);
  PrepareOptions o;
  o.weld_tolerance = 0;
  const PreparedMesh pm = prepare_mesh(soup(s), o);
  EXPECT_EQ(pm.repairs.welded, 0u);
  EXPECT_EQ(pm.mesh.num_components(), s.triangles.size());
  EXPECT_THROW(prepare_mesh(s.poly(), PrepareOptions{-1.0}), OptionError);
}

TEST(Prepare, TriangulatesQuads) {
  const PreparedMesh pm = prepare_mesh(cube_quads());
  EXPECT_EQ(pm.repairs.triangulated_polygons, 6u);
  EXPECT_EQ(pm.mesh.num_faces(), 12u);
  EXPECT_EQ(pm.mesh.components()[0].euler_characteristic, 2);
  // Outward orientation of the input is kept: the vector area of the +z face points up.
  double up = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) {
    const Vec3 n = pm.mesh.face_vector_area(f);
    const Triangle& t = pm.mesh.triangle(f);
    if (pm.mesh.position(t[0]).z() > 0.4 && pm.mesh.position(t[1]).z() > 0.4 && pm.mesh.position(t[2]).z() > 0.4)
      up += n.z();
  }
  EXPECT_GT(up, 0);
}

TEST(Prepare, FlipsTheMinority) {
  auto s = shapes::icosphere(1);
  for (int f : {0, 5, 17}) std::swap(s.triangles[f][1], s.triangles[f][2]);
  const PreparedMesh pm = prepare_mesh(s.poly());
  EXPECT_EQ(pm.repairs.flipped, 3u);
  EXPECT_EQ(pm.mesh.components()[0].euler_characteristic, 2);
  // A mesh wound inside-out as a whole is consistent: nothing is flipped.
  auto r = shapes::icosphere(1);
  for (Triangle& t : r.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(prepare_mesh(r.poly()).repairs.flipped, 0u);
}

TEST(Prepare, DropsDegenerateAndUnreferenced) {
  auto s = shapes::icosphere(1);
  PolyMesh p = s.poly();
  p.positions.emplace_back(5, 5, 5);  // unreferenced
  p.add_face({0, 0, 1});              // repeated index
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.unreferenced, 1u);
  EXPECT_EQ(pm.repairs.degenerate_faces, 1u);
  EXPECT_EQ(pm.input_to_mesh.back(), kInvalid);
  EXPECT_EQ(pm.mesh.num_vertices(), s.positions.size());
}

TEST(Prepare, ZeroAreaFaceIsRemovedWithoutLeavingAHole) {
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
  p.add_face({0, 1, 4});
  p.add_face({1, 2, 4});
  p.add_face({0, 2, 3});
  p.add_face({0, 4, 2});  // zero area: vertex 4 lies on edge 0-2
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.degenerate_faces, 1u);
  EXPECT_EQ(pm.repairs.edge_splits, 1u);
  EXPECT_EQ(pm.mesh.num_faces(), 4u);
  ASSERT_EQ(pm.mesh.boundary_loops().size(), 1u);
  EXPECT_EQ(pm.mesh.boundary_loops()[0].size(), 4u);
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) EXPECT_GT(pm.mesh.face_area(f), 0.1);
}

TEST(Prepare, SplitsPinchedVertex) {
  // Two tetrahedra sharing one vertex: a closed surface pinched at vertex 0.
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  for (const auto& t : std::vector<Triangle>{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
    p.add_face({t[0], t[1], t[2]});
  for (const auto& t : std::vector<Triangle>{{0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}})
    p.add_face({t[0], t[1], t[2]});
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.split_vertices, 1u);
  ASSERT_EQ(pm.mesh.num_components(), 2u);
  for (const auto& c : pm.mesh.components()) EXPECT_EQ(c.euler_characteristic, 2);
  EXPECT_EQ(pm.mesh.num_vertices(), 8u);
  EXPECT_EQ(pm.mesh_to_input[7], 0u);
}

// A mesh that needs neither an edge cut nor a zero-area repair reuses its
// first pairing (flipped where oriented) for the pinched vertices: with faces
// to flip on both sheets of the pinch, the split and the orientation are
// those of a fresh pairing (each tetrahedron closed, outward or inward as a whole).
TEST(Prepare, SplitsPinchedVertexOfFlippedFaces) {
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  // Face 1 of the first and face 6 of the second tetrahedron wound the other way.
  for (const auto& t : std::vector<Triangle>{{0, 2, 1}, {0, 3, 1}, {0, 3, 2}, {1, 2, 3}})
    p.add_face({t[0], t[1], t[2]});
  for (const auto& t : std::vector<Triangle>{{0, 5, 4}, {0, 4, 6}, {0, 5, 6}, {4, 5, 6}})
    p.add_face({t[0], t[1], t[2]});
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.flipped, 2u);
  EXPECT_EQ(pm.repairs.split_vertices, 1u);
  EXPECT_EQ(pm.repairs.degenerate_faces, 0u);
  ASSERT_EQ(pm.mesh.num_components(), 2u);
  for (const auto& c : pm.mesh.components()) {
    EXPECT_EQ(c.euler_characteristic, 2);
    EXPECT_EQ(c.vertices, 4u);
  }
  EXPECT_TRUE(pm.mesh.boundary_loops().empty());
  EXPECT_EQ(pm.mesh.num_vertices(), 8u);
  EXPECT_EQ(pm.mesh_to_input[7], 0u);
}

TEST(Prepare, SplitsBowtie) {
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  p.add_face({0, 1, 2});
  p.add_face({0, 3, 4});
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.split_vertices, 1u);
  EXPECT_EQ(pm.mesh.num_components(), 2u);
  EXPECT_EQ(pm.mesh.boundary_loops().size(), 2u);
}

TEST(Prepare, StrictModeRejectsNonManifoldEdge) {
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  p.add_face({0, 1, 2});
  p.add_face({1, 0, 3});
  p.add_face({0, 1, 4});
  PrepareOptions strict;
  strict.strict = true;
  try {
    prepare_mesh(p, strict);
    FAIL();
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold edge between vertices 0 and 1"), std::string::npos)
        << e.what();
  }
  // The default cuts it: the two faces that continue each other flat form one sheet.
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.non_manifold_edges_split, 1u);
  EXPECT_EQ(pm.mesh.num_components(), 2u);
  EXPECT_EQ(pm.mesh.num_vertices(), 7u);
}

namespace {

// The components of `pm` as (faces, vertices, Euler characteristic,
// boundary loops), sorted, for comparisons that do not depend on numbering.
std::vector<std::array<int, 4>> component_summary(const PreparedMesh& pm) {
  std::vector<std::array<int, 4>> out;
  for (const auto& c : pm.mesh.components())
    out.push_back({int(c.faces), int(c.vertices), int(c.euler_characteristic), int(c.boundary_loops)});
  std::sort(out.begin(), out.end());
  return out;
}

// Appends `p` to `to` with vertex i of `p` renamed `rename[i]` where given.
void append(PolyMesh& to, const PolyMesh& p, const Vec3& shift, const std::vector<std::pair<Index, Index>>& rename) {
  std::vector<Index> id(p.positions.size());
  for (Index v = 0; v < p.positions.size(); ++v) {
    id[v] = Index(to.positions.size());
    for (const auto& [from, into] : rename)
      if (from == v) id[v] = into;
    if (id[v] == to.positions.size()) to.positions.push_back(p.positions[v] + shift);
  }
  for (Index f = 0; f < p.num_faces(); ++f) {
    std::vector<Index> c;
    for (Index i = 0; i < p.face_size(f); ++i) c.push_back(id[p.face(f)[i]]);
    to.add_face(c);
  }
}

}  // namespace

TEST(Prepare, CutsTJunctionOfThreeSheets) {
  // Edge a-b with two flat sheets (y < 0 and y > 0, normals +z) and a stem
  // hanging below (z < 0): the flat continuation is one sheet, the stem another.
  PolyMesh p;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -1, 0}, {0, -1, 0}, {1, 0, -1}, {0, 0, -1}};
  p.add_face({0, 1, 2});
  p.add_face({0, 2, 3});
  p.add_face({1, 0, 5});
  p.add_face({1, 5, 4});
  p.add_face({0, 1, 6});
  p.add_face({0, 6, 7});
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.non_manifold_edges_split, 1u);
  EXPECT_EQ(pm.repairs.flipped, 0u);
  EXPECT_EQ(pm.mesh.num_vertices(), 10u);
  const std::vector<std::array<int, 4>> want = {{2, 4, 1, 1}, {4, 6, 1, 1}};
  EXPECT_EQ(component_summary(pm), want);
  // The stem's vertices are the ones apart from the flat sheet.
  const Index stem_tip = pm.input_to_mesh[6], flat = pm.input_to_mesh[2];
  EXPECT_NE(pm.mesh.vertex_component(stem_tip), pm.mesh.vertex_component(flat));
  // Whichever way the stem is wound.
  PolyMesh q = p;
  q.face_vertices.clear();
  q.face_start = {0};
  for (Index f = 0; f < 4; ++f) q.add_face({p.face(f)[0], p.face(f)[1], p.face(f)[2]});
  q.add_face({1, 0, 7});
  q.add_face({1, 7, 6});
  EXPECT_EQ(component_summary(prepare_mesh(q)), want);
}

TEST(Prepare, CutsTwoSolidsTouchingAlongAnEdge) {
  // Cube [0,1]^3 and cube [-1,0]x[-1,0]x[0,1] share the edge x = y = 0.
  PolyMesh p;
  append(p, cube_quads(), Vec3::Zero(), {});
  append(p, cube_quads(), Vec3(-1, -1, 0), {{3, 0}, {7, 4}});
  ASSERT_EQ(p.positions.size(), 14u);
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.non_manifold_edges_split, 1u);
  EXPECT_EQ(pm.repairs.split_vertices, 2u);
  EXPECT_EQ(pm.repairs.flipped, 0u);
  EXPECT_EQ(pm.mesh.num_vertices(), 16u);
  const std::vector<std::array<int, 4>> want = {{12, 8, 2, 0}, {12, 8, 2, 0}};
  EXPECT_EQ(component_summary(pm), want);
  // Also with the solids in the other two quadrants around the edge.
  PolyMesh r;
  append(r, cube_quads(), Vec3(-1, 0, 0), {});
  append(r, cube_quads(), Vec3(0, -1, 0), {{2, 1}, {6, 5}});
  const PreparedMesh pr = prepare_mesh(r);
  EXPECT_EQ(pr.repairs.non_manifold_edges_split, 1u);
  EXPECT_EQ(component_summary(pr), want);
}

TEST(Prepare, CutsSheetGluedToASolid) {
  // A fin along the cube's edge x = y = 0, pointing away from the cube.
  PolyMesh p;
  append(p, cube_quads(), Vec3::Zero(), {});
  p.positions.emplace_back(-1, -1, 0);
  p.positions.emplace_back(-1, -1, 1);
  p.add_face({0, 4, 9, 8});
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.non_manifold_edges_split, 1u);
  const std::vector<std::array<int, 4>> want = {{2, 4, 1, 1}, {12, 8, 2, 0}};
  EXPECT_EQ(component_summary(pm), want);
  PrepareOptions strict;
  strict.strict = true;
  EXPECT_THROW(prepare_mesh(p, strict), TopologyError);
}

TEST(Prepare, CutsPocketGluedOnATriangleKeepingTheSurfaceClosed) {
  // A closed cube of triangles and a cup of three faces over its triangle
  // 0-2-3 (apex below the bottom face): the three edges of that triangle have
  // three faces each. Wound as a spike of the cube, the cup replaces the
  // triangle (left over as a face of its own); wound the other way it is a
  // pocket of its own and the cube keeps its triangle. Either way the
  // surface stays closed.
  PolyMesh cube;
  const PolyMesh q = cube_quads();
  cube.positions = q.positions;
  for (Index f = 0; f < q.num_faces(); ++f) {
    const Index* c = q.face(f);
    cube.add_face({c[0], c[1], c[2]});
    cube.add_face({c[0], c[2], c[3]});
  }
  cube.positions.emplace_back(0.3, 0.6, -0.5);
  for (bool spike : {true, false}) {
    PolyMesh p = cube;
    const Index d = 8;
    for (const auto& e : std::vector<std::array<Index, 2>>{{0, 2}, {2, 3}, {3, 0}})
      spike ? p.add_face({e[0], e[1], d}) : p.add_face({e[1], e[0], d});
    const PreparedMesh pm = prepare_mesh(p);
    EXPECT_EQ(pm.repairs.non_manifold_edges_split, 3u);
    const std::vector<std::array<int, 4>> want =
        spike ? std::vector<std::array<int, 4>>{{1, 3, 1, 1}, {14, 9, 2, 0}}
              : std::vector<std::array<int, 4>>{{3, 4, 1, 1}, {12, 8, 2, 0}};
    EXPECT_EQ(component_summary(pm), want) << (spike ? "spike" : "pocket");
  }
}

TEST(Prepare, CutsBookOfManyPages) {
  // 70 triangles on one edge, wound alternately (past the exact pairing's
  // limit, so neighbours are paired greedily): 35 sheets of two pages.
  PolyMesh p;
  p.positions = {{0, 0, 0}, {0, 0, 1}};
  for (int k = 0; k < 70; ++k) {
    const double a = 2 * M_PI * k / 70;
    p.positions.emplace_back(std::cos(a), std::sin(a), 0.5);
    const Index c = Index(p.positions.size() - 1);
    k % 2 ? p.add_face({0, 1, c}) : p.add_face({1, 0, c});
  }
  const PreparedMesh pm = prepare_mesh(p);
  EXPECT_EQ(pm.repairs.non_manifold_edges_split, 1u);
  const std::vector<std::array<int, 4>> want(35, std::array<int, 4>{2, 4, 1, 1});
  EXPECT_EQ(component_summary(pm), want);
}

TEST(Prepare, NonManifoldEdgeOnAMoebiusStripStillRefused) {
  PolyMesh p;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, w = 0.3 * std::cos(a / 2), h = 0.3 * std::sin(a / 2);
    p.positions.emplace_back((1 + w) * std::cos(a), (1 + w) * std::sin(a), h);
    p.positions.emplace_back((1 - w) * std::cos(a), (1 - w) * std::sin(a), -h);
  }
  for (int i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    Index c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);
    p.add_face({a, c, b});
    p.add_face({b, c, d});
  }
  // A fin on the strip's first edge a-c makes that edge non-manifold; the cut
  // takes the fin off, and the band left is still one-sided.
  p.positions.emplace_back(1.5, 0.5, 1.0);
  p.add_face({0, 2, Index(p.positions.size() - 1)});
  try {
    prepare_mesh(p);
    FAIL();
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("not orientable"), std::string::npos) << e.what();
  }
}

TEST(Prepare, RejectsMoebiusStrip) {
  PolyMesh p;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, w = 0.3 * std::cos(a / 2), h = 0.3 * std::sin(a / 2);
    p.positions.emplace_back((1 + w) * std::cos(a), (1 + w) * std::sin(a), h);
    p.positions.emplace_back((1 - w) * std::cos(a), (1 - w) * std::sin(a), -h);
  }
  for (int i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    Index c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    p.add_face({a, c, b});
    p.add_face({b, c, d});
  }
  try {
    prepare_mesh(p);
    FAIL();
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("not orientable"), std::string::npos) << e.what();
  }
}

TEST(Prepare, RejectsBadInput) {
  PolyMesh empty;
  EXPECT_THROW(prepare_mesh(empty), InputError);
  PolyMesh nan = shapes::icosphere(0).poly();
  nan.positions[3].y() = std::nan("");
  EXPECT_THROW(prepare_mesh(nan), InputError);
  PolyMesh bad = shapes::icosphere(0).poly();
  bad.face_vertices[4] = 99;
  EXPECT_THROW(prepare_mesh(bad), InputError);
  PolyMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.add_face({0, 1, 2});
  EXPECT_THROW(prepare_mesh(flat), InputError);
}
