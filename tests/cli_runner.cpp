#include "cli_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace hquad::test {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ScratchDir::ScratchDir(const std::string& prefix) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "outside_a_test";
  path_ = fs::temp_directory_path() / ("hquad_" + prefix + "_" + std::to_string(::getpid()) + "_" + test);
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;  // a destructor must not throw; a leftover temp folder is harmless
  fs::remove_all(path_, ignored);
}

fs::path ScratchDir::write(const std::string& name, const std::string& content) const {
  const fs::path p = path_ / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

int exit_code_of(int system_status) {
  if (system_status == -1) return -1;  // the shell could not be started
  if (WIFEXITED(system_status)) return WEXITSTATUS(system_status);
  if (WIFSIGNALED(system_status)) return 128 + WTERMSIG(system_status);
  return -1;
}

CmdResult run_program(const std::string& program, const std::string& args, const fs::path& scratch,
                      const RunOptions& options) {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  CmdResult r;
  r.command = program + " " + args;
  std::string cmd;
  if (!options.cwd.empty()) cmd += "cd '" + options.cwd.string() + "' && ";
  if (!options.prefix.empty()) cmd += options.prefix + " ";
  if (options.timeout_seconds > 0) cmd += "timeout " + std::to_string(options.timeout_seconds) + " ";
  cmd += program + " " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  r.code = exit_code_of(std::system(cmd.c_str()));
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace hquad::test
