// Tiny inputs, upsampling, many small parts and many thin handles: each gives
// a valid output near its target, in a bounded number of rounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>

#include "component_topology.h"
#include "hquad/errors.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/keep_input_components.h"
#include "hquad/refine_coarse_input.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/remesh_post_process.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

shapes::Shape one_triangle() {
  shapes::Shape s;
  s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  s.triangles = {{0, 1, 2}};
  return s;
}

// Appends b to a (a separate component).
void append(shapes::Shape& a, const shapes::Shape& b, const Vec3& offset, double scale) {
  shapes::append(a, b, offset, Vec3::Constant(scale));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void expect_near_target(const RemeshResult& r, std::size_t target) {
  EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
}

}  // namespace

TEST(HardInputs, SingleTriangleIsUpsampledToTheTarget) {
  const PreparedMesh pm = prepare_mesh(one_triangle().poly());
  const auto t0 = std::chrono::steady_clock::now();
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {1, 1.0}}));
  EXPECT_LT(seconds_since(t0), 60.0);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_GT(r.input_subdivisions, 0);
  expect_near_target(r, 5000);
}

TEST(HardInputs, TetrahedronIsUpsampledToTheTarget) {
  const PreparedMesh pm = prepare_mesh(shapes::tetrahedron().poly());
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {3, 1.0}}));
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_TRUE(r.check.closed());
  EXPECT_EQ(r.check.euler_characteristic(), 2);
  expect_near_target(r, 5000);
}

// The bound on the spacing correction: without the subdivision a single
// triangle's net stays far sparser than the target whatever h is, and the
// correction used to shrink h round after round (each round slower) without
// end. Now h stays within max_spacing_change of the first estimate, and the
// rounds stop once it sits at that bound.
TEST(HardInputs, SpacingCorrectionIsBoundedOnACoarseInput) {
  const PreparedMesh pm = prepare_mesh(one_triangle().poly());
  RemeshOptions o;
  o.refine_coarse_input = false;
  o.target_vertices = 5000;
  const auto t0 = std::chrono::steady_clock::now();
  RemeshResult r;
  try {
    r = remesh(pm, points({{0, 0.0}, {1, 1.0}}), o);
  } catch (const InternalError&) {
    SUCCEED() << "no valid net: a clear error, also fine";
    return;
  }
  EXPECT_LT(seconds_since(t0), 60.0);
  EXPECT_LE(r.attempts, o.max_attempts);
  const double h0 = std::sqrt(1.08 * 0.5 / 5000.0);
  EXPECT_GE(r.spacing, h0 / o.max_spacing_change * (1 - 1e-12));
  expect_valid(pm, r);
}

TEST(HardInputs, AttemptsAreBounded) {
  const auto s = shapes::uv_sphere(30, 40);
  const PreparedMesh pm = prepare_mesh(s.poly());
  for (int max : {1, 2}) {
    RemeshOptions o;
    o.target_vertices = 700;
    o.max_attempts = max;
    o.max_fold_refinements = 0;
    const RemeshResult r = remesh(pm, points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}}), o);
    EXPECT_LE(r.attempts, max);
    expect_valid(pm, r);
  }
}

TEST(HardInputs, CoarseInputLevels) {
  const TriMesh m = one_triangle().mesh();
  EXPECT_EQ(coarse_input_levels(m, 0.5), 0);  // edges about 1-1.4 h: fine as it is
  const int levels = coarse_input_levels(m, 0.01);
  EXPECT_GT(levels, 0);
  EXPECT_LE(1.0 / double(1 << levels), 2.0 * 0.01 + 1e-12);
  CoarseInputOptions capped;
  capped.max_levels = 2;
  EXPECT_EQ(coarse_input_levels(m, 1e-4, capped), 2);
}

