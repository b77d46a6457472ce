// The worker process pool: exit codes, signals, timeouts (the whole process
// group), memory limits, slot count, and a program that cannot start.
#include "hquad/batch/process_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "hquad/errors.h"

using namespace hquad::batch;
namespace fs = std::filesystem;

namespace {

std::vector<ProcessOutcome> run_sh(const std::vector<std::string>& scripts, std::size_t slots, double timeout = 0,
                                   std::uint64_t memory = 0) {
  std::vector<ProcessOutcome> out(scripts.size());
  PoolCallbacks cb;
  cb.spec = [&](std::size_t i) {
    ProcessSpec s;
    s.argv = {"/bin/sh", "-c", scripts[i]};
    s.timeout_seconds = timeout;
    s.max_memory = memory;
    return s;
  };
  cb.done = [&](std::size_t i, const ProcessOutcome& o) { out[i] = o; };
  run_process_pool(scripts.size(), slots, cb);
  return out;
}

}  // namespace

TEST(ProcessPool, ExitCodesAndSignals) {
  const auto o = run_sh({"exit 0", "exit 3", "kill -SEGV $$", "kill -KILL $$"}, 2);
  EXPECT_EQ(o[0].kind, ProcessOutcome::Kind::Exited);
  EXPECT_EQ(o[0].exit_code, 0);
  EXPECT_EQ(o[1].exit_code, 3);
  EXPECT_EQ(o[2].kind, ProcessOutcome::Kind::Signaled);
  EXPECT_EQ(o[2].signal, SIGSEGV);
  EXPECT_EQ(o[3].signal, SIGKILL);
}

TEST(ProcessPool, TimeoutKillsTheWholeGroup) {
  const fs::path mark = fs::temp_directory_path() / ("hquad_pool_mark_" + std::to_string(::getpid()));
  fs::remove(mark);
  const auto t0 = std::chrono::steady_clock::now();
  // The grandchild would write the mark after 1 s if it survived its group.
  const auto o = run_sh({"(sleep 1; touch " + mark.string() + ") & sleep 30"}, 1, 0.2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o[0].kind, ProcessOutcome::Kind::TimedOut);
  EXPECT_LT(s, 5.0);
  ::usleep(1500 * 1000);
  EXPECT_FALSE(fs::exists(mark)) << "a process of the timed-out job survived";
  fs::remove(mark);
}

TEST(ProcessPool, SlotsBoundTheProcessesAtOnce) {
  // Four jobs of 0.3 s on two slots take two rounds.
  const auto t0 = std::chrono::steady_clock::now();
  const auto o = run_sh({"sleep 0.3", "sleep 0.3", "sleep 0.3", "sleep 0.3"}, 2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.6);
  for (const ProcessOutcome& x : o) EXPECT_EQ(x.exit_code, 0);
}

TEST(ProcessPool, MemoryLimitApplies) {
  // The shell cannot map a 1 MB address space (its libraries alone need
  // more), so it fails to start or dies; without a limit it runs.
  const auto limited = run_sh({"exit 0"}, 1, 0, 1ull << 20);
  EXPECT_FALSE(limited[0].kind == ProcessOutcome::Kind::Exited && limited[0].exit_code == 0);
  const auto free_run = run_sh({"exit 0"}, 1, 0, 0);
  EXPECT_EQ(free_run[0].exit_code, 0);
}

TEST(ProcessPool, MissingProgramExits127) {
  PoolCallbacks cb;
  ProcessOutcome got;
  cb.spec = [](std::size_t) {
    ProcessSpec s;
    s.argv = {"/no/such/program"};
    return s;
  };
  cb.done = [&](std::size_t, const ProcessOutcome& o) { got = o; };
  run_process_pool(1, 1, cb);
  EXPECT_EQ(got.kind, ProcessOutcome::Kind::Exited);
  EXPECT_EQ(got.exit_code, 127);
}

TEST(ProcessPool, StderrGoesToItsFile) {
  const fs::path err = fs::temp_directory_path() / ("hquad_pool_err_" + std::to_string(::getpid()));
  PoolCallbacks cb;
  cb.spec = [&](std::size_t) {
    ProcessSpec s;
    s.argv = {"/bin/sh", "-c", "echo \"$HQ_TEST_VAR\" >&2"};
    s.stderr_path = err.string();
    s.env = {"HQ_TEST_VAR=hello"};
    return s;
  };
  cb.done = [](std::size_t, const ProcessOutcome&) {};
  run_process_pool(1, 1, cb);
  std::ifstream in(err);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "hello");
  fs::remove(err);
}

TEST(ProcessPool, MemorySizes) {
  EXPECT_EQ(parse_memory_size(""), 0u);
  EXPECT_EQ(parse_memory_size("0"), 0u);
  EXPECT_EQ(parse_memory_size("2G"), 2ull << 30);
  EXPECT_EQ(parse_memory_size("512M"), 512ull << 20);
  EXPECT_EQ(parse_memory_size("64k"), 64ull << 10);
  EXPECT_EQ(parse_memory_size("1000"), 1000u);
  EXPECT_THROW(parse_memory_size("lots"), hquad::OptionError);
  EXPECT_THROW(parse_memory_size("2X"), hquad::OptionError);
  EXPECT_THROW(parse_memory_size("-1G"), hquad::OptionError);
}
