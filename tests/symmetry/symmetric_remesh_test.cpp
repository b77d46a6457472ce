// Mirror-symmetric remeshing (issue 17): the cut, the mirror distance, and
// whole symmetric runs on generated symmetric shapes of genus 0, 1 and 2.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../remesh/remesh_checks.h"
#include "hquad/hquad.h"
#include "hquad/io/write_mesh.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/symmetry/cut_by_plane.h"
#include "hquad/symmetry/mirror_and_weld.h"
#include "hquad/symmetry/mirror_distance.h"
#include "cli_runner.h"
#include "shapes.h"
#include "shared_data.h"
#include "symmetry_checks.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

struct SymRun {
  api::LoadedMesh mesh;
  api::RemeshRunsResult result;
  std::vector<std::string> notes;
};

SymRun symmetric_run(const shapes::Shape& s, const SymmetryOptions& sym, std::size_t target = 3000,
                  bool conforming = false, bool triangulate = false, bool features = true) {
  SymRun run{api::load_mesh(s.xyz(), s.face_lists(), "shape"), {}, {}};
  api::RemeshRequest request;
  request.options.target_vertices = target;
  request.options.conforming = conforming;
  request.options.triangulate = triangulate;
  request.options.features = features;
  request.symmetry = sym;
  api::Progress progress;
  progress.note = [&](const std::string& note) { run.notes.push_back(note); };
  run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request), progress);
  return run;
}

// The quality bars of the default output (shared_meshes_test): topology
// (closed manifold, oriented as the input, each component's Euler
// characteristic), the count within 10% of the target, no inverted or
// degenerate face.
void expect_default_quality(const SymRun& run, std::size_t target) {
  const PreparedMesh& pm = run.mesh.prepared;
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_valid_mesh(pm, r.mesh);
  EXPECT_TRUE(r.check.manifold());
  EXPECT_EQ(r.check.closed(), pm.mesh.boundary_loops().empty());
  EXPECT_NEAR(double(r.mesh.num_vertices()), double(target), 0.1 * double(target));
  const FaceDefects d = find_face_defects(pm.mesh, r.mesh);
  EXPECT_EQ(d.degenerate.size(), 0u) << "degenerate faces";
  EXPECT_EQ(d.inverted.size(), 0u) << "inverted faces";
}

SymmetryOptions axes(const std::string& a) {
  SymmetryOptions o;
  o.axes = a;
  return o;
}

}  // namespace

TEST(CutByPlane, KeepsThePositiveSideWithTheCutAsBoundaryExactlyOnThePlane) {
  const shapes::Shape s = shapes::uv_sphere(17, 23);  // odd counts: no vertex on x = 0.1
  const SymmetryPlane plane = axis_plane(0, 0.1);
  const CutMesh c = cut_by_plane(s.poly(), {}, plane, 0);
  ASSERT_GT(c.mesh.num_faces(), 0u);
  EXPECT_GT(c.new_vertices, 0u);
  std::size_t on_plane = 0;
  for (std::size_t v = 0; v < c.mesh.num_vertices(); ++v) {
    EXPECT_GE(c.mesh.positions[v].x(), 0.1);
    if (c.on_planes[v] & 1u) {
      ++on_plane;
      EXPECT_EQ(c.mesh.positions[v].x(), 0.1) << "on the plane exactly";
    }
    if (c.source[v] == kInvalid) {
      EXPECT_TRUE(c.on_planes[v] & 1u);
    }
  }
  EXPECT_GT(on_plane, 10u);
  const PreparedMesh half = prepare_mesh(c.mesh);
  EXPECT_EQ(half.mesh.boundary_loops().size(), 1u);
  ASSERT_EQ(half.mesh.components().size(), 1u);
  EXPECT_EQ(half.mesh.components()[0].euler_characteristic, 1) << "half a sphere is a disk";
}

TEST(CutByPlane, APlaneMissingTheMeshIsAnOptionError) {
  const shapes::Shape s = shapes::uv_sphere(8, 12);
  EXPECT_THROW(cut_by_plane(s.poly(), {}, axis_plane(2, 1.5), 0), OptionError);
  EXPECT_THROW(cut_by_plane(s.poly(), {}, axis_plane(2, -1.0), 0), OptionError) << "touching is missing";
}