TEST(HardInputs, RefinedPointsMapBackExactly) {
  const auto s = shapes::tetrahedron();
  const PreparedMesh pm = prepare_mesh(s.poly());
  VertexData<double> u = {0.0, 0.3, 0.6, 1.0};
  const RefinedInput fine = refine_input(pm, u, 3);
  EXPECT_EQ(fine.prepared.mesh.num_faces(), 4u * 64u);
  EXPECT_EQ(fine.prepared.mesh.num_components(), 1u);
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) {
    const SurfacePoint p = to_input_point(pm.mesh, fine, SurfacePoint::at_vertex(v));
    EXPECT_EQ(p.kind, SurfacePoint::Kind::Vertex);
    EXPECT_EQ(p.element, v);
  }
  const TriMesh& fm = fine.prepared.mesh;
  for (Index v = 0; v < fm.num_vertices(); ++v) {
    const SurfacePoint p = to_input_point(pm.mesh, fine, SurfacePoint::at_vertex(v));
    EXPECT_NO_THROW(p.validate(pm.mesh));
    EXPECT_LT((p.position(pm.mesh) - fm.position(v)).norm(), 1e-12);
    EXPECT_NEAR(p.interpolate(pm.mesh, u), fine.u[v], 1e-12);  // the same linear field
  }
  for (Index f = 0; f < fm.num_faces(); f += 5) {
    const SurfacePoint q = SurfacePoint::in_face(f, Vec3(0.2, 0.3, 0.5));
    const SurfacePoint p = to_input_point(pm.mesh, fine, q);
    EXPECT_EQ(p.kind, SurfacePoint::Kind::Face);
    EXPECT_LT((p.position(pm.mesh) - q.position(fm)).norm(), 1e-12);
  }
}

TEST(HardInputs, ComponentsKeptAndSubstituted) {
  shapes::Shape s = shapes::icosphere(2);
  append(s, shapes::icosphere(1), Vec3(3, 0, 0), 0.2);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const TriMesh& m = pm.mesh;
  ASSERT_EQ(m.num_components(), 2u);
  // An "output" holding only the big sphere's input triangles: the small one is missing.
  PolyMesh out;
  std::vector<SurfacePoint> pts;
  std::vector<char> straight;
  std::vector<Index> id(m.num_vertices(), kInvalid);
  for (Index f = 0; f < m.num_faces(); ++f) {
    if (m.face_component(f) != m.face_component(0)) continue;
    Index tri[3];
    for (int i = 0; i < 3; ++i) {
      const Index v = m.triangle(f)[i];
      if (id[v] == kInvalid) {
        id[v] = Index(out.positions.size());
        out.positions.push_back(m.position(v) + m.origin());
        pts.push_back(SurfacePoint::at_vertex(v));
        straight.push_back(0);
      }
      tri[i] = id[v];
    }
    out.add_face(tri, 3);
  }
  std::vector<char> kept = components_kept(m, out, pts);
  EXPECT_EQ(kept[m.face_component(0)], 1);
  EXPECT_EQ(kept[1 - m.face_component(0)], 0);
  std::vector<char> replace(2, 0);
  replace[1 - m.face_component(0)] = 1;
  const std::size_t added = substitute_input_components(m, replace, out, pts, straight);
  EXPECT_EQ(added, 42u);
  kept = components_kept(m, out, pts);
  EXPECT_EQ(kept[0] + kept[1], 2);
}

// 40 small spheres (icospheres of 42 vertices, no room for a net of their own
// at this target) around one big one: every part is in the output, each
// closed with chi 2, and the target counts them all.
TEST(HardInputs, ManySmallSpheresAroundABigOne) {
  shapes::Shape s = shapes::uv_sphere(40, 60, 1.0);
  for (int k = 0; k < 40; ++k)
    append(s, shapes::icosphere(1), Vec3(3.0 + 0.5 * (k % 8), 0.5 * (k / 8), 0), 0.08 + 0.002 * k);
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 41u);
  RemeshOptions o;
  o.target_vertices = 3000;
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_TRUE(r.check.closed());
  expect_near_target(r, o.target_vertices);
}

// A plate of genus 12 whose handles are one voxel thick, asked for few vertices.
TEST(HardInputs, HighGenusPlateWithThinHandles) {
  const auto s = shapes::slab_with_holes(12, 3);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 2000;
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_EQ(r.check.euler_characteristic(), 2 - 2 * 12);
  expect_near_target(r, o.target_vertices);
}

