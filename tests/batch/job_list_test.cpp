// Job lists: files, folders, manifests, sorting, shards; hashes; results
// files (truncated lines, latest record, merging shards).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "hquad/batch/job_hash.h"
#include "hquad/batch/job_list.h"
#include "hquad/batch/results_file.h"
#include "hquad/batch/worker_plan.h"
#include "hquad/errors.h"
#include "cli_runner.h"

using namespace hquad::batch;
namespace fs = std::filesystem;

namespace {

class BatchLib : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& content) const { return dir_.write(name, content); }
  JobListOptions options() const {
    JobListOptions o;
    o.out_dir = (dir_ / "out").string();
    o.option_names = {"target-vertices", "spacing", "constraints", "conforming"};
    o.flag_names = {"conforming"};
    return o;
  }
  hquad::test::ScratchDir dir_{"batchlib"};
};

}  // namespace

TEST_F(BatchLib, FoldersAreSearchedAndSorted) {
  write("in/b.obj", "x");
  write("in/sub/a.OFF", "x");
  write("in/notes.txt", "x");
  write("in/.hidden.obj", "x");
  write("c.ply", "x");
  JobListOptions o = options();
  const auto jobs = collect_jobs({(dir_ / "in").string(), (dir_ / "c.ply").string()}, o);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(fs::path(jobs[0].input).filename(), "c.ply");
  EXPECT_EQ(fs::path(jobs[1].input).filename(), "b.obj");
  EXPECT_EQ(fs::path(jobs[2].input).filename(), "a.OFF");
  EXPECT_EQ(jobs[0].output, (dir_ / "out" / "c.obj").string());
  EXPECT_EQ(jobs[2].output, (dir_ / "out" / "sub" / "a.obj").string());
}

TEST_F(BatchLib, OutputFolderInsideAnInputFolderIsNotAnInput) {
  write("in/a.obj", "x");
  write("in/out/a.obj", "x");  // an earlier batch's output
  JobListOptions o = options();
  o.out_dir = (dir_ / "in" / "out").string();
  const auto jobs = collect_jobs({(dir_ / "in").string()}, o);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(fs::path(jobs[0].input).filename(), "a.obj");
}

TEST_F(BatchLib, MissingInputsAndEmptyFoldersAreErrors) {
  fs::create_directories(dir_ / "empty");
  EXPECT_THROW(collect_jobs({(dir_ / "nope.obj").string()}, options()), hquad::OptionError);
  EXPECT_THROW(collect_jobs({(dir_ / "empty").string()}, options()), hquad::OptionError);
}

TEST_F(BatchLib, TwoJobsWritingOneOutputAreRefused) {
  write("a/x.obj", "x");
  write("b/x.obj", "x");
  try {
    collect_jobs({(dir_ / "a" / "x.obj").string(), (dir_ / "b" / "x.obj").string()}, options());
    FAIL() << "no error";
  } catch (const hquad::OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("two jobs write"), std::string::npos) << e.what();
  }
}

TEST_F(BatchLib, ManifestLinesCarryOverrides) {
  write("m/a.obj", "x");
  write("m/c.json", "{}");
  const fs::path m = write("m/jobs.jsonl",
                           "{\"input\": \"a.obj\", \"target_vertices\": 2000, \"constraints\": \"c.json\"}\n"
                           "\n"
                           "{\"input\": \"a.obj\", \"output\": \"a_fine.obj\", \"spacing\": 0.01, "
                           "\"conforming\": true, \"timeout\": 7}\n");
  JobListOptions o = options();
  o.manifest = m.string();
  const auto jobs = collect_jobs({}, o);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].output, (dir_ / "out" / "a.obj").string());
  EXPECT_EQ(jobs[0].input, (dir_ / "m" / "a.obj").string());
  ASSERT_EQ(jobs[0].overrides.size(), 2u);
  EXPECT_EQ(jobs[0].overrides[0], OptionWord("--constraints", (dir_ / "m" / "c.json").string()));
  EXPECT_EQ(jobs[0].overrides[1], OptionWord("--target-vertices", "2000"));
  EXPECT_EQ(jobs[1].output, (dir_ / "out" / "a_fine.obj").string());
  EXPECT_DOUBLE_EQ(jobs[1].timeout_seconds, 7);
  EXPECT_EQ(jobs[1].overrides[0], OptionWord("--conforming", ""));
  EXPECT_EQ(jobs[1].overrides[1], OptionWord("--spacing", "0.01"));
}

