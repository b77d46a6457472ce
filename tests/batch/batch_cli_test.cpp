// End-to-end tests of `hquad batch` with the real program: a mixed corpus
// (every status), resume and --force, a batch killed with SIGKILL and
// resumed, shards and --merge, manifest overrides, outputs byte-identical
// to `hquad remesh` of the same job.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "hquad/io/write_mesh.h"
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hquad;

namespace {

using test::CmdResult;
using test::slurp;

std::vector<json> records(const fs::path& p) {
  std::vector<json> out;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

// A record without what differs from run to run (times) or from folder to
// folder (paths, the hash that includes them).
json stable(json r) {
  for (const char* k : {"seconds", "stages", "hash", "input", "output"}) r.erase(k);
  return r;
}

std::map<std::string, json> by_name(const std::vector<json>& rs) {
  std::map<std::string, json> m;
  for (const json& r : rs) m[fs::path(r["output"].get<std::string>()).filename().string()] = r;
  return m;
}

class Batch : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "in"); }

  CmdResult run(const std::string& args) const { return test::run_hquad(args, dir_.path()); }
  fs::path mesh(const std::string& name, const shapes::Shape& s) const {
    const fs::path p = dir_ / "in" / name;
    write_mesh(p.string(), s.poly());
    return p;
  }
  fs::path file(const std::string& name, const std::string& content) const { return dir_.write(name, content); }
  // Three quick good meshes in dir_/in.
  void good_corpus() const {
    mesh("torus.obj", shapes::torus(32, 16));
    mesh("sphere.off", shapes::icosphere(3));
    mesh("tube.ply", shapes::cylinder(24, 12));
  }
  test::ScratchDir dir_{"batch"};
};

const char* kQuick = " --target-vertices 400 -q";

}  // namespace

TEST_F(Batch, MixedCorpusGetsEveryStatusAndTheRestGoesOn) {
  good_corpus();
  file("in/broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  // A mesh big enough to outlast a 30 ms timeout by far.
  const fs::path slow = dir_ / "slow.obj";
  write_mesh(slow.string(), shapes::torus(160, 80).poly());
  file("out/blocker", "a regular file, not a folder");
  const fs::path m = file("jobs.jsonl", "{\"input\": \"" + slow.string() + "\", \"timeout\": 0.03}\n" +
                                            "{\"input\": \"in/torus.obj\", \"output\": \"blocker/torus.obj\"}\n");
  const CmdResult r = run("batch " + (dir_ / "in").string() + " --manifest " + m.string() + " --out " +
                          (dir_ / "out").string() + " --jobs 2" + kQuick);
  EXPECT_EQ(r.code, 5) << r.err;
  const auto rs = records(dir_ / "out" / "results.jsonl");
  ASSERT_EQ(rs.size(), 6u) << slurp(dir_ / "out" / "results.jsonl");
  std::map<std::string, json> st;
  for (const json& x : rs) st[x["output"].get<std::string>()] = x;
  const auto rec = [&](const std::string& out) { return st.at((dir_ / "out" / out).string()); };
  for (const char* ok : {"torus.obj", "sphere.obj", "tube.obj"}) {
    const json x = rec(ok);
    EXPECT_EQ(x["status"], "ok") << x.dump();
    EXPECT_EQ(x["exit_code"], 0);
    EXPECT_EQ(x["error"], "");
    EXPECT_GT(x["vertices"].get<int>(), 100);
    EXPECT_GT(x["faces"].get<int>(), 100);
    EXPECT_GT(x["quad_fraction"].get<double>(), 0.5);
    EXPECT_TRUE(x["stages"].contains("field")) << x.dump();
    EXPECT_EQ(x["hash"].get<std::string>().size(), 16u);
    EXPECT_TRUE(fs::exists(dir_ / "out" / ok));
  }
  const json broken = rec("broken.obj");
  EXPECT_EQ(broken["status"], "failed");
  EXPECT_EQ(broken["exit_code"], 2);
  EXPECT_NE(broken["error"].get<std::string>().find("broken.obj"), std::string::npos) << broken.dump();
  EXPECT_FALSE(fs::exists(dir_ / "out" / "broken.obj"));
  const json slow_r = rec("slow.obj");
  EXPECT_EQ(slow_r["status"], "timeout") << slow_r.dump();
  EXPECT_TRUE(slow_r["exit_code"].is_null());
  EXPECT_LT(slow_r["seconds"].get<double>(), 5.0);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "slow.obj"));
  const json blocked = rec("blocker/torus.obj");
  EXPECT_EQ(blocked["status"], "failed");
  EXPECT_EQ(blocked["exit_code"], 3);
  EXPECT_NE(blocked["error"].get<std::string>().find("blocker"), std::string::npos) << blocked.dump();
  // The summary counts them.
  EXPECT_EQ(run("batch " + (dir_ / "in").string() + " --manifest " + m.string() + " --out " +
                (dir_ / "out").string() + " --target-vertices 400")
                .code,
            5);
  EXPECT_NE(slurp(dir_ / "stderr.txt").find("3 up to date"), std::string::npos) << slurp(dir_ / "stderr.txt");
  EXPECT_NE(slurp(dir_ / "stderr.txt").find("1 timeout"), std::string::npos);
}