// Upsampling a genus-3 mesh of 3.3k vertices to 5000 (a guard: the issue's
// 3.6k-vertex mesh that gave 5760 is not this one, which today's main
// already meets; the swinging correction and the count after the
// post-processes are tested in vertex_target_test.cpp).
TEST(HardInputs, GenusThreeUpsampledWithinTenPercent) {
  const auto s = shapes::slab_with_holes(3, 7);
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_GT(pm.mesh.num_vertices(), 3000u);
  ASSERT_LT(pm.mesh.num_vertices(), 5000u);
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh));
  expect_valid(pm, r);
  EXPECT_EQ(r.check.euler_characteristic(), -4);
  expect_near_target(r, 5000);
}

TEST(HardInputs, TopologyDefectVerticesAreFound) {
  EXPECT_TRUE(topology_defect_vertices(shapes::icosphere(1).poly()).empty());
  // Two triangles touching at vertex 0 only (a pinch).
  PolyMesh pinch;
  pinch.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)};
  pinch.add_face({0, 1, 2});
  pinch.add_face({0, 3, 4});
  EXPECT_EQ(topology_defect_vertices(pinch), std::vector<Index>{0});
  // Three triangles on the edge 0-1.
  PolyMesh fin;
  fin.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
  fin.add_face({0, 1, 2});
  fin.add_face({1, 0, 3});
  fin.add_face({1, 0, 4});
  EXPECT_EQ(topology_defect_vertices(fin), (std::vector<Index>{0, 1}));
  // A face visiting vertex 2 twice.
  PolyMesh twice;
  twice.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(2, 1, 0)};
  twice.add_face({0, 1, 2, 4, 2, 3});
  EXPECT_EQ(topology_defect_vertices(twice).size(), 5u);
}

// A raw scan's loose pieces: one large surface, 20 tiny tetrahedra and 20
// single triangles. With automatic constraints the tetrahedra had only their
// seed (their other vertices tie) and the run failed; now every piece is in
// the output with its own topology, and the target counts them all.
TEST(HardInputs, ScanWithPiecesOfAFewTriangles) {
  shapes::Shape s = shapes::uv_sphere(40, 60, 1.0);
  for (int k = 0; k < 20; ++k) append(s, shapes::tetrahedron(), Vec3(3.0 + 0.5 * (k % 8), 0.5 * (k / 8), 0), 0.1 + 0.003 * k);
  for (int k = 0; k < 20; ++k) append(s, one_triangle(), Vec3(3.0 + 0.5 * (k % 8), 0.5 * (k / 8), 2), 0.1 + 0.003 * k);
  const PreparedMesh pm = prepare_mesh(s.poly());
  ASSERT_EQ(pm.mesh.num_components(), 41u);
  const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints);
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  expect_near_target(r, 5000);
  std::cout << "pieces kept as input triangles: " << r.input_components_kept << "\n";
}

namespace {

// A sphere with u = z beside a second part on which u is constant: no line
// can be traced there, so no net covers it and every round fails on it.
struct FlatPart {
  PreparedMesh pm;
  VertexData<double> u;
};
FlatPart sphere_and_flat_part(const shapes::Shape& part, double scale) {
  shapes::Shape s = shapes::uv_sphere(30, 40, 1.0);
  const Index n = Index(s.positions.size());
  append(s, part, Vec3(3, 0, 0), scale);
  FlatPart f{prepare_mesh(s.poly()), {}};
  f.u.resize(f.pm.mesh.num_vertices());
  for (Index v = 0; v < f.pm.mesh.num_vertices(); ++v) {
    const Index in = f.pm.mesh_to_input[v];
    f.u[v] = in < n ? f.pm.mesh.position(v).z() : 0.0;
  }
  return f;
}

}  // namespace

// A tiny part (area below 4 h^2) no net covers is written as its own input
// triangles within the round.
TEST(HardInputs, TinyPartWithoutANetKeepsItsInputTriangles) {
  const FlatPart f = sphere_and_flat_part(shapes::icosphere(2), 0.05);
  RemeshOptions o;
  o.target_vertices = 600;
  const RemeshResult r = remesh_with_field(f.pm, f.u, o);
  expect_valid(f.pm, r);
  expect_components_kept(f.pm, r);
  EXPECT_EQ(r.input_components_kept, 1u);
  expect_near_target(r, o.target_vertices);
}