TEST_F(BatchLib, BadManifestLinesNameTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"input\": \"a.obj\"}\nnot json\n", ":2:"},
      {"{\"output\": \"a.obj\"}\n", "needs \"input\""},
      {"{\"input\": \"a.obj\", \"colour\": 1}\n", "unknown key 'colour'"},
      {"{\"input\": \"a.obj\", \"conforming\": 1}\n", "is a flag"},
      {"[1, 2]\n", "not a JSON object"},
  };
  for (const auto& [text, want] : cases) {
    JobListOptions o = options();
    o.manifest = write("bad.jsonl", text).string();
    try {
      collect_jobs({}, o);
      ADD_FAILURE() << "no error for " << text;
    } catch (const hquad::OptionError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
}

TEST_F(BatchLib, ShardsSplitTheSortedList) {
  std::vector<BatchJob> jobs(7);
  for (int i = 0; i < 7; ++i) jobs[i].input = std::to_string(i);
  std::size_t total = 0;
  for (std::size_t s = 0; s < 3; ++s) {
    const auto part = shard_jobs(jobs, s, 3);
    for (std::size_t k = 0; k < part.size(); ++k) EXPECT_EQ(part[k].input, std::to_string(s + 3 * k));
    total += part.size();
  }
  EXPECT_EQ(total, 7u);
  EXPECT_THROW(shard_jobs(jobs, 3, 3), hquad::OptionError);
  EXPECT_THROW(shard_jobs(jobs, 0, 0), hquad::OptionError);
}

TEST_F(BatchLib, HashFollowsWordsAndContent) {
  const fs::path f = write("a.obj", "v 0 0 0\n");
  const std::string h = job_hash({"remesh", "a"}, {f.string()});
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(h, job_hash({"remesh", "a"}, {f.string()}));
  EXPECT_NE(h, job_hash({"remesh", "a", "--alpha", "0"}, {f.string()}));
  EXPECT_NE(job_hash({"ab", "c"}, {}), job_hash({"a", "bc"}, {}));
  write("a.obj", "v 0 0 1\n");
  EXPECT_NE(h, job_hash({"remesh", "a"}, {f.string()}));
  EXPECT_NE(h, job_hash({"remesh", "a"}, {(dir_ / "missing.obj").string()}));
}

TEST_F(BatchLib, RecordsTakeTheReportsFigures) {
  JobOutcome o;
  o.input = "in.obj";
  o.output = "out.obj";
  o.status = JobStatus::Ok;
  o.exit_code = 0;
  o.report = nlohmann::json::parse(
      R"({"vertices": 10, "faces": 8, "faces_by_size": {"3": 2, "4": 6}, "stages": {"field": 0.5}})");
  const Record r = make_record(o);
  EXPECT_EQ(r["status"], "ok");
  EXPECT_EQ(r["vertices"], 10);
  EXPECT_DOUBLE_EQ(r["quad_fraction"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(r["stages"]["field"].get<double>(), 0.5);
  o.status = JobStatus::Timeout;
  o.exit_code = -1;
  o.report = nullptr;
  const Record t = make_record(o);
  EXPECT_EQ(t["status"], "timeout");
  EXPECT_TRUE(t["exit_code"].is_null());
  EXPECT_TRUE(t["vertices"].is_null());
}

TEST_F(BatchLib, ResultsFileSkipsACutLineAndKeepsTheLatest) {
  const std::string path = (dir_ / "results.jsonl").string();
  JobOutcome o;
  o.input = "b.obj";
  o.output = "b_out.obj";
  append_record(path, make_record(o));
  o.input = "a.obj";
  o.output = "a_out.obj";
  append_record(path, make_record(o));
  o.input = "b.obj";
  o.output = "b_out.obj";
  o.status = JobStatus::Ok;
  append_record(path, make_record(o));
  { std::ofstream(path, std::ios::app) << "{\"input\": \"c.obj\", \"outp"; }  // killed mid-line
  const auto all = read_results(path);
  ASSERT_EQ(all.size(), 3u);
  const auto latest = latest_records(all);
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest[0]["input"], "a.obj");
  EXPECT_EQ(latest[1]["status"], "ok");
  EXPECT_TRUE(read_results((dir_ / "none.jsonl").string()).empty());
}

TEST_F(BatchLib, MergeNeedsEveryShard) {
  JobOutcome o;
  o.status = JobStatus::Ok;
  o.input = "b";
  o.output = "b";
  append_record((dir_ / results_name(0, 2)).string(), make_record(o));
  EXPECT_THROW(merge_shards(dir_.path().string()), hquad::OptionError);  // shard 1 missing
  o.input = "a";
  o.output = "a";
  append_record((dir_ / results_name(1, 2)).string(), make_record(o));
  const MergeResult m = merge_shards(dir_.path().string());
  ASSERT_EQ(m.records.size(), 2u);
  EXPECT_EQ(m.records[0]["input"], "a");
  EXPECT_EQ(m.shards.size(), 2u);
  append_record((dir_ / results_name(0, 3)).string(), make_record(o));
  EXPECT_THROW(merge_shards(dir_.path().string()), hquad::OptionError);  // K = 2 and 3
  EXPECT_THROW(merge_shards((dir_ / "nope").string()), hquad::OptionError);
}

TEST(WorkerPlan, ThreadsBoundTheWholeBatch) {
  // One worker per core by default, each single-threaded.
  EXPECT_EQ(plan_workers(8, 0).workers, 8u);
  EXPECT_EQ(plan_workers(8, 0).threads_per_worker, 1u);
  // --jobs shares the cores out.
  EXPECT_EQ(plan_workers(8, 2).workers, 2u);
  EXPECT_EQ(plan_workers(8, 2).threads_per_worker, 4u);
  EXPECT_EQ(plan_workers(8, 3).threads_per_worker, 2u);
  // More workers than cores: each still gets a thread.
  EXPECT_EQ(plan_workers(2, 5).workers, 5u);
  EXPECT_EQ(plan_workers(2, 5).threads_per_worker, 1u);
  EXPECT_EQ(plan_workers(0, 0).workers, 1u);
}