TEST_F(Batch, OutputsAreByteIdenticalToRemesh) {
  good_corpus();
  ASSERT_EQ(run("batch " + (dir_ / "in").string() + " --out " + (dir_ / "out").string() + kQuick).code, 0);
  for (const char* in : {"torus.obj", "sphere.off", "tube.ply"}) {
    const fs::path single = dir_ / (std::string("single_") + in + ".obj");
    ASSERT_EQ(run("remesh " + (dir_ / "in" / in).string() + " " + single.string() + kQuick).code, 0);
    const fs::path batch = (dir_ / "out" / in).replace_extension(".obj");
    EXPECT_EQ(slurp(single), slurp(batch)) << in;
  }
}

TEST_F(Batch, ResumeSkipsDoneJobsAndForceRedoesThem) {
  good_corpus();
  const std::string cmd = "batch " + (dir_ / "in").string() + " --out " + (dir_ / "out").string() + kQuick;
  ASSERT_EQ(run(cmd).code, 0);
  const auto first = by_name(records(dir_ / "out" / "results.jsonl"));
  ASSERT_EQ(first.size(), 3u);
  const auto stamp = fs::last_write_time(dir_ / "out" / "torus.obj");
  // Same command: nothing runs, the records stay as they were.
  CmdResult r = run(cmd.substr(0, cmd.size() - 3));  // without -q, for the summary
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("3 up to date"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(dir_ / "out" / "torus.obj"), stamp);
  EXPECT_EQ(by_name(records(dir_ / "out" / "results.jsonl")), first);
  // A changed input, a changed option, a removed output: redone.
  mesh("torus.obj", shapes::torus(30, 16));
  fs::remove(dir_ / "out" / "tube.obj");
  r = run(cmd.substr(0, cmd.size() - 3));
  EXPECT_NE(r.err.find("1 up to date"), std::string::npos) << r.err;
  EXPECT_EQ(by_name(records(dir_ / "out" / "results.jsonl"))["sphere.obj"], first.at("sphere.obj"));
  EXPECT_NE(by_name(records(dir_ / "out" / "results.jsonl"))["torus.obj"]["hash"], first.at("torus.obj")["hash"]);
  r = run(cmd.substr(0, cmd.size() - 3) + " --alpha 0.5");
  EXPECT_NE(r.err.find("0 up to date"), std::string::npos) << r.err;
  r = run(cmd.substr(0, cmd.size() - 3) + " --alpha 0.5 --force");
  EXPECT_NE(r.err.find("3 ok"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0 up to date"), std::string::npos) << r.err;
  // One line per job, even after reruns.
  EXPECT_EQ(records(dir_ / "out" / "results.jsonl").size(), 3u);
}

TEST_F(Batch, KilledBatchResumesToTheSameResults) {
  for (int i = 0; i < 4; ++i) mesh("t" + std::to_string(i) + ".obj", shapes::torus(160 + 8 * i, 80));  // about 1 s each
  const std::string opts = " --jobs 1 --target-vertices 2500 -q";
  ASSERT_EQ(run("batch " + (dir_ / "in").string() + " --out " + (dir_ / "ref").string() + opts).code, 0);
  const fs::path out = dir_ / "out";
  const std::string cmd = std::string(HQUAD_CLI_PATH) + " batch " + (dir_ / "in").string() + " --out " +
                          out.string() + opts;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill it once the first job is recorded, while the second runs.
  const auto t0 = std::chrono::steady_clock::now();
  while (records(out / "results.jsonl").empty() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::size_t recorded = records(out / "results.jsonl").size();
  EXPECT_GE(recorded, 1u);
  EXPECT_LT(recorded, 4u) << "the batch ended before it was killed";
  // Its worker dies with it (PR_SET_PDEATHSIG): no hquad remesh of this
  // folder is left running.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::size_t left = 0;
  for (const auto& p : fs::directory_iterator("/proc")) {
    std::string cmdline = slurp(p.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    left += cmdline.find(" remesh ") != std::string::npos && cmdline.find(out.string() + "/") != std::string::npos;
  }
  EXPECT_EQ(left, 0u) << "a worker outlived its batch";
  // Every output there is whole: the same bytes as the uninterrupted run's.
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() == ".obj") {
      EXPECT_EQ(slurp(e.path()), slurp(dir_ / "ref" / e.path().filename())) << e.path();
    }
  }
  // What a worker killed while writing leaves (its pid is long gone): the
  // resumed batch removes it.
  file("out/.t3.obj.stage999999999-0", "half a mesh");
  const CmdResult r = run("batch " + (dir_ / "in").string() + " --out " + out.string() + opts.substr(0, opts.size() - 3));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(std::to_string(recorded) + " up to date"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "left behind: " << e.path();
  }
  const auto got = by_name(records(out / "results.jsonl")), want = by_name(records(dir_ / "ref" / "results.jsonl"));
  ASSERT_EQ(got.size(), 4u);
  for (const auto& [name, rec] : want) {
    EXPECT_EQ(stable(got.at(name)), stable(rec)) << name;
    EXPECT_EQ(slurp(out / name), slurp(dir_ / "ref" / name)) << name;
  }
}

TEST_F(Batch, ShardsMergeToTheUnshardedResults) {
  good_corpus();
  mesh("torus2.obj", shapes::torus(28, 14));
  const std::string in = (dir_ / "in").string();
  ASSERT_EQ(run("batch " + in + " --out " + (dir_ / "all").string() + kQuick).code, 0);
  const std::string sharded = (dir_ / "sharded").string();
  ASSERT_EQ(run("batch " + in + " --out " + sharded + " --shard 0/3" + kQuick).code, 0);
  // One shard missing: the merge says which.
  CmdResult r = run("batch --merge " + sharded);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("results.shard-1-of-3.jsonl is missing"), std::string::npos) << r.err;
  ASSERT_EQ(run("batch " + in + " --out " + sharded + " --shard 1/3" + kQuick).code, 0);
  ASSERT_EQ(run("batch " + in + " --out " + sharded + " --shard 2/3" + kQuick).code, 0);
  EXPECT_EQ(records(fs::path(sharded) / "results.shard-0-of-3.jsonl").size(), 2u);
  EXPECT_EQ(records(fs::path(sharded) / "results.shard-2-of-3.jsonl").size(), 1u);
  r = run("batch --merge " + sharded);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto merged = records(fs::path(sharded) / "results.jsonl");
  const auto all = records(dir_ / "all" / "results.jsonl");
  ASSERT_EQ(merged.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(fs::path(merged[i]["output"].get<std::string>()).filename(),
              fs::path(all[i]["output"].get<std::string>()).filename());  // same order
    EXPECT_EQ(stable(merged[i]), stable(all[i]));
    const std::string name = fs::path(all[i]["output"].get<std::string>()).filename().string();
    EXPECT_EQ(slurp(fs::path(sharded) / name), slurp(dir_ / "all" / name)) << name;
  }
  // Merging twice gives the same file.
  const std::string once = slurp(fs::path(sharded) / "results.jsonl");
  ASSERT_EQ(run("batch --merge " + sharded).code, 0);
  EXPECT_EQ(slurp(fs::path(sharded) / "results.jsonl"), once);
  EXPECT_EQ(run("batch " + in + " --out " + sharded + " --shard 3/3").code, 3);
  EXPECT_EQ(run("batch " + in + " --out " + sharded + " --shard x").code, 1);
}

TEST_F(Batch, ManifestLinesOverrideTheBatchOptions) {
  mesh("torus.obj", shapes::torus(32, 16));
  const fs::path m = file("jobs.jsonl",
                          "{\"input\": \"in/torus.obj\", \"output\": \"coarse.obj\", \"target_vertices\": 300}\n"
                          "{\"input\": \"in/torus.obj\", \"output\": \"fine.obj\"}\n"
                          "{\"input\": \"in/torus.obj\", \"output\": \"conf.obj\", \"conforming\": true, "
                          "\"spacing\": 0.4}\n");
  ASSERT_EQ(run("batch --manifest " + m.string() + " --out " + (dir_ / "out").string() +
                " --target-vertices 700 --alpha 0.5 -q")
                .code,
            0);
  const auto rs = by_name(records(dir_ / "out" / "results.jsonl"));
  ASSERT_EQ(rs.size(), 3u);
  const std::string in = (dir_ / "in" / "torus.obj").string();
  const std::vector<std::pair<std::string, std::string>> same = {
      {"coarse.obj", "--target-vertices 300 --alpha 0.5"},
      {"fine.obj", "--target-vertices 700 --alpha 0.5"},
      {"conf.obj", "--alpha 0.5 --conforming --spacing 0.4"}};
  for (const auto& [name, options] : same) {
    EXPECT_EQ(rs.at(name)["status"], "ok") << rs.at(name).dump();
    const fs::path single = dir_ / ("single_" + name);
    ASSERT_EQ(run("remesh " + in + " " + single.string() + " " + options + " -q").code, 0) << name;
    EXPECT_EQ(slurp(single), slurp(dir_ / "out" / name)) << name;
  }
  EXPECT_LT(rs.at("coarse.obj")["vertices"].get<int>(), rs.at("fine.obj")["vertices"].get<int>());
  // A bad line stops the batch before anything runs, naming the line.
  const fs::path bad = file("bad.jsonl", "{\"input\": \"in/torus.obj\", \"no_such\": 1}\n");
  const CmdResult r = run("batch --manifest " + bad.string() + " --out " + (dir_ / "out2").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("bad.jsonl:1: unknown key 'no_such'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out2" / "results.jsonl"));
}

TEST_F(Batch, MemoryLimitFailsTheJobNotTheBatch) {
  mesh("torus.obj", shapes::torus(32, 16));
  ASSERT_EQ(run("batch " + (dir_ / "in").string() + " --out " + (dir_ / "out").string() +
                " --max-memory 20M" + kQuick)
                .code,
            5);
  const auto rs = records(dir_ / "out" / "results.jsonl");
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_NE(rs[0]["status"], "ok");
  EXPECT_NE(rs[0]["error"], "");
  EXPECT_EQ(run("batch " + (dir_ / "in").string() + " --out x --max-memory lots").code, 3);
}

TEST_F(Batch, UsageErrors) {
  EXPECT_EQ(run("batch " + dir_.path().string()).code, 1);                          // no --out
  EXPECT_EQ(run("batch --out " + (dir_ / "o").string()).code, 1);             // no inputs
  EXPECT_EQ(run("batch --merge " + dir_.path().string() + " x.obj").code, 1);        // merge takes no inputs
  EXPECT_EQ(run("batch " + (dir_ / "none").string() + " --out " + (dir_ / "o").string()).code, 3);
  EXPECT_NE(run("batch --help").out.find("--target-vertices"), std::string::npos);
  // One value per job: a list is refused before anything runs.
  mesh("torus.obj", shapes::torus(32, 16));
  const CmdResult r = run("batch " + (dir_ / "in").string() + " --out " + (dir_ / "o").string() +
                          " --target-vertices 300,600");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("a batch job takes one value"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o" / "results.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "o" / ".hquad-batch"));
}