TEST(MirrorAndWeld, WeldsTheSeamByIndexAndReversesTheCopy) {
  // Half a square [0,1]^2 cut at x = 0: the seam is the left column.
  const shapes::Shape g = shapes::grid(4, 3);
  PolyMesh half = g.poly();
  std::vector<std::uint8_t> flags(half.num_vertices(), 0);
  for (std::size_t v = 0; v < flags.size(); ++v) flags[v] = half.positions[v].x() == 0 ? 1 : 0;
  const MirroredMesh m = mirror_and_weld(half, flags, {}, axis_plane(0, 0.0), 0);
  EXPECT_EQ(m.seam_vertices, 4u);
  EXPECT_EQ(m.mesh.num_vertices(), 2 * half.num_vertices() - 4);
  EXPECT_EQ(m.mesh.num_faces(), 2 * half.num_faces());
  const MeshCheck c = check_mesh(m.mesh);
  EXPECT_TRUE(c.manifold());
  EXPECT_EQ(c.boundary_loops, 1u);
  EXPECT_EQ(c.euler_characteristic(), 1);
  expect_exact_mirror(m.mesh, axis_plane(0, 0.0));
}

TEST(MirrorAndWeld, FacesInThePlaneAreLeftOutAndAnInnerSeamEdgeIsRefused) {
  // A square (0,0) (1,0) (1,1) (0,1) split along 0-2, with an ear triangle
  // 0-3-4 whose corners all lie on the seam x = 0.
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0.5, 0.1)};
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  m.add_face({0, 3, 4});
  const std::vector<std::uint8_t> flags = {1, 0, 0, 1, 1};
  const MirroredMesh w = mirror_and_weld(m, flags, {}, axis_plane(0, 0.0), 0);
  EXPECT_EQ(w.faces_in_plane, 1u);
  EXPECT_EQ(w.mesh.num_faces(), 4u);
  EXPECT_EQ(w.mesh.num_vertices(), 6u) << "vertex 4 was used by the ear alone";
  EXPECT_TRUE(check_mesh(w.mesh).manifold());
  // The diagonal 0-2 between two seam vertices is inside: four faces would share it.
  const std::vector<std::uint8_t> diagonal = {1, 0, 1, 0, 0};
  PolyMesh square;
  square.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 0)};
  square.add_face({0, 1, 2});
  square.add_face({0, 2, 3});
  EXPECT_THROW(mirror_and_weld(square, diagonal, {}, axis_plane(0, 0.0), 0), InternalError);
}

TEST(MirrorDistance, ZeroForASymmetricSurfaceAndTheOffsetForAShiftedPlane) {
  const shapes::Shape s = shapes::uv_sphere(16, 24);
  const TriMesh m = s.mesh();
  EXPECT_LT(mirror_distance(m, axis_plane(0, 0.0)).max_distance, 1e-12);
  // About x = 0.1 the image of the point (-1, 0, 0) is (1.2, 0, 0).
  EXPECT_NEAR(mirror_distance(m, axis_plane(0, 0.1)).max_distance, 0.2, 0.01);
}

TEST(SymmetricRemesh, SphereAboutXIsExactlySymmetricAndValid) {
  const SymRun run = symmetric_run(shapes::uv_sphere(30, 48), axes("x"));
  const PolyMesh& out = run.result.runs.at(0).result.mesh;
  ASSERT_EQ(run.result.symmetry.planes.size(), 1u);
  expect_exact_mirror(out, run.result.symmetry.planes[0].plane);
  expect_default_quality(run, 3000);
  EXPECT_EQ(run.result.runs[0].result.check.euler_characteristic(), 2);
  EXPECT_TRUE(run.result.symmetry.input_symmetric);
  for (const std::string& n : run.notes) EXPECT_EQ(n.find("not symmetric"), std::string::npos) << n;
}

