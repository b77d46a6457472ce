// hquad batch: many remeshes, each in its own worker process (this program's
// `remesh`), with a results file, resume, shards for job arrays, and
// `--merge` to join the shards' results.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli.h"
#include "remesh_options.h"

namespace hquad_cli {
namespace {

namespace fs = std::filesystem;
namespace hb = hquad::batch;
using Clock = std::chrono::steady_clock;

struct BatchArgs {
  RemeshOptionArgs opt;
  std::vector<std::string> inputs;
  std::string out_dir;
  std::string manifest;
  std::string merge;
  std::string shard;  // "I/K"
  std::string max_memory;
  std::size_t jobs = 0;  // 0 = cores
  double timeout = 0;
  bool force = false;
  bool quiet = false;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The job's one-line error: the last "hquad: error:" (or internal error)
// line of its stderr, without the prefix; else its last line.
std::string error_line(const std::string& stderr_text) {
  std::istringstream in(stderr_text);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("hquad: error: ", 0) == 0) error = line.substr(14);
    else if (line.rfind("hquad: internal error: ", 0) == 0) error = line.substr(7);
  }
  return error.empty() ? last : error;
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
  const std::size_t slash = s.find('/');
  std::size_t i = 0, k = 0;
  try {
    std::size_t a = 0, b = 0;
    if (slash == std::string::npos) throw std::invalid_argument("");
    i = std::stoul(s.substr(0, slash), &a);
    k = std::stoul(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw UsageError("--shard: '" + s + "' is not I/K (e.g. 0/4)");
  }
  if (k == 0 || i >= k)
    throw hquad::OptionError("--shard " + s + ": needs 0 <= I < K (shards are numbered from 0, as Slurm array tasks)");
  return {i, k};
}

std::string minutes_seconds(double s) {
  char buf[32];
  const long t = std::lround(std::max(0.0, s));
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

// The words of job `j`'s remesh: the batch's remesh options, with the
// manifest's overrides replacing the option of the same name (a flag set
// to false removes it; --spacing and --target-vertices replace each other,
// since a remesh takes one of them).
std::vector<std::string> job_option_words(const std::vector<hb::OptionWord>& global, const hb::BatchJob& j) {
  std::set<std::string> replaced;
  for (const auto& [name, value] : j.overrides) {
    replaced.insert(name);
    if (name == "--spacing") replaced.insert("--target-vertices");
    if (name == "--target-vertices") replaced.insert("--spacing");
  }
  std::vector<std::string> words;
  const auto add = [&words](const hb::OptionWord& o) {
    words.push_back(o.first);
    if (!o.second.empty()) words.push_back(o.second);
  };
  for (const hb::OptionWord& o : global)
    if (!replaced.count(o.first)) add(o);
  for (const hb::OptionWord& o : j.overrides)
    if (o.second != "false") add(o);
  return words;
}

// Files whose content the job's result depends on, besides its words.
std::vector<std::string> job_files(const hb::BatchJob& j, const std::vector<std::string>& words) {
  std::vector<std::string> files = {j.input};
  for (std::size_t i = 0; i + 1 < words.size(); ++i)
    if (words[i] == "--constraints" || words[i] == "--field" || words[i] == "--sizing") files.push_back(words[i + 1]);
  return files;
}

// Temporaries a killed worker left next to the outputs it was writing
// (".NAME.stagePID-N", ".NAME.tmpPID-N": hquad's atomic writes): removed
// when the batch starts again, when the process that made them is gone.
// Each output folder is read once.
void remove_stale_temporaries(const std::vector<std::string>& outputs) {
  std::map<fs::path, std::set<std::string>> bases;
  for (const std::string& o : outputs) {
    const fs::path p(o);
    bases[p.has_parent_path() ? p.parent_path() : fs::path(".")].insert("." + p.filename().string().substr(0, 160));
  }
  std::error_code ec;
  for (const auto& [dir, names] : bases) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string f = e.path().filename().string();
      for (const char* kind : {".stage", ".tmp"}) {
        const std::size_t at = f.rfind(kind);
        if (at == std::string::npos || !names.count(f.substr(0, at))) continue;
        const long pid = std::strtol(f.c_str() + at + std::strlen(kind), nullptr, 10);
        if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
      }
    }
  }
}

int run_merge(const BatchArgs& a) {
  const hb::MergeResult m = hb::merge_shards(a.merge);
  const std::string path = (fs::path(a.merge) / hb::results_name(0, 0)).string();
  try {
    hb::write_results(path, m.records);
  } catch (const hquad::IoError& e) {
    throw hquad::api::OutputError(e.what());
  }
  std::size_t bad = 0;
  for (const hb::Record& r : m.records) bad += r["status"] != "ok";
  if (!a.quiet)
    std::fprintf(stderr, "hquad: batch: merged %zu shards, %zu jobs (%zu not ok) into %s\n", m.shards.size(),
                 m.records.size(), bad, path.c_str());
  return bad ? kBatchFailures : kOk;
}

struct Tally {
  std::size_t total = 0, skipped = 0, done = 0, ok = 0, failed = 0, timeout = 0, crashed = 0;
};

class ProgressLine {
 public:
  ProgressLine(bool quiet) : quiet_(quiet), tty_(!quiet && ::isatty(2)), start_(Clock::now()) {}
  // One line per finished job when stderr is a log (Slurm, a pipe); the
  // terminal gets one line redrawn in place.
  void finished(const Tally& t, const hb::Record& r, std::size_t running) {
    if (quiet_) return;
    if (tty_) return draw(t, running);
    std::fprintf(stderr, "hquad: batch [%zu/%zu] %-7s %6.1f s  %s%s%s\n", t.skipped + t.done, t.total,
                 r["status"].get<std::string>().c_str(), r["seconds"].get<double>(),
                 r["input"].get<std::string>().c_str(), r["error"].get<std::string>().empty() ? "" : ": ",
                 r["error"].get<std::string>().c_str());
  }
  void draw(const Tally& t, std::size_t running) {
    if (!tty_) return;
    const double minutes = std::chrono::duration<double>(Clock::now() - start_).count() / 60;
    const double rate = minutes > 0 ? t.done / minutes : 0;
    const std::size_t left = t.total - t.skipped - t.done;
    std::string eta = rate > 0 ? minutes_seconds(left / rate * 60) : "?";
    std::fprintf(stderr, "\r\033[Khquad: batch %zu/%zu done, %zu failed, %zu running, %.1f files/min, %s left",
                 t.skipped + t.done, t.total, t.failed + t.timeout + t.crashed, running, rate, eta.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void summary(const Tally& t, const std::string& results) {
    if (quiet_) return;
    if (drawn_) std::fprintf(stderr, "\r\033[K");
    const double s = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr,
                 "hquad: batch: %zu jobs: %zu ok, %zu failed, %zu timeout, %zu crashed, %zu up to date (skipped); "
                 "%s, %.1f files/min; results in %s\n",
                 t.total, t.ok, t.failed, t.timeout, t.crashed, t.skipped, minutes_seconds(s).c_str(),
                 s > 0 ? t.done / (s / 60) : 0.0, results.c_str());
  }

 private:
  bool quiet_, tty_, drawn_ = false;
  Clock::time_point start_;
};

int run_batch(const BatchArgs& a, const RemeshOptionSet& set) {
  if (!a.merge.empty()) {
    if (!a.inputs.empty() || !a.out_dir.empty() || !a.manifest.empty())
      throw UsageError("--merge DIR takes no inputs, --out or --manifest");
    return run_merge(a);
  }
  if (a.out_dir.empty()) throw UsageError("batch needs --out DIR");
  if (a.inputs.empty() && a.manifest.empty()) throw UsageError("batch needs INPUTS or --manifest FILE");
  if (set.spacing->count() > 0 && set.target_vertices->count() > 0)
    throw hquad::OptionError("give --spacing or --target-vertices, not both");
  std::size_t shard = 0, shards = 0;
  if (!a.shard.empty()) std::tie(shard, shards) = parse_shard(a.shard);
  const std::uint64_t max_memory = hb::parse_memory_size(a.max_memory);
  if (!(a.timeout >= 0)) throw hquad::OptionError("--timeout must be >= 0 seconds (0 = none)");

  hb::JobListOptions lo;
  lo.out_dir = a.out_dir;
  lo.manifest = a.manifest;
  const hquad::batch::OptionNames names = option_names(set);
  lo.option_names = names.options;
  lo.flag_names = names.flags;
  std::vector<hb::BatchJob> jobs = hb::collect_jobs(a.inputs, lo);
  if (shards > 0) jobs = hb::shard_jobs(jobs, shard, shards);

  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (!fs::is_directory(a.out_dir))
    throw hquad::api::OutputError(a.out_dir + ": cannot create the output folder" +
                                  (ec ? ": " + ec.message() : std::string()));
  // Per-shard scratch (reports and stderr of running jobs), so shards of
  // one array sharing DIR never touch each other's files.
  const std::string results = (fs::path(a.out_dir) / hb::results_name(shard, shards)).string();
  const fs::path scratch = fs::path(a.out_dir) / ".hquad-batch" / (shards ? hb::results_name(shard, shards) : "all");

  // Which jobs are up to date: an ok record with the same hash and the
  // output still there.
  const std::vector<hb::Record> previous = hb::read_results(results);
  std::map<std::string, const hb::Record*> last;
  for (const hb::Record& r : previous) last[r["output"].get<std::string>()] = &r;

  const std::vector<hb::OptionWord> global = given_options(set);
  // `hquad --threads N batch` bounds the whole batch, not each worker.
  const hb::WorkerPlan plan = hb::plan_workers(hb::usable_cores(), a.jobs);
  const std::size_t slots = plan.workers;
  const std::string threads = std::to_string(plan.threads_per_worker);
  std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || exe.empty()) exe = "/proc/self/exe";