TEST_F(Batch, ManifestFlagFalseDropsTheBatchFlag) {
  mesh("torus.obj", shapes::torus(32, 16));
  const fs::path m = file("jobs.jsonl", "{\"input\": \"in/torus.obj\", \"output\": \"plain.obj\", \"conforming\": false}\n"
                                        "{\"input\": \"in/torus.obj\", \"output\": \"conf.obj\"}\n");
  ASSERT_EQ(run("batch --manifest " + m.string() + " --out " + (dir_ / "out").string() + " --conforming" + kQuick).code,
            0);
  const std::string in = (dir_ / "in" / "torus.obj").string();
  ASSERT_EQ(run("remesh " + in + " " + (dir_ / "plain.obj").string() + kQuick).code, 0);
  ASSERT_EQ(run("remesh " + in + " " + (dir_ / "conf.obj").string() + " --conforming" + kQuick).code, 0);
  EXPECT_EQ(slurp(dir_ / "out" / "plain.obj"), slurp(dir_ / "plain.obj"));
  EXPECT_EQ(slurp(dir_ / "out" / "conf.obj"), slurp(dir_ / "conf.obj"));
  EXPECT_NE(slurp(dir_ / "plain.obj"), slurp(dir_ / "conf.obj"));
}

TEST_F(Batch, ThreadsOptionBoundsTheWorkers) {
  good_corpus();
  // `hquad --threads 1 batch` runs one worker of one thread, whatever the
  // machine has, and says so; --jobs overrides the worker count.
  const CmdResult one = run("--threads 1 batch " + (dir_ / "in").string() + " --out " + (dir_ / "out").string() +
                            " --target-vertices 400");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.err.find("3 jobs to run, 0 up to date; 1 workers at once, 1 threads each"), std::string::npos)
      << one.err;
  const CmdResult two = run("--threads 4 batch " + (dir_ / "in").string() + " --out " + (dir_ / "out2").string() +
                            " --jobs 2 --target-vertices 400");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_NE(two.err.find("2 workers at once, 2 threads each"), std::string::npos) << two.err;
  // Same outputs whatever the split.
  for (const char* f : {"torus.obj", "sphere.obj", "tube.obj"})
    EXPECT_EQ(slurp(dir_ / "out" / f), slurp(dir_ / "out2" / f)) << f;
}
