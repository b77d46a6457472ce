#pragma once
// The job list of a batch: inputs given as files, folders (searched for the
// mesh formats hquad reads) or a manifest (JSON Lines, one job a line with
// `input` and optional per-job options), each with the output path it
// writes, sorted so every machine of a sharded batch sees the same order.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "hquad/batch/option_words.h"

namespace hquad::batch {


/// One remesh to run.
struct BatchJob {
  std::string input;   ///< the input mesh path
  std::string output;  ///< the output mesh path (inside the batch's output folder unless a manifest says otherwise)
  /// Options of this job that replace the batch-wide option of the same
  /// name (a manifest line's keys other than input, output and timeout).
  std::vector<OptionWord> overrides;
  /// Per-job timeout in seconds from the manifest; < 0 = the batch's.
  double timeout_seconds = -1;
  std::string origin;  ///< "manifest.jsonl:3" or the input as given, for messages
};

struct JobListOptions {
  /// The batch's output folder: outputs of files and folders go here, a
  /// manifest's relative `output` is taken from here, and files below it
  /// are never inputs (a rerun must not remesh its own outputs).
  std::string out_dir;
  /// Manifest file (JSON Lines); empty = none. Relative `input`,
  /// `constraints`, `field` and `sizing` paths are taken from the manifest's folder.
  std::string manifest;
  /// Long names (without "--") of the options a manifest line may set, and
  /// which of them are flags (true/false values).
  std::vector<std::string> option_names;
  std::vector<std::string> flag_names;
  /// Option names whose values are paths (relative to the manifest).
  std::vector<std::string> path_options = {"constraints", "field", "sizing"};
  /// Extension of the outputs named after their input.
  std::string output_extension = ".obj";
};

/// The mesh extensions a folder is searched for (lower case, with the dot).
const std::vector<std::string>& mesh_extensions();

/// Jobs of `inputs` (files and folders, searched recursively, in that
/// order) and of the manifest, sorted by input then output. A file is
/// written to out_dir/<name>.obj, a file found in a folder to
/// out_dir/<path inside the folder>.obj. Throws OptionError for an input
/// that does not exist, a folder without meshes, a malformed manifest line
/// (naming file and line), an unknown manifest key, or two jobs writing the
/// same output.
std::vector<BatchJob> collect_jobs(const std::vector<std::string>& inputs, const JobListOptions& options);

/// Shard `index` of `count`: the jobs whose position in `jobs` is index
/// modulo count. Throws OptionError unless 0 <= index < count.
std::vector<BatchJob> shard_jobs(const std::vector<BatchJob>& jobs, std::size_t index, std::size_t count);

}  // namespace hquad::batch