  struct Pending {
    hb::BatchJob job;
    std::vector<std::string> argv;
    std::string hash, report, err;
    std::uintmax_t size = 0;  // of the input, 0 when unreadable
  };
  std::vector<Pending> todo;
  std::vector<hb::Record> records = previous;
  Tally tally;
  tally.total = jobs.size();
  for (const hb::BatchJob& j : jobs) {
    const std::vector<std::string> words = job_option_words(global, j);
    // A job writes one output: a list of values (remesh's "{}" outputs)
    // would fail every job alike, so it is refused before any runs.
    for (std::size_t i = 0; i + 1 < words.size(); ++i)
      if ((words[i] == "--spacing" || words[i] == "--target-vertices") && words[i + 1].find(',') != std::string::npos)
        throw hquad::OptionError(j.origin + ": " + words[i] + " " + words[i + 1] +
                                 ": a batch job takes one value (give one manifest line per value, each with its "
                                 "\"output\")");
    // A new hquad may make other outputs: its version is part of the hash.
    std::vector<std::string> hashed = {std::string("hquad ") + hquad::version(), "remesh", j.input, j.output};
    hashed.insert(hashed.end(), words.begin(), words.end());
    const std::string hash = hb::job_hash(hashed, job_files(j, words));
    const auto it = last.find(j.output);
    if (!a.force && it != last.end() && (*it->second)["status"] == "ok" && (*it->second)["hash"] == hash &&
        fs::exists(j.output)) {
      ++tally.skipped;
      continue;
    }
    if (fs::path(j.output).has_parent_path()) fs::create_directories(fs::path(j.output).parent_path(), ec);
    Pending p;
    p.job = j;
    p.hash = hash;
    p.size = fs::file_size(j.input, ec);
    if (ec) p.size = 0;
    const std::string id = std::to_string(todo.size());
    p.report = (scratch / (id + ".report.json")).string();
    p.err = (scratch / (id + ".stderr.txt")).string();
    p.argv = {exe, "--threads", threads, "remesh", j.input, j.output};
    p.argv.insert(p.argv.end(), words.begin(), words.end());
    p.argv.insert(p.argv.end(), {"--report", p.report, "-q"});
    todo.push_back(std::move(p));
  }