TEST(SymmetricRemesh, TorusAboutXAndYIsSymmetricInBothPlanes) {
  const SymRun run = symmetric_run(shapes::torus(64, 24), axes("x,y"));
  const RemeshResult& r = run.result.runs.at(0).result;
  ASSERT_EQ(run.result.symmetry.planes.size(), 2u);
  for (const api::SymmetryPlaneReport& p : run.result.symmetry.planes) expect_exact_mirror(r.mesh, p.plane);
  expect_default_quality(run, 3000);
  EXPECT_EQ(r.check.euler_characteristic(), 0);
}

TEST(SymmetricRemesh, TorusCutAlongItsEquatorConformingAndTriangulated) {
  for (int mode = 0; mode < 2; ++mode) {
    SCOPED_TRACE(mode == 0 ? "conforming" : "triangulate");
    const SymRun run = symmetric_run(shapes::torus(64, 24), axes("z"), 3000, mode == 0, mode == 1);
    const RemeshResult& r = run.result.runs.at(0).result;
    expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
    expect_default_quality(run, 3000);
    EXPECT_EQ(r.check.euler_characteristic(), 0);
    for (std::size_t k = 5; k < r.check.faces_by_size.size(); ++k)
      EXPECT_EQ(r.check.faces_by_size[k], 0u) << "a " << k << "-gon";
    if (mode == 1) {
      for (std::size_t k = 4; k < r.check.faces_by_size.size(); ++k) EXPECT_EQ(r.check.faces_by_size[k], 0u);
    }
  }
}

// Genus 2 with sharp features (a slab with two square holes): the plane
// x = 2.5 runs between the holes, so both handles lie on one side each.
TEST(SymmetricRemesh, GenusTwoSlabWithFeaturesAboutX) {
  const SymRun run = symmetric_run(shapes::slab_with_holes(2, 8), axes("x"));
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  EXPECT_EQ(run.result.symmetry.planes[0].plane.offset, 2.5);
  expect_default_quality(run, 3000);
  EXPECT_EQ(r.check.euler_characteristic(), -2);
  EXPECT_GT(r.feature_chains, 0u);
}

// y = 1.5 cuts through both holes: each handle crosses the plane and keeps
// its topology. With features too (below).
TEST(SymmetricRemesh, GenusTwoSlabCutThroughBothHandles) {
  const SymRun run = symmetric_run(shapes::slab_with_holes(2, 8), axes("y"), 3000, false, false, false);
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  expect_default_quality(run, 3000);
  EXPECT_EQ(r.check.euler_characteristic(), -2);
}

// With features the cut crosses sharp edges of the slab (chains ending on
// the part's boundary, so corners there); the net of the part put a second
// node inside at such a corner's very place, whose mirror image coincided
// with the corner (6 faces without an unambiguous mirror face and one
// inverted, before mend_seam_corners).
TEST(SymmetricRemesh, GenusTwoSlabWithFeaturesCutThroughBothHandles) {
  const SymRun run = symmetric_run(shapes::slab_with_holes(2, 8), axes("y"));
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  expect_default_quality(run, 3000);
  EXPECT_EQ(r.check.euler_characteristic(), -2);
}

TEST(SymmetricRemesh, AnAsymmetricInputIsWarnedAboutAndTheOutputIsSymmetric) {
  shapes::Shape s = shapes::uv_sphere(30, 48);
  for (Vec3& p : s.positions)
    if (p.x() > 0.3) p.x() += 0.2 * (p.x() - 0.3);  // one side bulges
  const SymRun run = symmetric_run(s, axes("x"));
  EXPECT_FALSE(run.result.symmetry.input_symmetric);
  EXPECT_GT(run.result.symmetry.planes.at(0).input_distance.max_distance, 0.03);
  bool warned = false;
  for (const std::string& n : run.notes) warned = warned || n.find("is not symmetric about x") != std::string::npos;
  EXPECT_TRUE(warned);
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes[0].plane);
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  EXPECT_EQ(r.check.euler_characteristic(), 2);
}

TEST(SymmetricRemesh, AnyPlaneGivenAsNormalAndOffset) {
  // The torus is symmetric about every plane through its axis: here the one
  // with normal (1, 1, 0).
  SymmetryOptions o;
  parse_symmetry_plane("1,1,0,0", o);
  const SymRun run = symmetric_run(shapes::torus(64, 24), o);
  const RemeshResult& r = run.result.runs.at(0).result;
  EXPECT_LT(run.result.symmetry.planes.at(0).input_distance.max_distance, 0.02);
  expect_exact_mirror(r.mesh, run.result.symmetry.planes[0].plane);
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  EXPECT_EQ(r.check.euler_characteristic(), 0);
}

