// The process pool: fork, exec, poll, kill on timeout.
#include "hquad/batch/process_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "hquad/errors.h"

extern char** environ;

namespace hquad::batch {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t task = 0;
  pid_t pid = -1;
  Clock::time_point start;
  double timeout = 0;
  bool timed_out = false;
};

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Everything the child needs, built before fork: after fork only
// async-signal-safe calls are allowed, so no allocation there.
struct PreparedExec {
  std::vector<std::string> env_storage;
  std::vector<char*> argv, envp;
  std::string stderr_path;
  rlim_t memory = 0;
};

void prepare(const ProcessSpec& s, PreparedExec& p) {
  for (char** e = environ; *e; ++e) p.env_storage.emplace_back(*e);
  for (const std::string& e : s.env) {
    const std::string name = e.substr(0, e.find('=') + 1);
    for (std::string& old : p.env_storage)
      if (old.compare(0, name.size(), name) == 0) old = "#";  // replaced below
    p.env_storage.push_back(e);
  }
  for (const std::string& a : s.argv) p.argv.push_back(const_cast<char*>(a.c_str()));
  p.argv.push_back(nullptr);
  for (std::string& e : p.env_storage)
    if (e != "#") p.envp.push_back(e.data());
  p.envp.push_back(nullptr);
  p.stderr_path = s.stderr_path;
  p.memory = static_cast<rlim_t>(s.max_memory);
}

[[noreturn]] void exec_child(const PreparedExec& p, pid_t parent) {
  // Own process group, so a timeout kills whatever the job started and a
  // Ctrl-C on the terminal reaches only the pool, which then takes them
  // down through the death signal below.
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the pool died before prctl
  const int null_fd = ::open("/dev/null", O_RDWR);
  if (null_fd >= 0) {
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
  }
  if (!p.stderr_path.empty()) {
    const int fd = ::open(p.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd >= 0) ::dup2(fd, 2);
  }
  if (p.memory > 0) {
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = p.memory;
    ::setrlimit(RLIMIT_AS, &rl);
  }
  ::execve(p.argv[0], p.argv.data(), p.envp.data());
  ::_exit(127);
}

}  // namespace

void run_process_pool(std::size_t count, std::size_t slots, const PoolCallbacks& cb) {
  if (slots == 0) slots = 1;
  std::vector<Running> running;
  std::size_t next = 0;
  Clock::time_point last_tick = Clock::now();
  const pid_t self = ::getpid();
  while (next < count || !running.empty()) {
    while (next < count && running.size() < slots) {
      const ProcessSpec spec = cb.spec(next);
      PreparedExec p;
      prepare(spec, p);
      const pid_t pid = ::fork();
      if (pid < 0) {
        const int err = errno;
        for (const Running& r : running) ::kill(-r.pid, SIGKILL);
        throw IoError(std::string("cannot start a worker process: ") + std::strerror(err));
      }
      if (pid == 0) exec_child(p, self);
      // Also set from here, so a kill of the group right after fork cannot
      // miss a child that has not run setpgid yet.
      ::setpgid(pid, pid);
      running.push_back({next, pid, Clock::now(), spec.timeout_seconds, false});
      ++next;
    }
    bool reaped = false;
    for (std::size_t k = 0; k < running.size();) {
      Running& r = running[k];
      int status = 0;
      const pid_t w = ::waitpid(r.pid, &status, WNOHANG);
      if (w == r.pid) {
        ProcessOutcome o;
        o.seconds = since(r.start);
        if (r.timed_out) {
          o.kind = ProcessOutcome::Kind::TimedOut;
        } else if (WIFEXITED(status)) {
          o.kind = ProcessOutcome::Kind::Exited;
          o.exit_code = WEXITSTATUS(status);
        } else {
          o.kind = ProcessOutcome::Kind::Signaled;
          o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        }
        // Anything the job left in its group goes with it.
        ::kill(-r.pid, SIGKILL);
        const std::size_t task = r.task;
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        reaped = true;
        if (cb.done) cb.done(task, o);
        continue;
      }
      if (!r.timed_out && r.timeout > 0 && since(r.start) > r.timeout) {
        r.timed_out = true;
        ::kill(-r.pid, SIGKILL);
      }
      ++k;
    }
    if (cb.tick && since(last_tick) >= cb.tick_seconds) {
      cb.tick(running.size());
      last_tick = Clock::now();
    }
    // Polling every 10 ms costs nothing next to jobs of seconds and keeps
    // the pool free of signal handlers.
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::uint64_t parse_memory_size(const std::string& text) {
  if (text.empty()) return 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  double unit = 1;
  const std::string suffix(end ? end : "");
  if (suffix == "" || suffix == "B") unit = 1;
  else if (suffix == "k" || suffix == "K" || suffix == "KB") unit = 1024.0;
  else if (suffix == "M" || suffix == "MB") unit = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "GB") unit = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "TB") unit = 1024.0 * 1024 * 1024 * 1024;
  else
    throw OptionError("--max-memory: '" + text + "' is not a size (e.g. 2G, 512M, or bytes)");
  if (end == text.c_str() || !std::isfinite(x) || x < 0)
    throw OptionError("--max-memory: '" + text + "' is not a size (e.g. 2G, 512M, or bytes)");
  return static_cast<std::uint64_t>(x * unit);
}

}  // namespace hquad::batch
