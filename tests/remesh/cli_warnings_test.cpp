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