TEST(SymmetricRemesh, BadSymmetryOptionsAreOptionErrors) {
  SymmetryOptions o;
  EXPECT_THROW(parse_symmetry_plane("1,0,0", o), OptionError);
  EXPECT_THROW(parse_symmetry_plane("0,0,0,1", o), OptionError);
  EXPECT_THROW(parse_symmetry_plane("1,0,0,x", o), OptionError);
  EXPECT_THROW(check_symmetry_options(axes("w")), OptionError);
  EXPECT_THROW(check_symmetry_options(axes("x,x")), OptionError);
  SymmetryOptions plane_too = axes("x");
  parse_symmetry_plane("0,1,0,0", o);
  plane_too.has_plane = true;
  EXPECT_THROW(check_symmetry_options(plane_too), OptionError);
}

// The CLI: a plane that misses the mesh is exit 3 and writes nothing; the
// report holds the symmetry object.
TEST(SymmetricRemeshCli, MissingPlaneIsExit3AndTheReportHasTheMirrorDistance) {
  const test::ScratchDir dir("symmetry");
  const fs::path in = dir / "sphere.obj", out = dir / "out.obj", report = dir / "r.json";
  write_mesh(in.string(), shapes::uv_sphere(20, 32).poly());
  auto run = [&](const std::string& args) {
    return test::run_hquad("remesh " + in.string() + " " + out.string() + " -q " + args, dir.path());
  };
  const test::CmdResult missing = run("--symmetry-plane 0,0,1,2");
  EXPECT_EQ(missing.code, 3);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(missing.err.find("misses the mesh"), std::string::npos) << missing.err;
  EXPECT_EQ(run("--symmetry q").code, 3);
  EXPECT_EQ(run("--symmetry x --target-vertices 1500 --report " + report.string()).code, 0);
  ASSERT_TRUE(fs::exists(out));
  const api::Json j = api::Json::parse(test::slurp(report));
  EXPECT_EQ(j["symmetry"]["planes"][0]["axis"], "x");
  EXPECT_LT(j["symmetry"]["max_mirror_distance"].get<double>(), 1e-9);
  EXPECT_TRUE(j["symmetry"]["input_symmetric"].get<bool>());
  EXPECT_TRUE(j["closed"].get<bool>());
  // Byte-identical for any thread count, and batch passes the option on.
  const std::string first = test::slurp(out);
  const test::CmdResult one_thread = test::run_hquad("--threads 1 remesh " + in.string() + " " +
                                                         (dir / "t1.obj").string() + " -q --symmetry x --target-vertices 1500",
                                                     dir.path());
  ASSERT_EQ(one_thread.code, 0) << one_thread.err;
  EXPECT_EQ(test::slurp(dir / "t1.obj"), first);
  const test::CmdResult batch = test::run_hquad(
      "batch " + in.string() + " --out " + (dir / "batch").string() + " -q --symmetry x --target-vertices 1500", dir.path());
  ASSERT_EQ(batch.code, 0) << batch.err;
  EXPECT_EQ(test::slurp(dir / "batch" / "sphere.obj"), first);
}

// The shared meshes nearest to symmetric (the report's mirror distance:
// none within 0.1% of the diagonal; camelhead about x 1.3%, eight_hole about
// x 1.1%, plane_holes about y 0.9%): warned about, exactly symmetric output
// with the default quality bars, the input's boundary loops and Euler
// characteristic (each plane crosses their boundaries symmetrically enough).
struct SharedCase {
  const char* mesh;
  const char* axes;
  bool features;
};

class SharedSymmetric : public ::testing::TestWithParam<SharedCase> {};

