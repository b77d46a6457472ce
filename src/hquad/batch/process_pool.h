#pragma once
// A pool of N worker process slots: each task is one child process (fork and
// exec), in its own process group, killed with the pool's process when that
// dies (PR_SET_PDEATHSIG), with an optional wall-clock timeout (the whole
// group is killed) and address-space limit (RLIMIT_AS). Tasks start in
// index order as slots free up; nothing else is scheduled.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hquad::batch {

/// One child process to run.
struct ProcessSpec {
  std::vector<std::string> argv;  ///< argv[0] is the program path (execv, no PATH search)
  std::string stderr_path;        ///< its stderr goes to this file (truncated); stdin and stdout to /dev/null
  std::vector<std::string> env;   ///< extra "NAME=value" entries added to this process's environment
  double timeout_seconds = 0;     ///< wall clock; 0 = none
  std::uint64_t max_memory = 0;   ///< RLIMIT_AS in bytes; 0 = none
};

/// How it ended.
struct ProcessOutcome {
  enum class Kind { Exited, Signaled, TimedOut };
  Kind kind = Kind::Exited;
  int exit_code = -1;  ///< with Exited (127: the program could not be started)
  int signal = 0;      ///< with Signaled
  double seconds = 0;  ///< wall time from start to end
};

struct PoolCallbacks {
  /// The process of task i (called just before it starts).
  std::function<ProcessSpec(std::size_t)> spec;
  /// Task i ended (called in the pool's thread, one at a time).
  std::function<void(std::size_t, const ProcessOutcome&)> done;
  /// Called about every `tick_seconds` with the number of running tasks.
  std::function<void(std::size_t)> tick;
  double tick_seconds = 0.5;
};

/// Runs tasks 0..count-1 on `slots` slots (at least 1) and returns when all
/// have ended. Throws IoError when fork fails.
void run_process_pool(std::size_t count, std::size_t slots, const PoolCallbacks& callbacks);

/// "2G", "512M", "64k" or a number of bytes; 0 for "" or "0". Throws
/// OptionError for anything else.
std::uint64_t parse_memory_size(const std::string& text);

}  // namespace hquad::batch