  // Made only now, so a job refused above leaves no scratch folder behind.
  fs::remove_all(scratch, ec);
  fs::create_directories(scratch, ec);
  if (!fs::is_directory(scratch)) throw hquad::api::OutputError(scratch.string() + ": cannot create it");
  {
    std::vector<std::string> outputs;
    for (const hb::BatchJob& j : jobs) outputs.push_back(j.output);
    remove_stale_temporaries(outputs);
  }
  // Largest inputs first: the pool then ends with short jobs instead of
  // one long job on one core while the others idle (the batch's wall time
  // stays near sum / slots + the longest job). Results do not depend on
  // the order: the file is sorted at the end.
  std::stable_sort(todo.begin(), todo.end(), [](const Pending& x, const Pending& y) { return x.size > y.size; });
  ProgressLine progress(a.quiet);
  if (!a.quiet)
    std::fprintf(stderr, "hquad: batch: %zu jobs to run, %zu up to date; %zu workers at once, %zu threads each\n",
                 todo.size(), tally.skipped, slots, plan.threads_per_worker);
  hb::PoolCallbacks cb;
  cb.spec = [&](std::size_t i) {
    hb::ProcessSpec s;
    s.argv = todo[i].argv;
    s.stderr_path = todo[i].err;
    // No OPENBLAS_NUM_THREADS / OMP_NUM_THREADS here: the BLAS thread count
    // changes the field's last bits (and so the output), and a worker must
    // write what `hquad remesh` run from the same shell writes.
    s.timeout_seconds = todo[i].job.timeout_seconds >= 0 ? todo[i].job.timeout_seconds : a.timeout;
    s.max_memory = max_memory;
    return s;
  };
  std::size_t running = 0;
  cb.done = [&](std::size_t i, const hb::ProcessOutcome& o) {
    const Pending& p = todo[i];
    hb::JobOutcome out;
    out.input = p.job.input;
    out.output = p.job.output;
    out.hash = p.hash;
    out.seconds = o.seconds;
    out.exit_code = o.exit_code;
    out.signal = o.signal;
    const std::string err = slurp(p.err);
    using K = hb::ProcessOutcome::Kind;
    if (o.kind == K::TimedOut) {
      out.status = hb::JobStatus::Timeout;
      char buf[64];
      std::snprintf(buf, sizeof buf, "timed out after %g s (--timeout)", cb.spec(i).timeout_seconds);
      out.error = buf;
      out.exit_code = -1;
    } else if (o.kind == K::Signaled) {
      out.status = hb::JobStatus::Crashed;
      out.error = std::string("killed by signal ") + std::to_string(o.signal) + " (" + strsignal(o.signal) + ")";
    } else if (o.exit_code == 0) {
      out.status = hb::JobStatus::Ok;
    } else {
      out.status = hb::JobStatus::Failed;
      out.error = o.exit_code == 127 && err.empty() ? "the worker could not be started: " + p.argv[0]
                                                    : error_line(err);
    }
    if (out.status == hb::JobStatus::Ok) {
      try {
        out.report = nlohmann::json::parse(slurp(p.report));
      } catch (const nlohmann::json::exception&) {
        out.report = nullptr;  // a job without its report still has its output
      }
    }
    std::error_code e2;
    fs::remove(p.report, e2);
    fs::remove(p.err, e2);
    const hb::Record r = hb::make_record(out);
    hb::append_record(results, r);
    records.push_back(r);
    ++tally.done;
    switch (out.status) {
      case hb::JobStatus::Ok: ++tally.ok; break;
      case hb::JobStatus::Failed: ++tally.failed; break;
      case hb::JobStatus::Timeout: ++tally.timeout; break;
      case hb::JobStatus::Crashed: ++tally.crashed; break;
    }
    progress.finished(tally, r, running > 0 ? running - 1 : 0);
  };
  cb.tick = [&](std::size_t n) {
    running = n;
    progress.draw(tally, n);
  };
  // Skipped jobs keep their records; outputs no longer in the job list are
  // kept too (the results file is a log of what DIR holds).
  hb::run_process_pool(todo.size(), slots, cb);
  hb::write_results(results, hb::latest_records(records));
  fs::remove_all(scratch, ec);
  fs::remove(scratch.parent_path(), ec);  // only when no other shard uses it
  progress.summary(tally, results);
  return tally.failed + tally.timeout + tally.crashed > 0 ? kBatchFailures : kOk;
}

}  // namespace

