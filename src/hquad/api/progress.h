#pragma once
// How the API tells a front end what it is doing. The library never prints:
// each stage calls `stage` with its name, its seconds and a short detail;
// remarks that are not a stage (which constraints were chosen, a fallback)
// go to `note`. The CLI prints both as "hquad: ..." lines on stderr; the
// Python module and the server pass them on. Either may be empty.
#include <chrono>
#include <functional>
#include <string>

namespace hquad::api {

struct Progress {
  /// After each stage: its name ("read", "prepare", "constraints", "solve",
  /// "field", "tracing", "write", ...), seconds and a one-line detail (may be
  /// empty). Same signature as RemeshOptions::progress, which it is passed to.
  std::function<void(const std::string& stage, double seconds, const std::string& detail)> stage;
  /// A remark that is not a stage, e.g. "automatic constraints: ...".
  std::function<void(const std::string& text)> note;
  /// Asked between stages (RemeshOptions::cancelled, which it is passed
  /// to): true stops the run with hquad::Cancelled. Empty: never.
  std::function<bool()> cancelled;

  void report_stage(const std::string& name, double seconds, const std::string& detail = "") const {
    if (stage) stage(name, seconds, detail);
  }
  void report_note(const std::string& text) const {
    if (note) note(text);
  }
};

/// Seconds since construction or the last lap().
class StageClock {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t_).count();
    t_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point t_ = std::chrono::steady_clock::now();
};

}  // namespace hquad::api
