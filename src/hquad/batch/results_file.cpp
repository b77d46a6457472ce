// Results records: built from a job's outcome and its own report, appended
// line by line, compacted, merged across shards.
#include "hquad/batch/results_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "hquad/errors.h"
#include "hquad/io/write_mesh.h"

namespace hquad::batch {
namespace {

namespace fs = std::filesystem;

nlohmann::json report_key(const nlohmann::json& report, const char* key) {
  return report.is_object() && report.contains(key) ? report[key] : nlohmann::json();
}

nlohmann::json quad_fraction(const nlohmann::json& report) {
  if (!report.is_object()) return nullptr;
  // After --conforming the report's conforming step has its own figure.
  if (report.contains("conforming") && report["conforming"].contains("quad_fraction"))
    return report["conforming"]["quad_fraction"];
  if (!report.contains("faces") || !report.contains("faces_by_size")) return nullptr;
  const double faces = report["faces"].get<double>();
  const nlohmann::json& by = report["faces_by_size"];
  const double quads = by.contains("4") ? by["4"].get<double>() : 0.0;
  return faces > 0 ? nlohmann::json(quads / faces) : nlohmann::json(0.0);
}

std::string record_text(const Record& r) { return r.dump() + "\n"; }

}  // namespace

const char* status_name(JobStatus s) {
  switch (s) {
    case JobStatus::Ok: return "ok";
    case JobStatus::Failed: return "failed";
    case JobStatus::Timeout: return "timeout";
    case JobStatus::Crashed: return "crashed";
  }
  return "failed";
}

Record make_record(const JobOutcome& o) {
  Record r;
  r["input"] = o.input;
  r["output"] = o.output;
  r["status"] = status_name(o.status);
  r["exit_code"] = o.exit_code >= 0 ? Record(o.exit_code) : Record();
  r["signal"] = o.signal;
  r["error"] = o.error;
  r["vertices"] = report_key(o.report, "vertices");
  r["faces"] = report_key(o.report, "faces");
  r["quad_fraction"] = quad_fraction(o.report);
  r["stages"] = report_key(o.report, "stages");
  r["seconds"] = o.seconds;
  r["hash"] = o.hash;
  return r;
}

std::vector<Record> read_results(const std::string& path) {
  std::vector<Record> out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // cut short by a kill: not a record
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    try {
      Record r = Record::parse(line);
      if (r.is_object() && r.contains("output") && r["output"].is_string()) out.push_back(std::move(r));
    } catch (const nlohmann::json::exception&) {
      // A line written by something else: ignored, the job is redone.
    }
  }
  return out;
}

void append_record(const std::string& path, const Record& r) {
  const std::string line = record_text(r);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(path + ": cannot append to the results file: " + std::strerror(errno));
  const ssize_t n = ::write(fd, line.data(), line.size());
  const int err = errno;
  ::close(fd);
  if (n != static_cast<ssize_t>(line.size()))
    throw IoError(path + ": cannot append to the results file: " + std::strerror(n < 0 ? err : ENOSPC));
}

std::vector<Record> latest_records(const std::vector<Record>& records) {
  std::map<std::string, const Record*> last;
  for (const Record& r : records) last[r["output"].get<std::string>()] = &r;
  std::vector<Record> out;
  for (const auto& kv : last) out.push_back(*kv.second);
  std::stable_sort(out.begin(), out.end(), [](const Record& a, const Record& b) {
    const std::string ai = a.value("input", ""), bi = b.value("input", "");
    return ai != bi ? ai < bi : a["output"].get<std::string>() < b["output"].get<std::string>();
  });
  return out;
}

void write_results(const std::string& path, const std::vector<Record>& records) {
  std::string text;
  for (const Record& r : records) text += record_text(r);
  write_file_atomically(path, text);
}

std::string results_name(std::size_t index, std::size_t count) {
  if (count == 0) return "results.jsonl";
  return "results.shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".jsonl";
}

MergeResult merge_shards(const std::string& dir) {
  static const std::regex pattern(R"(results\.shard-(\d+)-of-(\d+)\.jsonl)");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw OptionError(dir + ": no such folder to merge");
  std::map<std::size_t, std::string> shards;
  std::size_t count = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, m, pattern)) continue;
    const std::size_t k = std::stoul(m[2].str()), i = std::stoul(m[1].str());
    if (count != 0 && k != count)
      throw OptionError(dir + ": shard files of different counts (" + std::to_string(count) + " and " +
                        std::to_string(k) + "); remove the stale ones");
    count = k;
    shards[i] = e.path().string();
  }
  if (shards.empty()) throw OptionError(dir + ": no results.shard-I-of-K.jsonl files to merge");
  for (std::size_t i = 0; i < count; ++i)
    if (!shards.count(i))
      throw OptionError(dir + ": " + results_name(i, count) + " is missing (did shard " + std::to_string(i) +
                        " run?)");
  MergeResult m;
  std::vector<Record> all;
  for (const auto& [i, path] : shards) {
    m.shards.push_back(path);
    std::vector<Record> r = read_results(path);
    all.insert(all.end(), r.begin(), r.end());
  }
  m.records = latest_records(all);
  return m;
}

}  // namespace hquad::batch
