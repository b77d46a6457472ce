// Integration tests on the shared real meshes (../shared/data; a loud skip
// when it is absent, a failure in CI: shared_data.h).
#include <gtest/gtest.h>

#include <filesystem>

#include "hquad/field/resolve_constraints.h"
#include "hquad/field/harmonic.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/errors.h"
#include <functional>
#include "hquad/io/read_mesh.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"
#include "shapes.h"
#include "shared_data.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

class SharedMesh : public ::testing::TestWithParam<std::string> {};

}  // namespace

// What `hquad remesh IN OUT --target-vertices N` does with its defaults:
// automatic constraints with the cluster radius 5 h of the spacing estimated
// from the area, cotan weights (with the mean-value fallback), features on.
TEST_P(SharedMesh, DefaultRemeshIsValidAndOnTheSurface) {
  const fs::path path = shared_data("meshes/" + GetParam() + ".obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  const TriMesh& m = pm.mesh;
  for (std::size_t target : {std::size_t(2000), std::size_t(5000)}) {
    RemeshOptions o;
    o.target_vertices = target;
    SCOPED_TRACE(GetParam() + " at " + std::to_string(target));
    const RemeshResult r = remesh(pm, cli_default_constraints(pm, target), o);
    expect_valid(pm, r);
    EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
    // docs/PERFORMANCE.md: no inverted and no degenerate face on any of the
    // 12 at 2000 and 5000 vertices (the octopus at 2000 kept 3 inverted
    // faces until its eyes got a spacing of their own).
    const FaceDefects d = find_face_defects(m, r.mesh);
    EXPECT_EQ(d.degenerate.size(), 0u) << "degenerate faces";
    EXPECT_EQ(d.inverted.size(), 0u) << "inverted faces";
  }
}

// A closed part a few spacings across (the octopus's eyes, 98 input
// vertices) was cut into some twenty large faces that wrap it, and 0.79 of
// such a part's area (0.65 at 2000 vertices) faced as the input does around
// the faces' corners. Now minor parts get a spacing of their own, and a net
// that still wraps one (the eyes are thinner than the lines' stop distance)
// is replaced by the part's minimal mesh (docs/PERFORMANCE.md, "Parts
// smaller than the net").
TEST(SharedSmallParts, PartsSmallerThanTheNetAreNotWrappedInAFewFaces) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  for (std::size_t target : {std::size_t(2000), std::size_t(5000)}) {
    RemeshOptions o;
    o.target_vertices = target;
    SCOPED_TRACE("octopus at " + std::to_string(target));
    const RemeshResult r = remesh(pm, cli_default_constraints(pm, target), o);
    expect_oriented_as_input(pm, r.mesh, kWrappedPartsFraction);
    EXPECT_GE(r.own_spacing_parts + r.minimal_parts, 3u) << "every small part spaced on its own";
    EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, SharedMesh,
                         ::testing::Values("botijo", "camelhead", "eight_hole", "fandisk", "fertility", "hand", "joint",
                                           "knot", "nefertiti", "octopus", "plane_holes", "rocker-arm"),
                         [](const auto& param_info) {
                           std::string s = param_info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

#include "hquad/trace/isoline_flow.h"

TEST(SharedGenusOne, TwoLoopsOnTheKnotGiveNoSingularVertex) {
  const fs::path path = shared_data("meshes/knot.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  const TriMesh& m = pm.mesh;
  // Two loops around the tube: with a diameter field (a minimum and a maximum
  // point, two saddles) the middle level set is two rings around the tube.
  const VertexData<double> d = solve_harmonic(m, diameter_constraints(m));
  ConstraintSpec spec;
  std::vector<char> used(m.num_halfedges(), 0);
  const double level = 0.5;
  for (Index h = 0; h < m.num_halfedges() && spec.loops.size() < 2; ++h) {
    if (used[m.canonical(h)] || !level_crosses(d[m.from(h)], d[m.to(h)], level)) continue;
    const FlowLine ring = trace_isoline(m, d, SurfacePoint::on_edge(m, h, 0.5), level);
    ASSERT_TRUE(ring.closed);
    for (const SurfacePoint& p : ring.points) used[p.element] = 1;
    CurveConstraint loop;
    for (std::size_t k = 0; k + 1 < ring.points.size(); k += std::max<std::size_t>(1, ring.points.size() / 10))
      loop.positions.push_back(ring.points[k].position(m) + m.origin());
    loop.value.number = double(spec.loops.size());
    spec.loops.push_back(loop);
  }
  ASSERT_EQ(spec.loops.size(), 2u) << "the middle level set should be two rings";
  const VertexConstraints c = resolve_constraints(spec, pm);
  RemeshOptions o;
  o.target_vertices = 3000;
  const RemeshResult r = remesh(pm, c, o);
  EXPECT_EQ(r.critical.minima + r.critical.maxima + r.critical.saddles, 0u);
  EXPECT_EQ(r.extraction.fans, 0u);
  EXPECT_EQ(r.check.faces_by_size.size() > 3 ? r.check.faces_by_size[3] : 0u, 0u) << "no triangles";
  EXPECT_EQ(r.check.euler_characteristic(), 0);
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  const std::vector<int> val = vertex_valences(r.mesh);
  int singular = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (!r.straight_vertices[v] && val[v] != 4) ++singular;
  EXPECT_EQ(singular, 0);
}

// Many boundary loops smaller than the spacing (issue 12): joint with 38
// holes cut as scripts/cut_holes.py does (radius 0.01 of the diagonal, about
// one output spacing). Lines ending on such a hole crossed each other there:
// the net was a manifold with chi -42 for -40 at the same hole in every
// round, the retries perturbed the whole net (10 rounds, then the feature
// chains were dropped); refined around the tangle (boundary_refinements) it
// took 6. The tangle was a saddle's separatrix on the rim sliding along an
// edge the flow crosses (GradientFlow.NoLineAlongAnEdgeTheFlowCrossesAtA-
// BoundaryVertex): no round fails at a rim now, and the chains are kept.
TEST(SharedBoundaryLoops, JointWith38HolesKeepsItsFeaturesInFewRounds) {
  const fs::path path = shared_data("meshes/joint.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PolyMesh in = read_mesh(path.string());
  shapes::Shape s;
  s.positions = in.positions;
  for (std::size_t f = 0; f < in.num_faces(); ++f) {
    ASSERT_EQ(in.face_size(f), 3u);
    s.triangles.push_back({in.face(f)[0], in.face(f)[1], in.face(f)[2]});
  }
  const PreparedMesh pm = prepare_mesh(shapes::with_holes(s, 38, 0.01).poly());
  ASSERT_EQ(pm.mesh.boundary_loops().size(), 38u);
  const RemeshResult r = remesh(pm, cli_default_constraints(pm, 5000), RemeshOptions{});
  expect_valid(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 5000.0, 500.0);
  EXPECT_EQ(r.boundary_refinements, 0u) << "no round failed at a rim";
  EXPECT_FALSE(r.features_dropped);
  EXPECT_LE(r.attempts, 4);
  EXPECT_EQ(find_face_defects(pm.mesh, r.mesh).inverted.size(), 0u);
}

// The awkward real meshes: each is repaired and remeshed, or refused cleanly.
TEST(SharedAwkward, RepairedAndRemeshedOrRefused) {
  const fs::path dir = shared_data("awkward");
  HQUAD_REQUIRE_SHARED_DATA(dir);
  // 47 non-manifold edges: cut into manifold sheets by default, refused in strict mode.
  {
    const PolyMesh beetle = read_mesh((dir / "beetle.obj").string());
    const PreparedMesh pm = prepare_mesh(beetle);
    EXPECT_EQ(pm.repairs.non_manifold_edges_split, 47u);
    PrepareOptions strict;
    strict.strict = true;
    EXPECT_THROW(prepare_mesh(beetle, strict), TopologyError);
  }
  struct Case {
    const char* name;
    std::function<void(const PreparedMesh&)> check;
  };
  const std::vector<Case> cases = {
      {"cow", [](const PreparedMesh& pm) { EXPECT_EQ(pm.repairs.split_vertices, 1u); }},
      {"stanford-bunny",
       [](const PreparedMesh& pm) {
         EXPECT_EQ(pm.repairs.unreferenced, 1113u);
         EXPECT_EQ(pm.mesh.boundary_loops().size(), 5u);
       }},
      {"ogre",
       [](const PreparedMesh& pm) {
         EXPECT_EQ(pm.mesh.num_components(), 44u);
         EXPECT_GT(pm.repairs.welded + pm.repairs.degenerate_faces, 0u);
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PreparedMesh pm = prepare_mesh(read_mesh((dir / (std::string(c.name) + ".obj")).string()));
    c.check(pm);
    // ogre's remesh (44 parts, the slowest of the suite under ASan) is
    // AwkwardMeshes.OgreOf44Components, with the CLI's defaults.
    if (std::string(c.name) == "ogre") continue;
    const RemeshResult r = remesh(pm, auto_constraints(pm.mesh).constraints);
    expect_valid(pm, r);
  }
}

// The octopus's tentacle tips are thinner than the default net: faces there
// stay folded over them whatever the repair does, until the spacing is made
// finer around them.
TEST(SharedOctopus, FacesFoldedOverThinPartsAreTracedAgainFiner) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  RemeshOptions o;
  double area = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) area += pm.mesh.face_area(f);
  AutoConstraintOptions ao;
  ao.cluster_radius = 5.0 * std::sqrt(1.08 * area / double(o.target_vertices));  // as the CLI does
  const VertexConstraints c = auto_constraints(pm.mesh, ao).constraints;
  RemeshOptions once = o;
  once.max_fold_refinements = 0;
  const RemeshResult plain = remesh(pm, c, once);
  EXPECT_EQ(plain.fold_refinements, 0u);
  EXPECT_FALSE(find_face_defects(pm.mesh, plain.mesh).inverted.empty()) << "the control should have folded faces";
  const RemeshResult r = remesh(pm, c, o);
  EXPECT_GT(r.fold_refinements, 0u);
  EXPECT_TRUE(find_face_defects(pm.mesh, r.mesh).inverted.empty());
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  EXPECT_NEAR(double(r.mesh.num_vertices()), double(o.target_vertices), 0.1 * double(o.target_vertices));
  // The same for the conforming output, whose cuts can fold pieces too: an
  // attempt is judged by its conforming result.
  RemeshOptions conf = o;
  conf.conforming = true;
  RemeshOptions conf_once = conf;
  conf_once.max_fold_refinements = 0;
  EXPECT_FALSE(find_face_defects(pm.mesh, remesh(pm, c, conf_once).mesh).inverted.empty());
  const RemeshResult rc = remesh(pm, c, conf);
  EXPECT_TRUE(find_face_defects(pm.mesh, rc.mesh).inverted.empty());
  for (std::size_t f = 0; f < rc.mesh.num_faces(); ++f) ASSERT_LE(rc.mesh.face_size(f), 4u);
}

// At 1000 vertices the octopus's body got a net with one output edge used by
// four faces in every round, whatever the spacing, and the run ended with
// "the net does not cut the surface into disks" (exit 4) after 11 rounds: a
// ring near a maximum kept two edges once a line piece crossing it was
// cleaned up (FlowGraph.ARingLeftWithTwoNodesByTheCleanUpIsDropped). When
// every round fails the rounds run once more with such rings dropped.
TEST(SharedOctopus, TheNetCutsTheBodyIntoDisksAtAThousandVertices) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  RemeshOptions o;
  o.target_vertices = 1000;
  const RemeshResult r = remesh(pm, cli_default_constraints(pm, 1000), o);
  expect_valid(pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 1000.0, 100.0);
}
