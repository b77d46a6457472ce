#pragma once
// results.jsonl: one JSON object a line per finished job, appended as jobs
// finish (readable while the batch runs), compacted and sorted at the end,
// and the join of shard files.
//
// A record: input, output, status (ok, failed, timeout, crashed),
// exit_code (null when killed by a signal), signal, error (the job's one-line
// error, "" when ok), vertices, faces, quad_fraction, stages (name to
// seconds; these four from the job's own --report, null without one),
// seconds (wall time), hash (job_hash).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hquad::batch {

using Record = nlohmann::ordered_json;

enum class JobStatus { Ok, Failed, Timeout, Crashed };
const char* status_name(JobStatus s);

/// What one worker process did.
struct JobOutcome {
  std::string input, output, hash;
  JobStatus status = JobStatus::Failed;
  int exit_code = -1;     ///< when it exited, else -1
  int signal = 0;         ///< the signal that ended it, 0 if none
  std::string error;      ///< one line; empty when ok
  double seconds = 0;     ///< wall time
  nlohmann::json report;  ///< the job's --report object (null if none)
};

/// The record of `o`. vertices, faces and stages are copied from the
/// report; quad_fraction is faces_by_size["4"] / faces (or the conforming
/// step's own, after --conforming).
Record make_record(const JobOutcome& o);

/// The records of a results file, in file order; a missing file has none.
/// A last line without its newline (a batch killed while writing it) and
/// lines that are not JSON objects with an "output" are skipped.
std::vector<Record> read_results(const std::string& path);

/// Appends one line and flushes it to the kernel (write(2) of the whole line
/// with O_APPEND), so readers and a killed batch see whole lines. Throws
/// IoError when it cannot.
void append_record(const std::string& path, const Record& r);

/// The last record of each output, sorted by input then output: the
/// content of a finished results file, the same whatever order jobs ended.
std::vector<Record> latest_records(const std::vector<Record>& records);

/// Writes `records` one a line, atomically. Throws IoError.
void write_results(const std::string& path, const std::vector<Record>& records);

/// "results.jsonl" (count 0) or "results.shard-I-of-K.jsonl".
std::string results_name(std::size_t index, std::size_t count);

struct MergeResult {
  std::vector<Record> records;      ///< latest_records of every shard
  std::vector<std::string> shards;  ///< shard files read, sorted
};

/// Joins the shard files of `dir` (results.shard-I-of-K.jsonl) into one
/// record list. Throws OptionError when there are none, when they disagree
/// on K, or when one of the K is missing (naming it).
MergeResult merge_shards(const std::string& dir);

}  // namespace hquad::batch