// A larger part no net covers: the topology retries are bounded, then the
// round failing on the fewest parts is completed with their input triangles.
TEST(HardInputs, TopologyRetriesAreBoundedThenPartsKeepTheirTriangles) {
  const FlatPart f = sphere_and_flat_part(shapes::icosphere(2), 0.3);
  for (int retries : {0, 2}) {
    RemeshOptions o;
    o.target_vertices = 600;
    o.max_topology_retries = retries;
    o.final_count_tolerance = 0;  // one run: its rounds are what is counted
    const RemeshResult r = remesh_with_field(f.pm, f.u, o);
    EXPECT_EQ(r.attempts, retries + 1);
    expect_valid(f.pm, r);
    expect_components_kept(f.pm, r);
    EXPECT_EQ(r.input_components_kept, 1u);
  }
}

// The feature tries are bounded: with a part no net covers every round
// fails, and after `feature_retries` failed rounds the chains are dropped.
TEST(HardInputs, FeatureTriesAreBounded) {
  shapes::Shape s = shapes::box(8, 2.0);
  const Index n = Index(s.positions.size());
  append(s, shapes::icosphere(2), Vec3(4, 0, 0), 0.3);
  const PreparedMesh pm = prepare_mesh(s.poly());
  VertexData<double> u(pm.mesh.num_vertices());
  for (Index v = 0; v < pm.mesh.num_vertices(); ++v) {
    const Vec3 p = pm.mesh.position(v);
    u[v] = pm.mesh_to_input[v] < n ? p.x() + 0.3 * p.y() + 0.1 * p.z() : 0.0;
  }
  for (int tries : {1, 3}) {
    RemeshOptions o;
    o.target_vertices = 600;
    o.feature_retries = tries;
    o.max_topology_retries = 3;
    o.final_count_tolerance = 0;
    const RemeshResult r = remesh_with_field(pm, u, o);
    ASSERT_GT(r.feature_chains, 0u);
    EXPECT_EQ(r.features_dropped, tries <= o.max_topology_retries);
    expect_valid(pm, r);
    expect_components_kept(pm, r);
  }
  RemeshOptions o;
  o.target_vertices = 600;
  o.feature_retries = 5;
  o.max_topology_retries = 3;
  EXPECT_FALSE(remesh_with_field(pm, u, o).features_dropped);
}

// An output with no face on a component is no remesh of it, although an empty
// mesh has the Euler characteristic of a torus and no boundary loop.
TEST(HardInputs, EmptyOutputNeverKeepsTheTopology) {
  const PreparedMesh pm = prepare_mesh(shapes::torus(24, 8).poly());
  const std::vector<long> want_chi = {0};
  EXPECT_FALSE(remesh_detail::keeps_topology(pm.mesh, want_chi, PolyMesh{}, {}));
}

// A constant field has nothing to trace: a clear error, not an empty output.
TEST(HardInputs, ConstantFieldIsRefused) {
  const PreparedMesh pm = prepare_mesh(shapes::torus(24, 8).poly());
  const VertexData<double> u(pm.mesh.num_vertices(), 0.5);
  EXPECT_THROW(remesh_with_field(pm, u, RemeshOptions{}), OptionError);
}