void expect_shared_symmetric(const SharedCase& c) {
  const fs::path path = shared_data(std::string("meshes/") + c.mesh + ".obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  SymRun run{api::load_mesh(path.string()), {}, {}};
  api::RemeshRequest request;
  request.options.target_vertices = 3000;
  request.options.features = c.features;
  request.symmetry = axes(c.axes);
  api::Progress progress;
  progress.note = [&](const std::string& note) { run.notes.push_back(note); };
  run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request), progress);
  const api::SymmetryReport& s = run.result.symmetry;
  EXPECT_FALSE(s.input_symmetric);
  EXPECT_LT(s.planes.at(0).input_distance.max_distance, 0.02 * s.diagonal);
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, s.planes[0].plane);
  expect_default_quality(run, 3000);
  bool warned = false;
  for (const std::string& n : run.notes) warned = warned || n.find("is not symmetric about") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST_P(SharedSymmetric, NearlySymmetricMeshIsMadeExactlySymmetric) { expect_shared_symmetric(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Meshes, SharedSymmetric,
                         ::testing::Values(SharedCase{"camelhead", "x", true}, SharedCase{"eight_hole", "x", true},
                                           SharedCase{"plane_holes", "y", false}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.mesh) + "_" + param_info.param.axes +
                                  (param_info.param.features ? "" : "_no_features");
                         });

// Not met yet: plane_holes about y with features. Where the cut meets the
// outer boundary the part's output boundary cut across a corner of the
// part, leaving an inner vertex exactly on the plane (3 faces without an
// unambiguous mirror face): mend_seam_corners has made those exact (below).
// 3 faces stay inverted, all mirror images of faces that are fine on the
// kept side, far from the seam: the plate is thinner than the input's
// asymmetry (0.9% of the diagonal), so there the closest input triangle to
// a mirrored face is on the plate's other sheet.
TEST(SharedSymmetricKnownGap, DISABLED_PlaneHolesAboutYWithFeatures) {
  expect_shared_symmetric(SharedCase{"plane_holes", "y", true});
}

// What holds of it: exactly symmetric, the input's topology, no degenerate
// face, and no inverted face on the kept side (the part's own output).
TEST(SharedSymmetricKnownGap, PlaneHolesAboutYWithFeaturesIsExactOnTheKeptSide) {
  const fs::path path = shared_data("meshes/plane_holes.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  SymRun run{api::load_mesh(path.string()), {}, {}};
  api::RemeshRequest request;
  request.options.target_vertices = 3000;
  request.symmetry = axes("y");
  run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request));
  const RemeshResult& r = run.result.runs.at(0).result;
  const SymmetryPlane& plane = run.result.symmetry.planes.at(0).plane;
  expect_exact_mirror(r.mesh, plane);
  expect_valid_mesh(run.mesh.prepared, r.mesh);
  const FaceDefects d = find_face_defects(run.mesh.prepared.mesh, r.mesh);
  EXPECT_EQ(d.degenerate.size(), 0u);
  for (Index f : d.inverted) {
    Vec3 c = Vec3::Zero();
    for (Index i = 0; i < r.mesh.face_size(f); ++i) c += r.mesh.positions[r.mesh.face(f)[i]];
    c /= double(r.mesh.face_size(f));
    EXPECT_LT(plane.signed_distance(c), -0.05 * run.result.symmetry.diagonal)
        << "inverted face " << f << " on the kept side or at the seam";
  }
}

// The lines meet the seam at right angles: on a sphere cut by x = 0 (where
// the surface is perpendicular to the plane), the output edges leaving a
// seam vertex into either side run along the plane's normal.
TEST(SymmetricRemesh, LinesMeetTheSeamAtRightAngles) {
  const SymRun run = symmetric_run(shapes::uv_sphere(30, 48), axes("x"));
  const PolyMesh& m = run.result.runs.at(0).result.mesh;
  std::vector<double> cosines;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (Index i = 0; i < m.face_size(f); ++i) {
      const Index a = m.face(f)[i], b = m.face(f)[(i + 1) % m.face_size(f)];
      if ((m.positions[a].x() == 0) == (m.positions[b].x() == 0)) continue;  // not leaving the seam
      cosines.push_back(std::abs((m.positions[b] - m.positions[a]).normalized().x()));
    }
  ASSERT_GT(cosines.size(), 40u);
  std::sort(cosines.begin(), cosines.end());
  EXPECT_GT(cosines[cosines.size() / 2], 0.98) << "median |cos| of the edges off the seam to the normal";
  EXPECT_GT(cosines[cosines.size() / 10], 0.9) << "the tenth percentile";
}

