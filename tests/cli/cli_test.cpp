// End-to-end tests of the hquad program: exit codes, JSON reports, error
// lines and output files, on generated meshes and (when present) the shared
// real meshes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "shared_data.h"
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hquad;

namespace {

using test::CmdResult;
using test::slurp;

class Cli : public ::testing::Test {
 protected:
  CmdResult run(const std::string& args) const { return test::run_hquad(args, dir_.path()); }
  fs::path write(const std::string& name, const std::string& content) const { return dir_.write(name, content); }
  fs::path write_mesh_file(const std::string& name, const PolyMesh& m) const {
    const fs::path p = dir_ / name;
    write_mesh(p.string(), m);
    return p;
  }
  std::size_t files_in_dir() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir_.path()))
      if (e.path().filename() != "stdout.txt" && e.path().filename() != "stderr.txt") ++n;
    return n;
  }
  test::ScratchDir dir_{"cli"};
};

// Error lines on stderr (progress lines start with "hquad: " too, but only
// errors say "error:").
std::size_t lines(const std::string& s) {
  std::size_t n = 0, pos = 0;
  while ((pos = s.find("error:", pos)) != std::string::npos) {
    ++n;
    ++pos;
  }
  return n;
}

}  // namespace

TEST_F(Cli, HelpAndUsage) {
  CmdResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
  EXPECT_NE(r.out.find("field"), std::string::npos);
  EXPECT_EQ(run("").code, 1);
  EXPECT_EQ(run("info").code, 1);
  EXPECT_EQ(run("info x.obj --no-such-option").code, 1);
  EXPECT_EQ(run("frobnicate").code, 1);
  EXPECT_EQ(run("--version").code, 0);
}

TEST_F(Cli, InfoJson) {
  const fs::path in = write_mesh_file("torus.obj", shapes::torus(24, 12).poly());
  CmdResult r = run("info " + in.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"vertices", "faces", "components", "boundary_loops", "euler_characteristic", "genus", "repairs"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"welded", "degenerate_faces", "unreferenced", "flipped", "split_vertices"})
    EXPECT_TRUE(j["repairs"].contains(k)) << k;
  EXPECT_EQ(j["vertices"], 288);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["euler_characteristic"], 0);
  EXPECT_EQ(j["components"], 1);
  // Text mode works too, and progress goes to stderr only.
  r = run("info " + in.string());
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("genus:                1"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoReportsRepairs) {
  auto s = shapes::icosphere(1);
  PolyMesh p;  // triangle soup: every vertex triplicated
  for (const Triangle& t : s.triangles) {
    const Index b = Index(p.positions.size());
    for (Index v : t) p.positions.push_back(s.positions[v]);
    p.add_face({b, b + 1, b + 2});
  }
  const fs::path in = write_mesh_file("soup.ply", p);
  CmdResult r = run("info " + in.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["repairs"]["welded"], 3 * s.triangles.size() - s.positions.size());
  EXPECT_EQ(j["vertices"], s.positions.size());
  EXPECT_EQ(j["euler_characteristic"], 2);
  r = run("info " + in.string());
  EXPECT_NE(r.err.find("vertices welded"), std::string::npos) << r.err;
}

