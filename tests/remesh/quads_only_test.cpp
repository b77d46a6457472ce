// --quads-only (RemeshOptions::quads_only): every face a quad, the topology
// and the surface kept, the target count met with the final vertices, no
// more irregular vertices than the default output at the same target, and
// feature chains still edges. On procedural shapes and the shared meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "hquad/api/remesh_runs.h"
#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/postprocess/surface_deviation.h"
#include "hquad/postprocess/valence_stats.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"
#include "shapes.h"
#include "shared_data.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

void expect_all_quads(const PolyMesh& mesh) {
  std::size_t other = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) other += mesh.face_size(f) != 4;
  EXPECT_EQ(other, 0u) << "faces that are not quads, of " << mesh.num_faces();
}

// The quads-only output at `target`: valid, on the surface, all quads, on
// target (what holds on every shape and shared mesh).
RemeshResult expect_quads_only_output(const PreparedMesh& pm, const VertexConstraints& c, std::size_t target) {
  RemeshOptions o;
  o.target_vertices = target;
  o.quads_only = true;
  RemeshResult q = remesh(pm, c, o);
  expect_valid(pm, q);
  expect_all_quads(q.mesh);
  EXPECT_NEAR(double(q.mesh.num_vertices()), double(target), 0.1 * double(target));
  EXPECT_GT(q.quads_split.faces_split, 0u);
  return q;
}

// Against the default output at the same target: no more irregular
// vertices, and (with `defects`) no inverted or degenerate face where the
// default has none.
void expect_no_worse_than_default(const PreparedMesh& pm, const VertexConstraints& c, std::size_t target,
                                  const RemeshResult& q, bool defects) {
  RemeshOptions o;
  o.target_vertices = target;
  const RemeshResult def = remesh(pm, c, o);
  EXPECT_LE(valence_stats(q.mesh).irregular_vertices, valence_stats(def.mesh).irregular_vertices)
      << "irregular vertices, quads-only vs default";
  if (!defects) return;
  const FaceDefects dd = find_face_defects(pm.mesh, def.mesh), dq = find_face_defects(pm.mesh, q.mesh);
  if (dd.inverted.empty()) {
    EXPECT_EQ(dq.inverted.size(), 0u) << "inverted faces";
  }
  if (dd.degenerate.empty()) {
    EXPECT_EQ(dq.degenerate.size(), 0u) << "degenerate faces";
  }
}

// Distance from p to the nearest output edge (model coordinates).
double distance_to_edges(const PolyMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    for (Index i = 0; i < n; ++i) {
      const Vec3 &a = mesh.positions[mesh.face(f)[i]], &b = mesh.positions[mesh.face(f)[(i + 1) % n]];
      const double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-300), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  }
  return best;
}

}  // namespace

TEST(QuadsOnly, EveryFaceAQuadOnClosedAndOpenShapes) {
  for (const auto& [name, shape] : {std::make_pair("torus", shapes::torus(60, 24)),
                                    std::make_pair("genus 2", shapes::slab_with_holes(2, 6)),
                                    std::make_pair("open cylinder", shapes::cylinder(48, 24))}) {
    SCOPED_TRACE(name);
    const PreparedMesh pm = prepare_mesh(shape.poly());
    const VertexConstraints c = cli_default_constraints(pm, 1500);
    expect_no_worse_than_default(pm, c, 1500, expect_quads_only_output(pm, c, 1500), false);
  }
}

TEST(QuadsOnly, FeatureChainsStayEdges) {
  // A bumpy box: its 12 sharp edges are chains; every point along them lies
  // on an output edge, with and without the split.
  const PreparedMesh pm = prepare_mesh(shapes::box(16, 1.0, 0.04, 3).poly());
  const VertexConstraints c = cli_default_constraints(pm, 1500);
  const RemeshResult q = expect_quads_only_output(pm, c, 1500);
  expect_no_worse_than_default(pm, c, 1500, q, false);
  EXPECT_GT(q.quads_split.curve_vertices, 0u);
  std::size_t off = 0, samples = 0;
  const double tol = 1e-6;
  for (int axis = 0; axis < 3; ++axis)
    for (int corner = 0; corner < 4; ++corner)
      for (int k = 1; k < 20; ++k) {
        Vec3 p;
        p[axis] = k / 20.0;
        p[(axis + 1) % 3] = corner & 1;
        p[(axis + 2) % 3] = (corner >> 1) & 1;
        ++samples;
        off += distance_to_edges(q.mesh, p) > tol;
      }
  EXPECT_EQ(off, 0u) << "points of the box's sharp edges on no output edge, of " << samples;
}

