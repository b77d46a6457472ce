// The CLI writes the same bytes whatever the number of CPUs it may run on
// (`taskset -c 0` against all of them) and whatever --threads says, on inputs
// large enough that every parallel loop and the multigrid really split, and
// on a small one that goes through the direct solvers and their BLAS.
//
// HQUAD_CLI in the environment runs another binary instead of this build's
// (e.g. an older one, to see these tests fail on it).
#include <gtest/gtest.h>

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/field/auto_constraints.h"
#include "hquad/field/harmonic.h"
#include "hquad/io/write_mesh.h"
#include "hquad/mesh/prepare.h"
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

namespace {

using test::slurp;

int cpus_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return CPU_COUNT(&set);
}

std::string cli() {
  const char* env = std::getenv("HQUAD_CLI");
  return env && *env ? env : HQUAD_CLI_PATH;
}

class Determinism : public ::testing::Test {
 protected:
  // Runs `prefix hquad threads remesh IN OUT args`; returns OUT's bytes.
  std::string remesh(const std::string& prefix, const std::string& threads, const fs::path& in,
                     const std::string& args, const std::string& tag) const {
    const fs::path out = dir_ / ("out_" + tag + ".obj");
    test::RunOptions how;
    how.prefix = prefix;
    const test::CmdResult r =
        test::run_program(cli(), threads + " remesh " + in.string() + " " + out.string() + " -q " + args, dir_.path(), how);
    EXPECT_EQ(r.code, 0) << prefix << " " << r.command << ": " << r.err;
    return slurp(out);
  }

  // The same remesh unpinned, on one CPU and with 1, 2 and 4 worker threads.
  void expect_identical_everywhere(const fs::path& in, const std::string& args) const {
    if (cpus_available() < 2) GTEST_SKIP() << "needs 2 CPUs to compare one CPU against several";
    ASSERT_EQ(std::system("taskset -c 0 true"), 0) << "taskset (util-linux) is needed";
    const std::string first = remesh("", "", in, args, "unpinned");
    ASSERT_FALSE(first.empty());
    struct Run {
      const char* prefix;
      const char* threads;
      const char* tag;
    };
    for (const Run& run : {Run{"taskset -c 0", "", "one_cpu"}, Run{"", "--threads 1", "threads_1"},
                           Run{"", "--threads 2", "threads_2"}, Run{"", "--threads 4", "threads_4"},
                           Run{"taskset -c 0", "--threads 4", "one_cpu_threads_4"}})
      EXPECT_TRUE(remesh(run.prefix, run.threads, in, args, run.tag) == first)
          << "output differs under '" << run.prefix << " " << run.threads << "' (" << args << ")";
  }

  fs::path write_input(const shapes::Shape& s, const std::string& name) const {
    const fs::path p = dir_ / name;
    write_mesh(p.string(), s.poly());
    return p;
  }

  test::ScratchDir dir_{"det"};
};

// A torus with bumps, 26,400 vertices: both field solves (the automatic
// constraints' Poisson field and the harmonic field) take the multigrid path,
// whose reductions then span several fixed chunks of 8192 rows and whose row
// loops several grains of 2048; the curvature and spacing loops (grain 2048
// over vertices and faces) split into a dozen tasks and more.
shapes::Shape large_torus() {
  shapes::Shape s = shapes::torus(240, 110, 2.0, 0.7);
  for (Vec3& p : s.positions) p *= 1.0 + 0.05 * std::sin(3 * std::atan2(p.y(), p.x()));
  return s;
}

}  // namespace

TEST_F(Determinism, LargeInputTakesTheParallelPaths) {
  // What makes the test below mean something, checked against the library's
  // own thresholds: the grains (2048) and the reduction chunk (8192) are in
  // the .cpp files, the multigrid threshold is an option.
  const PreparedMesh pm = prepare_mesh(large_torus().poly());
  const Index nv = pm.mesh.num_vertices();
  const AutoConstraints ac = auto_constraints(pm.mesh);
  const Index free_vertices = nv - Index(ac.constraints.vertices.size());
  EXPECT_GE(free_vertices, HarmonicOptions{}.iterative_threshold);
  EXPECT_GE(nv, 3 * 8192);
  EXPECT_GE(pm.mesh.num_faces(), 20 * 2048);
  // The default solver choice really is the multigrid here.
  const HarmonicSolver solver(pm.mesh, ac.constraints.vertices);
  EXPECT_GE(solver.linear_solver().multigrid_levels(), 3);
  EXPECT_EQ(solver.linear_solver().factor_nonzeros(), 0.0);
}

TEST_F(Determinism, LargeInputIsByteIdenticalForAnyCpuAndThreadCount) {
  const fs::path in = write_input(large_torus(), "torus.obj");
  expect_identical_everywhere(in, "--target-vertices 2000");
}

// 5,312 vertices: the fields are solved by CHOLMOD (cotan) and UMFPACK
// (mean-value), whose dense kernels run in the BLAS. A threaded BLAS splits
// them by the CPUs it finds; on two CPUs this sphere gave another output than
// on one.
TEST_F(Determinism, DirectSolverInputIsByteIdenticalForAnyCpuAndThreadCount) {
  const fs::path in = write_input(shapes::uv_sphere(60, 90), "sphere.obj");
  expect_identical_everywhere(in, "--target-vertices 2000");
  expect_identical_everywhere(in, "--target-vertices 2000 --weights mean-value");
}
