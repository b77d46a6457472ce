// `--sizing`, `--sizing-scale` and `hquad field --sizing-out` end to end:
// the round trip of the written field, and every bad sizing file with its
// whole error line and exit code 3 (no output left behind).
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
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

namespace {

using test::CmdResult;
using test::slurp;

class SizingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = shapes::torus(48, 20).poly();
    write_mesh((dir_ / "torus.obj").string(), mesh_);
  }
  // In the scratch folder, so that file names in messages are short.
  CmdResult run(const std::string& args) const {
    test::RunOptions in_dir;
    in_dir.cwd = dir_.path();
    return test::run_hquad(args, dir_.path(), in_dir);
  }
  void write(const std::string& name, const std::string& content) const { dir_.write(name, content); }
  // One number per torus vertex, `bad` (text) at 0-based value `at`.
  std::string values(std::size_t count, std::size_t at = std::size_t(-1), const std::string& bad = "") const {
    std::string s;
    for (std::size_t k = 0; k < count; ++k) s += (k == at ? bad : std::string("0.3")) + "\n";
    return s;
  }
  // The remesh fails with exit 3, this one error line and no output file.
  void expect_refused(const std::string& sizing_args, const std::string& message) const {
    const CmdResult r = run("remesh torus.obj out.obj -q " + sizing_args);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_EQ(r.err, "hquad: error: " + message + "\n");
    EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
  }
  test::ScratchDir dir_{"sizing_cli"};
  PolyMesh mesh_;
};

}  // namespace

// The field written by `field --sizing-out` is the h the pipeline starts
// from: fed back with the same target it gives the same output to the byte,
// and `--spacing H` written out and fed back as given is `--spacing H`.
TEST_F(SizingCli, SizingOutRoundTripIsTheSameOutput) {
  ASSERT_EQ(run("field torus.obj --sizing-out s.ply -q").code, 0);
  ASSERT_EQ(run("remesh torus.obj plain.obj --target-vertices 800 -q").code, 0);
  ASSERT_EQ(run("remesh torus.obj sized.obj --sizing s.ply --target-vertices 800 -q").code, 0);
  EXPECT_EQ(slurp(dir_ / "plain.obj"), slurp(dir_ / "sized.obj"));

  ASSERT_EQ(run("field torus.obj --spacing 0.25 --sizing-out s2.ply -q").code, 0);
  std::vector<double> h;
  const PolyMesh back = read_mesh((dir_ / "s2.ply").string(), &h, "h");
  EXPECT_EQ(back.positions, mesh_.positions);
  ASSERT_EQ(h.size(), mesh_.num_vertices());
  for (double x : h) ASSERT_EQ(x, 0.25);
  ASSERT_EQ(run("remesh torus.obj plain2.obj --spacing 0.25 -q").code, 0);
  ASSERT_EQ(run("remesh torus.obj sized2.obj --sizing s2.ply -q").code, 0);
  EXPECT_EQ(slurp(dir_ / "plain2.obj"), slurp(dir_ / "sized2.obj"));
}