// A hundred holes of about one output spacing in a slightly uneven sphere
// (issue 12: the cost per vertex must not depend on the boundary loops).
// At a hole's stagnation point a separatrix of a saddle on the rim slid
// along an edge the flow crosses, and the lines on their way to the rim
// crossed it without a node: the first three rounds failed (non-manifold
// rims, chi off by 1 to 4) and the fourth was kept. Now the first round is
// valid and every hole stays a hole.
TEST(HardInputs, HundredHolesOfAboutOneSpacingInOneOrTwoRounds) {
  const PreparedMesh pm =
      prepare_mesh(shapes::with_holes(shapes::perturbed(shapes::icosphere(6), 0.1, 7), 100, 0.006).poly());
  ASSERT_EQ(pm.mesh.boundary_loops().size(), 100u);
  const RemeshResult r = remesh(pm, cli_default_constraints(pm, 5000), RemeshOptions{});
  expect_valid(pm, r);
  expect_components_kept(pm, r);
  EXPECT_LE(r.attempts, 2);
  EXPECT_EQ(r.boundary_refinements, 0u) << "no round failed at a rim";
  expect_near_target(r, 5000);
  EXPECT_EQ(find_face_defects(pm.mesh, r.mesh).inverted.size(), 0u);
}

// A crease that meets a hole ends at a feature corner on the rim. That node
// was made after the rims' edges (with the chain's own nodes), so it hung
// inside the face beside the rim, joined by its chain only: the face stayed
// folded whatever the repair did, and the round was traced again finer
// around it (cut joint: 3 such refinements in 4 rounds). A cube of 40 x 40
// squares a side with 20 holes of about a third of the spacing, some on its
// edges: one fold refinement before, none now, and every output vertex on
// an input rim lies on an output rim.
TEST(HardInputs, CreasesEndingOnHolesLeaveNoFoldedFace) {
  // The unit cube, side by side (x, y, z; low then high), each an n x n grid
  // of squares cut into two triangles; vertices numbered as first used.
  const int n = 40;
  shapes::Shape cube;
  std::map<std::array<int, 3>, Index> id;
  auto vertex = [&](int axis, int side, int a, int b) {
    std::array<int, 3> k{};
    k[std::size_t(axis)] = side * n;
    k[std::size_t((axis + 1) % 3)] = a;
    k[std::size_t((axis + 2) % 3)] = b;
    auto [it, added] = id.emplace(k, Index(cube.positions.size()));
    if (added) cube.positions.push_back(Vec3(k[0], k[1], k[2]) / double(n));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::array<Index, 4> q{vertex(axis, side, i, j), vertex(axis, side, i + 1, j),
                                 vertex(axis, side, i + 1, j + 1), vertex(axis, side, i, j + 1)};
          if (side == 0) std::reverse(q.begin(), q.end());
          cube.triangles.push_back({q[0], q[1], q[2]});
          cube.triangles.push_back({q[0], q[2], q[3]});
        }
  const PreparedMesh pm = prepare_mesh(shapes::with_holes(cube, 20, 0.01).poly());
  ASSERT_EQ(pm.mesh.boundary_loops().size(), 19u);  // two holes run into one
  RemeshOptions o;
  o.target_vertices = 2000;
  const RemeshResult r = remesh(pm, cli_default_constraints(pm, 2000), o);
  expect_valid(pm, r);
  EXPECT_FALSE(r.features_dropped);
  EXPECT_EQ(r.fold_refinements, 0u);
  EXPECT_EQ(find_face_defects(pm.mesh, r.mesh).inverted.size(), 0u);
  // Output edges used by one face only: the output's rims.
  std::map<std::pair<Index, Index>, int> uses;
  for (Index f = 0; f < r.mesh.num_faces(); ++f) {
    const Index* face = r.mesh.face(f);
    const std::size_t n = r.mesh.face_size(f);
    for (std::size_t k = 0; k < n; ++k) {
      const Index a = face[k], b = face[(k + 1) % n];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<char> on_output_rim(r.mesh.num_vertices(), 0);
  for (const auto& [e, n] : uses)
    if (n == 1) on_output_rim[e.first] = on_output_rim[e.second] = 1;
  std::size_t off_rim = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    const SurfacePoint& sp = r.vertex_points[v];
    const bool on_input_rim = sp.kind == SurfacePoint::Kind::Vertex ? pm.mesh.is_boundary_vertex(sp.element)
                              : sp.kind == SurfacePoint::Kind::Edge ? pm.mesh.twin(sp.element) == kInvalid
                                                                     : false;
    if (on_input_rim && !on_output_rim[v]) ++off_rim;
  }
  EXPECT_EQ(off_rim, 0u) << "output vertices on an input rim but inside the output";
}
