// Running the built hquad program from a test: one way to start it, capture
// what it prints and read its exit code, so that every CLI test judges a run
// the same way (a crash is 128 + the signal, a hang under a timeout is 124,
// never a code that could pass for a valid one).
#pragma once

#include <filesystem>
#include <string>

namespace hquad::test {

/// The whole content of a file, "" when it cannot be read.
std::string slurp(const std::filesystem::path& path);

/// A fresh, empty folder for the running test, named after the test case
/// (`<tmp>/hquad_<prefix>_<pid>_<test>`) and removed with all it holds when
/// the object goes. Tests run in parallel processes under ctest, so the pid
/// keeps two runs of one test apart.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  /// Writes `content` to `name` inside the folder (creating subfolders) and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

/// What one run of a program left: its exit code and its two output streams.
struct CmdResult {
  int code = -1;        ///< the exit code; 128 + N for signal N; 124 when the timeout struck
  std::string out;      ///< standard output
  std::string err;      ///< standard error
  std::string command;  ///< the command line as run, for failure messages
};

struct RunOptions {
  std::filesystem::path cwd;  ///< run in this folder (default: the test's own working folder)
  int timeout_seconds = 0;    ///< kill the run after this long (coreutils timeout); 0 = no limit
  std::string prefix;         ///< words put before the program, e.g. "taskset -c 0"
};

/// Exit status of std::system as a shell reports it: the exit code or 128 + signal.
int exit_code_of(int system_status);

/// Runs `program args` through the shell, with stdout and stderr captured in
/// files of `scratch` (stdout.txt, stderr.txt, overwritten by each run).
CmdResult run_program(const std::string& program, const std::string& args, const std::filesystem::path& scratch,
                      const RunOptions& options = {});

#ifdef HQUAD_CLI_PATH
/// The hquad program this build made.
inline CmdResult run_hquad(const std::string& args, const std::filesystem::path& scratch,
                           const RunOptions& options = {}) {
  return run_program(HQUAD_CLI_PATH, args, scratch, options);
}
#endif

}  // namespace hquad::test