Subcommand add_batch(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  BatchArgs& a = *args;
  CLI::App* b = app.add_subcommand(
      "batch",
      "Remesh many files, each in its own worker process; results in DIR/results.jsonl, resumable, shardable");
  b->add_option("inputs", a.inputs, "Input meshes and folders (searched for .obj, .off, .ply, .stl)");
  b->add_option("--out", a.out_dir, "Output folder: outputs DIR/<name>.obj and DIR/results.jsonl");
  b->add_option("--manifest", a.manifest,
                "JSON Lines, one job a line: {\"input\": ..., \"output\": ..., \"target_vertices\": ..., ...}");
  b->add_option("--jobs,-j", a.jobs, "Worker processes at once (default: the cores this process may use, or hquad --threads T)");
  b->add_option("--timeout", a.timeout, "Kill a job after S seconds of wall time (default 0 = no limit)");
  b->add_option("--max-memory", a.max_memory, "Address-space limit per job: 2G, 512M, ... (default: none)");
  b->add_flag("--force", a.force, "Redo jobs that results.jsonl records as done");
  b->add_option("--shard", a.shard,
                "Run only jobs I, I+K, I+2K, ... of the sorted job list (0 <= I < K); results in "
                "results.shard-I-of-K.jsonl");
  b->add_option("--merge", a.merge, "Join DIR/results.shard-*-of-K.jsonl into DIR/results.jsonl and stop");
  b->add_flag("-q,--quiet", a.quiet, "No progress or summary on stderr");
  const RemeshOptionSet set = add_remesh_options(b, a.opt);
  return {b, [args, set] { return run_batch(*args, set); }};
}

}  // namespace hquad_cli