TEST(QuadsOnly, GivenSpacingIsTheOutputs) {
  // With --spacing the output's edges are about h long: the net is traced at
  // 2 h and split, so the count is about that of the default at h.
  const PreparedMesh pm = prepare_mesh(shapes::torus(60, 24).poly());
  const VertexConstraints c = cli_default_constraints(pm, 1500);
  RemeshOptions o;
  o.spacing = 0.15;
  const RemeshResult def = remesh(pm, c, o);
  o.quads_only = true;
  const RemeshResult q = remesh(pm, c, o);
  expect_valid(pm, q);
  expect_all_quads(q.mesh);
  EXPECT_NEAR(double(q.mesh.num_vertices()), double(def.mesh.num_vertices()), 0.15 * double(def.mesh.num_vertices()));
}

TEST(QuadsOnly, TriangulateIsRefusedAsContradictory) {
  const PreparedMesh pm = prepare_mesh(shapes::torus(40, 16).poly());
  RemeshOptions o;
  o.target_vertices = 500;
  o.quads_only = true;
  o.triangulate = true;
  EXPECT_THROW(remesh(pm, cli_default_constraints(pm, 500), o), OptionError);
  // Before any work, where the runs are planned.
  api::RemeshRequest request;
  request.options = o;
  request.values = {{500, "500"}};
  request.output = "out.obj";
  EXPECT_THROW(api::plan_runs(request), OptionError);
  // With --conforming it is allowed: the conforming mesh is split.
  o.triangulate = false;
  o.conforming = true;
  const RemeshResult r = remesh(pm, cli_default_constraints(pm, 500), o);
  expect_valid(pm, r);
  expect_all_quads(r.mesh);
}

namespace {
class QuadsOnlyShared : public ::testing::TestWithParam<std::string> {};
}  // namespace