// Diameter constraints are the part's own; a constraint file's, made for
// the whole input, are moved onto the part; an --auto-seed vertex index on
// the other side is carried over to its mirror image. A file with different
// values at mirror images is refused.
TEST(SymmetricRemesh, WholeInputConstraintsAreMovedOntoThePart) {
  const shapes::Shape torus = shapes::torus(64, 24);
  for (int mode = 0; mode < 3; ++mode) {
    SCOPED_TRACE(mode == 0 ? "diameter" : mode == 1 ? "file" : "auto seed");
    api::LoadedMesh l = api::load_mesh(torus.xyz(), torus.face_lists(), "torus");
    api::RemeshRequest request;
    request.options.target_vertices = 2000;
    request.symmetry = axes("x");
    if (mode == 0) request.constraints.diameter = true;
    if (mode == 1) {
      PointConstraint lo, hi;
      lo.position = Vec3(-2.7, 0, 0);  // on the other side: lands on its mirror image (2.7, 0, 0)
      lo.value.number = 0.0;
      hi.position = Vec3(0, 2.7, 0);   // on the plane
      hi.value.number = 1.0;
      request.constraints.spec.points = {lo, hi};
    }
    if (mode == 2) request.constraints.auto_seed = "960";  // ring 40 of 64: x < 0
    const api::RemeshRunsResult res = api::compute_runs(l, request, api::plan_memory_runs(request));
    const RemeshResult& r = res.runs.at(0).result;
    expect_exact_mirror(r.mesh, res.symmetry.planes.at(0).plane);
    EXPECT_TRUE(r.check.manifold() && r.check.closed());
    EXPECT_EQ(r.check.euler_characteristic(), 0);
    if (mode == 1) {
      EXPECT_EQ(res.constraints.vertex.vertices.size(), 2u);
      PointConstraint other;
      other.position = Vec3(2.7, 0, 0);  // the mirror image of the first, with another value
      other.value.number = 0.5;
      request.constraints.spec.points.push_back(other);
      EXPECT_THROW(api::compute_runs(l, request, api::plan_memory_runs(request)), ConstraintError);
    }
    if (mode == 2) {
      ASSERT_EQ(res.constraints.automatic.seeds.size(), 1u);
      EXPECT_GT(torus.positions.at(res.constraints.automatic.seeds[0]).x(), 0) << "the seed's mirror image";
    }
  }
}

// A normal against the axis keeps the other side; the report gives the plane
// as n . p = d with that normal.
TEST(SymmetricRemesh, ANegativeAxisNormalKeepsTheOtherSide) {
  SymmetryOptions o;
  parse_symmetry_plane("0,0,-2,-0.5", o);  // z = 0.25, the side z < 0.25 kept
  const SymmetryPlane p = symmetry_planes(o, Vec3::Zero(), Vec3::Ones()).at(0);
  EXPECT_EQ(p.axis, 2);
  EXPECT_EQ(p.offset, 0.25);
  EXPECT_GT(p.signed_distance(Vec3(0, 0, 0)), 0);
  EXPECT_EQ(p.project(Vec3(1, 2, 3)), Vec3(1, 2, 0.25));
  const shapes::Shape s = shapes::uv_sphere(16, 24);
  api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "sphere");
  api::RemeshRequest request;
  request.options.target_vertices = 800;
  request.symmetry = o;
  const api::RemeshRunsResult res = api::compute_runs(l, request, api::plan_memory_runs(request));
  const api::Json rep = api::remesh_report(l, request, res, 0);
  EXPECT_EQ(rep["symmetry"]["planes"][0]["plane"], api::Json({0.0, 0.0, -1.0, -0.25}));
  EXPECT_GT(res.symmetry.planes[0].input_distance.max_distance, 0.4) << "z = 0.25 is no plane of symmetry";
  expect_exact_mirror(res.runs.at(0).result.mesh, res.symmetry.planes[0].plane);
}

// A net far coarser than the input (octopus about y at 300 vertices, 400
// since its eyes get a spacing of their own) left an edge across the part
// between two seam vertices, refused (exit 4): the part is made again finer
// until none is left. The octopus is far from
// symmetric about y (19% of the diagonal), so its topology is not kept
// (warned about); the output is an exactly symmetric closed manifold.
TEST(SharedSymmetricCoarse, AnEdgeAcrossThePartBetweenSeamVerticesIsMadeFinerAway) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  SymRun run{api::load_mesh(path.string()), {}, {}};
  api::RemeshRequest request;
  request.options.target_vertices = 400;
  request.symmetry = axes("y");
  api::Progress progress;
  progress.note = [&](const std::string& note) { run.notes.push_back(note); };
  run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request), progress);
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  bool noted = false;
  for (const std::string& n : run.notes) noted = noted || n.find("time(s) finer") != std::string::npos;
  EXPECT_TRUE(noted) << "the finer remesh is noted";
}

// Below that, the plane grazes the octopus where every finer net kept an
// edge across the part between two seam vertices (200: exit 4 after four
// runs); the last one merges the two faces on it. At 250 the first run
// worked but made 3,700 vertices on the half (its nets refined past the
// target), and the run for a nearer count, at 5 vertices, was refused as a
// spacing larger than the model (exit 3): that run is dropped instead.
TEST(SharedSymmetricCoarse, OctopusAboutYAtTinyTargetsIsASymmetricManifold) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  for (std::size_t target : {200u, 250u}) {
    SCOPED_TRACE(target);
    SymRun run{api::load_mesh(path.string()), {}, {}};
    api::RemeshRequest request;
    request.options.target_vertices = target;
    request.symmetry = axes("y");
    ASSERT_NO_THROW(run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request)));
    const RemeshResult& r = run.result.runs.at(0).result;
    expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
    EXPECT_TRUE(r.check.manifold() && r.check.closed());
    EXPECT_EQ(r.check.repeated_vertex_faces, 0u);
  }
}

// The seam is a boundary of the part, not of the input: the part's rounds
// keep the whole-part refinement there. With the local refinement by
// boundary loops (RemeshOptions::refine_near_boundary_defects) on in the
// part, the octopus about y at the default target failed every round by a
// cut eye and ended in exit 4 (the seam not welded whole).
TEST(SharedSymmetricSeam, OctopusAboutYAtTheDefaultTargetIsWelded) {
  const fs::path path = shared_data("meshes/octopus.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  SymRun run{api::load_mesh(path.string()), {}, {}};
  api::RemeshRequest request;
  request.symmetry = axes("y");
  ASSERT_NO_THROW(run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request)));
  const RemeshResult& r = run.result.runs.at(0).result;
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  EXPECT_TRUE(r.check.manifold() && r.check.closed());
  EXPECT_EQ(r.boundary_refinements, 0u);
}

// --quads-only cannot mend a seam corner (it would make triangles), so an
// inner vertex of the part on the plane, whose mirror copy would coincide
// with it, makes the part finer and, failing that, the run an error: never
// an output with two vertices at one place (fandisk about z had 12 pairs).
TEST(SharedSymmetricQuadsOnly, NoTwoOutputVerticesCoincide) {
  const fs::path path = shared_data("meshes/fandisk.obj");
  HQUAD_REQUIRE_SHARED_DATA(path);
  SymRun run{api::load_mesh(path.string()), {}, {}};
  api::RemeshRequest request;
  request.options.target_vertices = 1500;
  request.options.quads_only = true;
  request.symmetry = axes("z");
  try {
    run.result = api::compute_runs(run.mesh, request, api::plan_memory_runs(request));
  } catch (const InternalError& e) {
    SUCCEED() << "refused: " << e.what();
    return;
  }
  const RemeshResult& r = run.result.runs.at(0).result;
  std::vector<Vec3> p = r.mesh.positions;
  std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_FALSE(p[i] == p[i - 1]) << "two vertices at one place";
  expect_exact_mirror(r.mesh, run.result.symmetry.planes.at(0).plane);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) EXPECT_EQ(r.mesh.face_size(Index(f)), 4u);
}