// A text field as given, and the same field halved by --sizing-scale: about
// four times the vertices; the report names the file and the scale.
TEST_F(SizingCli, TextFieldAndScale) {
  write("h.txt", "# one length per vertex\n" + values(mesh_.num_vertices()));
  ASSERT_EQ(run("remesh torus.obj a.obj --sizing h.txt --report a.json -q").code, 0);
  ASSERT_EQ(run("remesh torus.obj b.obj --sizing h.txt --sizing-scale 0.5 --report b.json -q").code, 0);
  const auto a = nlohmann::json::parse(slurp(dir_ / "a.json")),
             b = nlohmann::json::parse(slurp(dir_ / "b.json"));
  EXPECT_EQ(a["options"]["sizing"], "h.txt");
  EXPECT_EQ(b["options"]["sizing_scale"], 0.5);
  EXPECT_TRUE(a["options"]["target_vertices"].is_null());
  EXPECT_DOUBLE_EQ(a["spacing"].get<double>(), 0.3);
  const double ratio = b["vertices"].get<double>() / a["vertices"].get<double>();
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

TEST_F(SizingCli, BadSizingFilesExitThreeNamingTheLine) {
  const std::size_t n = mesh_.num_vertices();
  write("short.txt", values(n - 1));
  expect_refused("--sizing short.txt", "--sizing: short.txt:" + std::to_string(n - 1) + ": " +
                                           std::to_string(n - 1) + " values, but the mesh has " +
                                           std::to_string(n) +
                                           " vertices (one value per input vertex, in input order)");
  write("long.txt", values(n + 1));
  expect_refused("--sizing long.txt", "--sizing: long.txt: more values than the mesh has vertices (" +
                                          std::to_string(n) + ", line " + std::to_string(n + 1) +
                                          " is value " + std::to_string(n + 1) + ")");
  write("zero.txt", values(n, 6, "0"));
  expect_refused("--sizing zero.txt",
                 "--sizing: zero.txt:7: h = 0 is not positive (a target edge length must be > 0)");
  write("negative.txt", values(n, 0, "-0.5"));
  expect_refused("--sizing negative.txt",
                 "--sizing: negative.txt:1: h = -0.5 is not positive (a target edge length must be > 0)");
  write("nan.txt", values(n, 9, "nan"));
  expect_refused("--sizing nan.txt", "--sizing: nan.txt:10: h = nan is not a finite number");
  write("inf.txt", values(n, 9, "1e999"));
  expect_refused("--sizing inf.txt", "--sizing: inf.txt:10: h = inf is not a finite number");
  write("word.txt", values(n, 2, "0.3 0.4"));
  expect_refused("--sizing word.txt", "--sizing: word.txt:3: '0.3 0.4' is not one number");
  expect_refused("--sizing missing.txt", "--sizing: cannot open 'missing.txt': No such file or directory");
  // A PLY of another mesh, and one without the property.
  ASSERT_EQ(run("field torus.obj --sizing-out s.ply -q").code, 0);
  write_mesh((dir_ / "other.obj").string(), shapes::torus(48, 21).poly());
  ASSERT_EQ(run("field other.obj --sizing-out other.ply -q").code, 0);
  expect_refused("--sizing other.ply",
                 "--sizing: other.ply is not a sizing field of this mesh: " + std::to_string(48 * 21) +
                     " vertices, the input has " + std::to_string(n) +
                     " (write one with 'hquad field IN --sizing-out FILE' and edit its property h)");
  PolyMesh moved = mesh_;
  moved.positions[5].x() += 0.01;
  WriteOptions wo;
  std::vector<double> h(n, 0.3);
  wo.vertex_scalar = &h;
  wo.scalar_name = "h";
  wo.binary = false;
  write_mesh((dir_ / "moved.ply").string(), moved, wo);
  expect_refused("--sizing moved.ply",
                 "--sizing: moved.ply is not a sizing field of this mesh: vertex 5 is "
                 "elsewhere (write one with 'hquad field IN --sizing-out FILE' and edit its "
                 "property h)");
  h[11] = -1;
  write_mesh((dir_ / "negative.ply").string(), mesh_, wo);
  // ASCII PLY: a header of 11 lines, then vertex 11 on line 23.
  expect_refused(
      "--sizing negative.ply",
      "--sizing: negative.ply:23: vertex 11: h = -1 is not positive (a target edge length must be > 0)");
  write_mesh((dir_ / "plain.ply").string(), mesh_);
  expect_refused("--sizing plain.ply", "--sizing: plain.ply:4: the vertex element has no property 'h'");
  // With a spacing, and a bad scale.
  expect_refused(
      "--sizing s.ply --spacing 0.2",
      "--sizing gives the spacing; it cannot be combined with --spacing (scale it with --sizing-scale)");
  expect_refused("--sizing s.ply --sizing-scale 0", "--sizing-scale must be a finite number > 0");
}

// --max-deviation: the report gives both directions and the rounds; a bound
// the budget cannot meet fails with exit 3, the deviation reached in its one
// error line, and no output file.
TEST_F(SizingCli, MaxDeviationReportAndBudget) {
  ASSERT_EQ(
      run("remesh torus.obj ok.obj --target-vertices 300 --max-deviation 0.01 --report ok.json -q").code, 0);
  const auto j = nlohmann::json::parse(slurp(dir_ / "ok.json"));
  EXPECT_LE(j["max_deviation"]["input_to_output"].get<double>(), 0.01);
  EXPECT_LE(j["max_deviation"]["output_to_input"].get<double>(), 0.01);
  EXPECT_GE(j["max_deviation"]["rounds"].get<int>(), 1);
  EXPECT_EQ(j["options"]["max_deviation"], 0.01);

  const CmdResult r =
      run("remesh torus.obj out.obj --target-vertices 300 --max-deviation 0.0002 --max-vertices 400 -q");
  EXPECT_EQ(r.code, 3) << r.err;
  const std::string head = "hquad: error: the deviation bound 0.02% of the diagonal was not met: after ";
  EXPECT_EQ(r.err.substr(0, head.size()), head) << r.err;
  EXPECT_NE(
      r.err.find("more vertices than the budget of 400 (raise --max-vertices or loosen --max-deviation)\n"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
}
