// What the CLI tells the user about a remesh that could not do what was
// asked: `features.dropped` in the report and its warning line on stderr.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "hquad/io/write_mesh.h"
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

using test::slurp;

TEST(CliWarnings, DroppedFeaturesAreWarnedAboutAndReported) {
  const test::ScratchDir dir("warn");
  // The thin genus-1 slab of features_remesh_test.cpp: no net along its
  // chains cuts it into disks at 60 vertices.
  shapes::Shape s = shapes::slab_with_holes(1, 8);
  for (Vec3& p : s.positions) p.z() *= 0.1;
  write_mesh((dir / "slab.obj").string(), s.poly());
  const test::CmdResult r = test::run_hquad("remesh " + (dir / "slab.obj").string() + " " + (dir / "out.obj").string() +
                                                " --target-vertices 60 --report " + (dir / "report.json").string(),
                                            dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string& err = r.err;
  EXPECT_NE(err.find("hquad: warning: no valid mesh could be built along the feature chains; features were not kept\n"),
            std::string::npos)
      << err;
  const nlohmann::json report = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(report.at("features").at("dropped"), true);
  EXPECT_GT(report.at("features").at("chains").get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir / "out.obj"));
}

// A unit sphere beside 100 specks far below one spacing: 101 closed parts,
// each at least a tetrahedron, 404 vertices at the fewest. A target of 300
// cannot be met; the run says so, names the floor, and reports it (it
// missed the target silently before: 826 vertices, no warning).
TEST(CliWarnings, ATargetBelowTheVertexFloorIsWarnedAboutAndReported) {
  const test::ScratchDir dir("floor");
  shapes::Shape s = shapes::icosphere(4);
  for (int k = 0; k < 100; ++k)
    shapes::append(s, shapes::icosphere(2), Vec3(1.5 + 0.2 * (k % 10), 0.2 * (k / 10), 0.5), Vec3(0.015, 0.015, 0.015));
  write_mesh((dir / "specks.obj").string(), s.poly());
  const std::string run = "remesh " + (dir / "specks.obj").string() + " " + (dir / "out.obj").string() +
                          " --report " + (dir / "report.json").string() + " --target-vertices ";
  const test::CmdResult r = test::run_hquad(run + "300", dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("hquad: warning: the target of 300 vertices is below 404, the fewest the input's 101 components "
                       "can be written with"),
            std::string::npos)
      << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(report.at("vertex_floor"), 404);
  EXPECT_EQ(report.at("below_vertex_floor"), true);
  EXPECT_GE(report.at("vertices").get<int>(), 404);
  EXPECT_TRUE(fs::exists(dir / "out.obj"));
  // At the floor's double no warning, and the floor is still reported.
  const test::CmdResult ok = test::run_hquad(run + "808", dir.path());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("is below"), std::string::npos) << ok.err;
  const nlohmann::json fine = nlohmann::json::parse(slurp(dir / "report.json"));
  EXPECT_EQ(fine.at("vertex_floor"), 404);
  EXPECT_EQ(fine.at("below_vertex_floor"), false);
}