TEST_F(Cli, BadInputFilesExitTwoWithOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.obj", ""},
      {"truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"},
      {"nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
      {"garbage.ply", std::string("\x01\x02\x03garbage\xff", 11)},
      {"nonmanifold.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n"},
      {"unknown.xyz", "v 0 0 0\n"},
  };
  for (const auto& [name, content] : cases) {
    const fs::path in = write(name, content);
    // A non-manifold edge is cut into sheets by default; --strict refuses it.
    const CmdResult r = run("info " + in.string() + (name == "nonmanifold.obj" ? " --strict" : ""));
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << name << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << name;
  }
  const CmdResult missing = run("info " + (dir_ / "does_not_exist.obj").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does_not_exist.obj"), std::string::npos);
}

TEST_F(Cli, FieldWritesPlyAndJson) {
  const auto s = shapes::uv_sphere(16, 24);
  const fs::path in = write_mesh_file("sphere.obj", s.poly());
  const fs::path c = write("c.json", R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": )" +
                                          std::to_string(s.positions.size() - 1) + R"(, "value": "max"}]})");
  const fs::path out = dir_ / "field.ply";
  const CmdResult r = run("field " + in.string() + " -c " + c.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"minima", "maxima", "saddles", "morse_ok", "solve_seconds", "vertices", "genus"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["minima"], 1);
  EXPECT_EQ(j["maxima"], 1);
  EXPECT_EQ(j["saddles"], 0);
  EXPECT_EQ(j["morse_ok"], true);
  std::vector<double> u;
  const PolyMesh back = read_mesh(out.string(), &u, "u");
  ASSERT_EQ(u.size(), s.positions.size());
  EXPECT_EQ(back.num_faces(), s.triangles.size());
  EXPECT_EQ(u.front(), 0.0);
  EXPECT_EQ(u.back(), 1.0);
  // Mean-value weights through the same command.
  const CmdResult mv = run("field " + in.string() + " -c " + c.string() + " --weights mean-value --json");
  ASSERT_EQ(mv.code, 0) << mv.err;
  EXPECT_EQ(json::parse(mv.out)["morse_ok"], true);
}

TEST_F(Cli, FieldWithoutConstraintsIsAutomaticOrDiameter) {
  const fs::path in = write_mesh_file("cyl.off", shapes::cylinder(12, 30, 1.0, 8.0).poly());
  CmdResult r = run("field " + in.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["morse_ok"], true);
  EXPECT_EQ(j["constraint_method"], "auto");
  EXPECT_TRUE(j["auto_constraints"].contains("maxima"));
  r = run("field " + in.string() + " --diameter --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["constraint_method"], "diameter");
  EXPECT_EQ(j["constrained_vertices"], 2);
}

TEST_F(Cli, ConstraintsCommandWritesAnEditableFile) {
  const fs::path in = write_mesh_file("torus.obj", shapes::torus(40, 16).poly());
  const fs::path c = dir_ / "auto.json";
  CmdResult r = run("constraints " + in.string() + " -o " + c.string() + " --auto-seed 5");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp(c));
  ASSERT_GE(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][0]["vertex"], 5);
  EXPECT_EQ(j["points"][0]["value"], "min");
  // The file works as input to remesh.
  r = run("remesh " + in.string() + " " + (dir_ / "out.obj").string() + " -c " + c.string() +
          " --target-vertices 300 -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run("constraints " + in.string() + " -o " + c.string() + " --auto-seed 100000").code, 3);
  EXPECT_EQ(run("constraints " + in.string() + " -o " + c.string() + " --auto-seed abc").code, 3);
}

TEST_F(Cli, BadConstraintsExitThreeAndWriteNothing) {
  const fs::path in = write_mesh_file("ico.obj", shapes::icosphere(2).poly());
  const fs::path out = dir_ / "never.ply";
  const std::vector<std::string> bad = {
      R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})",
      R"({"points": [{"vertex": 0, "value": "min"}]})",
      R"({"points": [{"vertex": 0, "value": 0.5}, {"vertex": 7, "value": 0.5}]})",
      R"({"points": [{"vertex": 0, "value": "bottom"}]})",
      R"({"points": )",
  };
  for (const std::string& text : bad) {
    const fs::path c = write("c.json", text);
    const std::size_t before = files_in_dir();
    const CmdResult r = run("field " + in.string() + " -c " + c.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 3) << text << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << text;
    EXPECT_EQ(files_in_dir(), before) << text;
    EXPECT_NE(r.err.find("error"), std::string::npos);
  }
  const CmdResult weights = run("field " + in.string() + " --weights tangent -o " + out.string());
  EXPECT_EQ(weights.code, 3);
  const CmdResult missing_c = run("field " + in.string() + " -c " + (dir_ / "nope.json").string());
  EXPECT_EQ(missing_c.code, 3);
  const CmdResult weld = run("info " + in.string() + " --weld -1");
  EXPECT_EQ(weld.code, 3);
}

TEST_F(Cli, UnwritableOutputExitsThree) {
  const fs::path in = write_mesh_file("ico.obj", shapes::icosphere(1).poly());
  const CmdResult r = run("field " + in.string() + " -o " + (dir_ / "no" / "such" / "dir" / "f.ply").string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
}

TEST(CliShared, InfoOnEverySharedMesh) {
  const fs::path dir = hquad::testing_util::shared_data("meshes");
  HQUAD_REQUIRE_SHARED_DATA(dir);
  // genus summed over components and boundary loops, from the meshes' README.
  const std::map<std::string, std::pair<int, int>> expected = {
      {"hand", {0, 0}},     {"octopus", {0, 0}},  {"knot", {1, 0}},        {"fertility", {4, 0}},
      {"botijo", {5, 0}},   {"camelhead", {0, 1}}, {"eight_hole", {2, 1}}, {"fandisk", {0, 0}},
      {"rocker-arm", {1, 0}}, {"joint", {2, 0}}};
  const test::ScratchDir tmp("cli_shared");
  int seen = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".obj") continue;
    ++seen;
    const std::string name = e.path().stem().string();
    const CmdResult r = test::run_hquad("info " + e.path().string() + " --json", tmp.path());
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["euler_characteristic"].get<long>(),
              [&] {
                long chi = 0;
                for (const auto& c : j["per_component"]) chi += c["euler_characteristic"].get<long>();
                return chi;
              }())
        << name;
    auto it = expected.find(name);
    if (it != expected.end()) {
      EXPECT_EQ(j["genus"], it->second.first) << name;
      EXPECT_EQ(j["boundary_loops"], it->second.second) << name;
    }
    if (name == "octopus") {
      EXPECT_EQ(j["components"], 4);
    }
    if (name == "plane_holes") {
      EXPECT_EQ(j["boundary_loops"], 27);
    }
  }
  EXPECT_GE(seen, 1);
}

TEST_F(Cli, RemeshReusesAFieldAndWritesSeveralOutputs) {
  const fs::path in = write_mesh_file("torus.obj", shapes::torus(60, 24).poly());
  const fs::path f = dir_ / "field.ply";
  ASSERT_EQ(run("field " + in.string() + " -o " + f.string() + " -q").code, 0);
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "a.obj").string() + " --field " + f.string() +
                    " --target-vertices 400 --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["constraint_method"], "field file");
  // A field of another mesh is refused.
  const fs::path other = write_mesh_file("other.obj", shapes::torus(30, 12).poly());
  r = run("remesh " + other.string() + " " + (dir_ / "b.obj").string() + " --field " + f.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("does not belong to this mesh"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "b.obj"));
  // Several spacings from one field solve, {} standing for each value.
  r = run("remesh " + in.string() + " " + (dir_ / "m_{}.obj").string() + " --target-vertices 300,600 --report " +
          (dir_ / "m.json").string() + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "m_300.obj"));
  EXPECT_TRUE(fs::exists(dir_ / "m_600.obj"));
  EXPECT_EQ(json::parse(slurp(dir_ / "m.json"))["runs"].size(), 2u);
  EXPECT_EQ(run("remesh " + in.string() + " " + (dir_ / "n.obj").string() + " --spacing 0.1,0.2").code, 3);
  EXPECT_EQ(run("remesh " + in.string() + " " + (dir_ / "n.obj").string() + " --spacing 0.1,-2").code, 3);
}

TEST_F(Cli, FeaturesConformingAndTriangulate) {
  const fs::path in = write_mesh_file("box.obj", shapes::box(12, 1.0, 0.05, 3).poly());
  // Features on by default, reported; --no-features turns them off.
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "a.obj").string() + " --target-vertices 500 --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["features"]["chains"], 12);
  EXPECT_EQ(j["features"]["corners"], 8);
  EXPECT_EQ(j["features"]["dropped"], false);
  EXPECT_GT(j["features"]["output_feature_vertices"].get<int>(), 8);
  EXPECT_EQ(j["options"]["feature_angle"], 40.0);
  EXPECT_EQ(j["t_junctions"], 0);
  r = run("remesh " + in.string() + " " + (dir_ / "b.obj").string() + " --target-vertices 500 --no-features --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["features"]["chains"], 0);
  // A threshold above the cube's 90 degrees finds none.
  r = run("remesh " + in.string() + " " + (dir_ / "c.obj").string() +
          " --target-vertices 500 --feature-angle 95 --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["features"]["chains"], 0);
  EXPECT_EQ(run("remesh " + in.string() + " " + (dir_ / "d.obj").string() + " --feature-angle 200").code, 3);
  EXPECT_FALSE(fs::exists(dir_ / "d.obj"));
  // --conforming: only triangles and quads, reported.
  r = run("remesh " + in.string() + " " + (dir_ / "e.obj").string() + " --target-vertices 500 --conforming --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  for (const auto& [size, count] : j["faces_by_size"].items()) EXPECT_TRUE(size == "3" || size == "4") << size;
  EXPECT_EQ(j["straight_vertices"], 0);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_TRUE(j["manifold"].get<bool>());
  EXPECT_GT(j["conforming"]["quad_fraction"].get<double>(), 0.75);  // the wiring; quality is in docs/PERFORMANCE.md
  const PolyMesh e = read_mesh((dir_ / "e.obj").string());
  for (std::size_t f = 0; f < e.num_faces(); ++f) ASSERT_LE(e.face_size(f), 4u);
  // --triangulate: all triangles, same topology.
  r = run("remesh " + in.string() + " " + (dir_ / "t.obj").string() +
          " --target-vertices 500 --conforming --triangulate --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["faces_by_size"].size(), 1u);
  EXPECT_TRUE(j["faces_by_size"].contains("3"));
  EXPECT_EQ(j["euler_characteristic"], 2);
  const PolyMesh t = read_mesh((dir_ / "t.obj").string());
  for (std::size_t f = 0; f < t.num_faces(); ++f) ASSERT_EQ(t.face_size(f), 3u);
}

// --quads-method pair: every face a quad (on a box with creases, so the
// strips meet chains), the pairing in the report; an unknown method is a
// usage error before any work.
TEST_F(Cli, QuadsMethodPair) {
  const fs::path in = write_mesh_file("bumpy.obj", shapes::box(16, 1.0, 0.06, 7).poly());
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "p.obj").string() +
                    " --target-vertices 1500 --quads-only --quads-method pair --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["options"]["quads_method"], "pair");
  EXPECT_EQ(j["faces_by_size"].size(), 1u);
  EXPECT_TRUE(j["faces_by_size"].contains("4"));
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_GT(j["quads_only"]["pairing"]["strips"].get<int>(), 0);
  EXPECT_NEAR(j["vertices"].get<double>(), 1500.0, 150.0);
  const PolyMesh p = read_mesh((dir_ / "p.obj").string());
  for (std::size_t f = 0; f < p.num_faces(); ++f) ASSERT_EQ(p.face_size(f), 4u);
  r = run("remesh " + in.string() + " " + (dir_ / "x.obj").string() + " --quads-only --quads-method blossom");
  EXPECT_EQ(r.code, 1) << r.err;  // a usage error (docs/ERRORS.md)
  EXPECT_NE(r.err.find("--quads-method"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.obj"));
  // Without --quads-only the method would be ignored: refused instead.
  r = run("remesh " + in.string() + " " + (dir_ / "x.obj").string() + " --quads-method pair");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err, "hquad: error: --quads-method pair applies to --quads-only output: add --quads-only\n");
  EXPECT_FALSE(fs::exists(dir_ / "x.obj"));
}

TEST_F(Cli, QuadsOnlyAndTheStructureReport) {
  const fs::path in = write_mesh_file("bumpy.obj", shapes::box(16, 1.0, 0.06, 7).poly());
  // Every face a quad; the report's structure keys; the split's object.
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "q.obj").string() + " --target-vertices 1500 --quads-only --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["faces_by_size"].size(), 1u);
  EXPECT_TRUE(j["faces_by_size"].contains("4"));
  EXPECT_EQ(j["options"]["quads_only"], true);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_GT(j["quads_only"]["faces_split"].get<int>(), 0);
  std::size_t histogram_total = 0, off_four = 0;
  for (const auto& [valence, count] : j["valence_histogram"].items()) {
    histogram_total += count.get<std::size_t>();
    if (valence != "4") off_four += count.get<std::size_t>();
  }
  EXPECT_EQ(histogram_total, j["interior_vertices"].get<std::size_t>());  // closed: every vertex is interior
  EXPECT_EQ(j["interior_vertices"], j["vertices"]);
  EXPECT_EQ(off_four, j["irregular_vertices"].get<std::size_t>());
  EXPECT_NE(r.err.find("output: " + std::to_string(j["vertices"].get<int>()) + " vertices"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(100.0% quads), " + std::to_string(j["irregular_vertices"].get<int>()) + " irregular"),
            std::string::npos)
      << r.err;
  const PolyMesh q = read_mesh((dir_ / "q.obj").string());
  for (std::size_t f = 0; f < q.num_faces(); ++f) ASSERT_EQ(q.face_size(f), 4u);
  // hquad info on the output reads the same structure back.
  r = run("info " + (dir_ / "q.obj").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = json::parse(r.out);
  EXPECT_EQ(info["input_structure"]["irregular_vertices"], j["irregular_vertices"]);
  EXPECT_EQ(info["input_structure"]["valence_histogram"], j["valence_histogram"]);
  // Contradictory with --triangulate: refused before any work, no file.
  r = run("remesh " + in.string() + " " + (dir_ / "t.obj").string() + " --quads-only --triangulate");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("--quads-only and --triangulate"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "t.obj"));
  // With --conforming it is allowed.
  r = run("remesh " + in.string() + " " + (dir_ / "c.obj").string() +
          " --target-vertices 1500 --quads-only --conforming --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["faces_by_size"].size(), 1u);
}

// The report's irregular vertices and valence histogram are the evaluator's
// (qmeval, built from ../shared/tools/qmeval; $QMEVAL or /tmp/qmeval/qmeval),
// on shared meshes, default and quads-only.
TEST_F(Cli, StructureReportMatchesTheEvaluator) {
  const char* env = std::getenv("QMEVAL");
  const fs::path qmeval = env && *env ? fs::path(env) : fs::path("/tmp/qmeval/qmeval");
  if (!fs::exists(qmeval)) GTEST_SKIP() << "no qmeval at " << qmeval << " (bash ../shared/tools/qmeval/build.sh /tmp/qmeval)";
  for (const char* name : {"hand", "eight_hole", "fandisk"}) {
    const fs::path in = hquad::testing_util::shared_data(std::string("meshes/") + name + ".obj");
    HQUAD_REQUIRE_SHARED_DATA(in);
    for (const char* flags : {"", " --quads-only"}) {
      SCOPED_TRACE(std::string(name) + flags);
      const fs::path out = dir_ / (std::string(name) + ".obj");
      CmdResult r = run("remesh " + in.string() + " " + out.string() + " --target-vertices 2000 --json -q" + flags);
      ASSERT_EQ(r.code, 0) << r.err;
      const json j = json::parse(r.out);
      const CmdResult q =
          test::run_program(qmeval.string(), in.string() + " " + out.string() + " --json --samples 1000", dir_.path());
      ASSERT_EQ(q.code, 0) << q.err;
      const json e = json::parse(q.out)["output"];
      EXPECT_EQ(j["irregular_vertices"], e["irregular_vertices"]);
      EXPECT_EQ(j["interior_vertices"], e["interior_vertices"]);
      EXPECT_EQ(j["valence_histogram"], e["valence_histogram_interior"]);
    }
  }
}

TEST_F(Cli, KeepTJunctionsAndTheNewReportKeys) {
  // A closed shape with stopped lines (a noisy cube): by default some are
  // joined (reported), --keep-t-junctions keeps them all, and the report has
  // the chain pass's keys.
  const fs::path in = write_mesh_file("bumpy.obj", shapes::box(16, 1.0, 0.06, 7).poly());
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "a.obj").string() + " --target-vertices 1500 --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("joined_t_junctions"));
  EXPECT_EQ(j["options"]["keep_t_junctions"], false);
  for (const char* key : {"snapped_vertices", "slid_chain_nodes", "faces_removed", "quads_gained"})
    EXPECT_TRUE(j["features"].contains(key)) << key;
  const long joined = j["joined_t_junctions"].get<long>();
  const long straight = j["straight_vertices"].get<long>();
  EXPECT_GT(joined, 0);
  r = run("remesh " + in.string() + " " + (dir_ / "b.obj").string() +
          " --target-vertices 1500 --keep-t-junctions --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["joined_t_junctions"], 0);
  EXPECT_EQ(j["options"]["keep_t_junctions"], true);
  EXPECT_EQ(j["euler_characteristic"], 2);
  // Each joined strip turns two straight vertices (or one, at the boundary) into corners.
  EXPECT_GT(j["straight_vertices"].get<long>(), straight);
}

// README: a usage error prints one line. Every one of them is
// "hquad: error: MESSAGE (run 'hquad --help' for usage)" and exits 1,
// whether CLI11 or hquad's own list parsing found it.
TEST_F(Cli, UsageErrorsPrintOneLine) {
  const fs::path in = write_mesh_file("ico.obj", shapes::icosphere(1).poly());
  const std::string out = (dir_ / "o.obj").string();
  const std::string suffix = " (run 'hquad --help' for usage)\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", ""},
      {"info", ""},
      {"frobnicate", ""},
      {"info " + in.string() + " --no-such-option", ""},
      {"--threads 5000 info " + in.string(), ""},
      {"remesh " + in.string() + " " + out + " --alpha abc", ""},
      {"remesh " + in.string() + " " + out + " --spacing abc", "hquad: error: --spacing: 'abc' is not a number"},
      {"remesh " + in.string() + " " + out + " --spacing 0.1,,0.2", "hquad: error: --spacing: '' is not a number"},
      {"remesh " + in.string() + " " + out + " --target-vertices 5k",
       "hquad: error: --target-vertices: '5k' is not a number"},
  };
  for (const auto& [args, line] : cases) {
    const CmdResult r = run(args);
    EXPECT_EQ(r.code, 1) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("hquad: error: ", 0), 0u) << args << ": " << r.err;
    ASSERT_GE(r.err.size(), suffix.size());
    EXPECT_EQ(r.err.substr(r.err.size() - suffix.size()), suffix) << args << ": " << r.err;
    if (!line.empty()) {
      EXPECT_EQ(r.err, line + suffix) << args;
    }
    EXPECT_FALSE(fs::exists(out));
  }
}

// README: progress lines go to stderr, one per stage, and -q silences them;
// --json of info and field silences them too (stdout is the JSON).
TEST_F(Cli, QuietSilencesProgress) {
  const fs::path in = write_mesh_file("torus.obj", shapes::torus(40, 16).poly());
  CmdResult r = run("remesh " + in.string() + " " + (dir_ / "a.obj").string() + " --target-vertices 300");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines_in(r.err);
  std::vector<std::string> stages;
  for (std::string line; std::getline(lines_in, line);) {
    ASSERT_EQ(line.rfind("hquad: ", 0), 0u) << line;
    EXPECT_EQ(line.find("error:"), std::string::npos) << line;
    std::istringstream words(line.substr(7));
    std::string stage;
    words >> stage;
    stages.push_back(stage);
  }
  for (const char* stage : {"read", "prepare", "automatic", "constraints", "field", "tracing", "write"})
    EXPECT_NE(std::find(stages.begin(), stages.end(), stage), stages.end()) << stage << " in\n" << r.err;
  r = run("remesh " + in.string() + " " + (dir_ / "b.obj").string() + " --target-vertices 300 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(slurp(dir_ / "a.obj"), slurp(dir_ / "b.obj"));
  r = run("remesh " + in.string() + " " + (dir_ / "c.obj").string() + " --target-vertices 300 --quiet --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const std::string& cmd : {"info " + in.string() + " -q", "info " + in.string() + " --json",
                                 "field " + in.string() + " --json", "field " + in.string() + " -q",
                                 "constraints " + in.string() + " -o " + (dir_ / "c.json").string() + " -q"}) {
    r = run(cmd);
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.err;
    EXPECT_EQ(r.err, "") << cmd;
  }
  r = run("info " + in.string());
  EXPECT_NE(r.err.find("hquad: read"), std::string::npos) << r.err;
}