// What `hquad remesh IN OUT --quads-only` does at 5000 vertices on every
// shared mesh: every face a quad, closed where the input is, manifold, chi
// per component, every vertex on the surface, within 10% of the target,
// fewer irregular vertices than the default output at the same target.
TEST_P(QuadsOnlyShared, AllQuadsValidOnTheSurfaceOnTargetAndNoMoreIrregular) {
  const fs::path path = shared_data("meshes/" + GetParam() + ".obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  SCOPED_TRACE(GetParam());
  const VertexConstraints c = cli_default_constraints(pm, 5000);
  expect_no_worse_than_default(pm, c, 5000, expect_quads_only_output(pm, c, 5000), false);
}

// Not met yet (docs/PERFORMANCE.md, "Structure and quads only"): at 5000
// vertices the split leaves inverted faces (quads of skinny triangles and of
// faces wrapped round thin parts) and degenerate ones (split sliver
// triangles of the conforming mesh) on most meshes where the default has
// none; so do the generated shapes above, which check the irregular count
// only. Enable when quads-only is no worse than the default there.
TEST_P(QuadsOnlyShared, DISABLED_NoMoreIrregularAndNoFoldsThanTheDefault) {
  const fs::path path = shared_data("meshes/" + GetParam() + ".obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  SCOPED_TRACE(GetParam());
  const VertexConstraints c = cli_default_constraints(pm, 5000);
  RemeshOptions o;
  o.target_vertices = 5000;
  o.quads_only = true;
  expect_no_worse_than_default(pm, c, 5000, remesh(pm, c, o), true);
}

// Centres placed where no quad turns against the input triangle nearest to
// it (SplitIntoQuadsOptions::avoid_turned_quads): on plane_holes, the mesh
// with the most inverted quads-only faces, fewer of them than with centres
// judged by their shape alone.
TEST(QuadsOnly, CentresAvoidQuadsTurnedAgainstTheSurface) {
  const fs::path path = shared_data("meshes/plane_holes.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  const VertexConstraints c = cli_default_constraints(pm, 5000);
  RemeshOptions o;
  o.target_vertices = 5000;
  o.quads_only = true;
  const RemeshResult with = remesh(pm, c, o);
  o.quads_split.avoid_turned_quads = false;
  const RemeshResult without = remesh(pm, c, o);
  const std::size_t inverted_with = find_face_defects(pm.mesh, with.mesh).inverted.size();
  const std::size_t inverted_without = find_face_defects(pm.mesh, without.mesh).inverted.size();
  EXPECT_LT(inverted_with, inverted_without);
  EXPECT_GT(inverted_without, 0u);
}

// --quads-method pair on generated shapes: every face a quad, the topology
// and the surface kept, on target, with its pairing's stats.
TEST(QuadsOnly, PairingTrianglesGivesQuadsOnClosedAndOpenShapes) {
  for (const auto& [name, shape] : {std::make_pair("torus", shapes::torus(60, 24)),
                                    std::make_pair("genus 2", shapes::slab_with_holes(2, 6)),
                                    std::make_pair("open cylinder", shapes::cylinder(48, 24))}) {
    SCOPED_TRACE(name);
    const PreparedMesh pm = prepare_mesh(shape.poly());
    RemeshOptions o;
    o.target_vertices = 1500;
    o.quads_only = true;
    o.quads_method = RemeshOptions::QuadsMethod::PairTriangles;
    const RemeshResult q = remesh(pm, cli_default_constraints(pm, 1500), o);
    expect_valid(pm, q);
    expect_all_quads(q.mesh);
    EXPECT_NEAR(double(q.mesh.num_vertices()), 1500.0, 150.0);
    EXPECT_EQ(q.quads_pairing.unpaired, 0u);
  }
}

namespace {
class QuadsOnlyPairShared : public ::testing::TestWithParam<std::string> {};
}  // namespace

// --quads-method pair at 5000 vertices on the three shared meshes where the
// split of every face folds most (docs/PERFORMANCE.md): every face a quad,
// valid, on the surface, within 10% of the target, no degenerate face, and
// fewer inverted faces and a smaller Hausdorff distance than the split's.
TEST_P(QuadsOnlyPairShared, FewerFoldsAndCloserToTheSurfaceThanTheSplit) {
  const fs::path path = shared_data("meshes/" + GetParam() + ".obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
  SCOPED_TRACE(GetParam());
  const VertexConstraints c = cli_default_constraints(pm, 5000);
  RemeshOptions o;
  o.target_vertices = 5000;
  o.quads_only = true;
  const RemeshResult split = remesh(pm, c, o);
  o.quads_method = RemeshOptions::QuadsMethod::PairTriangles;
  const RemeshResult pair = remesh(pm, c, o);
  expect_valid(pm, pair);
  expect_all_quads(pair.mesh);
  EXPECT_NEAR(double(pair.mesh.num_vertices()), 5000.0, 500.0);
  const FaceDefects ds = find_face_defects(pm.mesh, split.mesh), dp = find_face_defects(pm.mesh, pair.mesh);
  EXPECT_EQ(dp.degenerate.size(), 0u);
  EXPECT_LT(dp.inverted.size(), ds.inverted.size());
  SurfaceDeviationOptions so;
  so.samples = 50000;
  const SurfaceDeviation es = measure_surface_deviation(pm.mesh, split.mesh, so),
                         ep = measure_surface_deviation(pm.mesh, pair.mesh, so);
  EXPECT_LT(std::max(ep.input_to_output, ep.output_to_input), std::max(es.input_to_output, es.output_to_input));
}

INSTANTIATE_TEST_SUITE_P(Meshes, QuadsOnlyPairShared, ::testing::Values("nefertiti", "octopus", "plane_holes"),
                         [](const auto& param_info) { return param_info.param; });

INSTANTIATE_TEST_SUITE_P(Meshes, QuadsOnlyShared,
                         ::testing::Values("botijo", "camelhead", "eight_hole", "fandisk", "fertility", "hand", "joint",
                                           "knot", "nefertiti", "octopus", "plane_holes", "rocker-arm"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });
