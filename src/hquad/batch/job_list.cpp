// Job list: files, folders and manifest lines to sorted jobs.
#include "hquad/batch/job_list.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "hquad/errors.h"

namespace hquad::batch {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_mesh_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  const auto& exts = mesh_extensions();
  return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

// Whether `p` lies in `dir` (both made absolute and normal, so "out/../out"
// and "./out" compare equal).
bool is_below(const fs::path& p, const fs::path& dir) {
  const fs::path a = fs::weakly_canonical(fs::absolute(p));
  const fs::path d = fs::weakly_canonical(fs::absolute(dir));
  auto ai = a.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++ai) {
    if (di->empty()) continue;  // trailing separator
    if (ai == a.end() || *ai != *di) return false;
  }
  return true;
}

std::string output_for(const fs::path& relative, const JobListOptions& o) {
  fs::path out = fs::path(o.out_dir) / relative;
  out.replace_extension(o.output_extension);
  return out.lexically_normal().string();
}

std::string manifest_path(const fs::path& manifest_dir, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? p : (manifest_dir / path).lexically_normal().string();
}

std::vector<BatchJob> manifest_jobs(const JobListOptions& o) {
  std::ifstream in(o.manifest, std::ios::binary);
  if (!in) throw OptionError(o.manifest + ": cannot read the manifest");
  const fs::path dir = fs::path(o.manifest).parent_path();
  std::vector<BatchJob> jobs;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines separate nothing
    const std::string where = o.manifest + ":" + std::to_string(n);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw OptionError(where + ": not a JSON object (" + std::string(e.what()) + ")");
    }
    if (!j.is_object()) throw OptionError(where + ": not a JSON object");
    if (!j.contains("input") || !j["input"].is_string())
      throw OptionError(where + ": needs \"input\" (the mesh path, a string)");
    BatchJob job;
    job.origin = where;
    job.input = manifest_path(dir, j["input"].get<std::string>());
    for (const auto& [key, value] : j.items()) {
      if (key == "input") continue;
      if (key == "output") {
        if (!value.is_string()) throw OptionError(where + ": 'output' must be a string");
        const fs::path out(value.get<std::string>());
        job.output = out.is_absolute() ? out.string() : (fs::path(o.out_dir) / out).lexically_normal().string();
        continue;
      }
      if (key == "timeout") {
        if (!value.is_number() || value.get<double>() < 0)
          throw OptionError(where + ": 'timeout' must be a number of seconds >= 0");
        job.timeout_seconds = value.get<double>();
        continue;
      }
      // Manifest keys are option names with '_' for '-': target_vertices.
      OptionWord word = json_option_word(
          key, value, {o.option_names, o.flag_names}, where,
          "(keys: input, output, timeout and the remesh options, e.g. target_vertices)");
      const std::string name = word.first.substr(2);
      if (std::find(o.path_options.begin(), o.path_options.end(), name) != o.path_options.end() &&
          !word.second.empty())
        word.second = manifest_path(dir, word.second);
      job.overrides.push_back(std::move(word));
    }
    if (job.output.empty()) job.output = output_for(fs::path(job.input).filename(), o);
    jobs.push_back(std::move(job));
  }
  return jobs;
}

}  // namespace

const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> exts = {".obj", ".off", ".ply", ".stl"};
  return exts;
}

std::vector<BatchJob> collect_jobs(const std::vector<std::string>& inputs, const JobListOptions& o) {
  std::vector<BatchJob> jobs;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const fs::file_status st = fs::status(in, ec);
    if (fs::is_directory(st)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(in, fs::directory_options::skip_permission_denied, ec);
           !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path& p = it->path();
        if (it->is_regular_file() && is_mesh_file(p) && p.filename().string()[0] != '.' &&
            !is_below(p, o.out_dir))
          found.push_back(p);
      }
      if (found.empty())
        throw OptionError(in + ": no mesh files (.obj, .off, .ply, .stl) in this folder or below it");
      for (const fs::path& p : found) {
        BatchJob job;
        job.input = p.lexically_normal().string();
        job.output = output_for(p.lexically_relative(in), o);
        job.origin = job.input;
        jobs.push_back(std::move(job));
      }
    } else if (fs::exists(st)) {
      BatchJob job;
      job.input = fs::path(in).lexically_normal().string();
      job.output = output_for(fs::path(in).filename(), o);
      job.origin = in;
      jobs.push_back(std::move(job));
    } else {
      throw OptionError(in + ": no such file or folder");
    }
  }
  if (!o.manifest.empty()) {
    std::vector<BatchJob> m = manifest_jobs(o);
    jobs.insert(jobs.end(), std::make_move_iterator(m.begin()), std::make_move_iterator(m.end()));
  }
  std::stable_sort(jobs.begin(), jobs.end(), [](const BatchJob& a, const BatchJob& b) {
    return a.input != b.input ? a.input < b.input : a.output < b.output;
  });
  std::map<std::string, const BatchJob*> by_output;
  for (const BatchJob& j : jobs) {
    const std::string key = fs::weakly_canonical(fs::absolute(j.output)).string();
    auto [it, fresh] = by_output.emplace(key, &j);
    if (!fresh)
      throw OptionError("two jobs write " + j.output + ": " + it->second->origin + " and " + j.origin +
                        " (give one of them an \"output\" in a manifest)");
  }
  return jobs;
}

std::vector<BatchJob> shard_jobs(const std::vector<BatchJob>& jobs, std::size_t index, std::size_t count) {
  if (count == 0 || index >= count)
    throw OptionError("--shard I/K needs 0 <= I < K (shards are numbered from 0, as Slurm array tasks are)");
  std::vector<BatchJob> out;
  for (std::size_t i = index; i < jobs.size(); i += count) out.push_back(jobs[i]);
  return out;
}

}  // namespace hquad::batch
