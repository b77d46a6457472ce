#pragma once
// What the subcommands of the hquad program share: exit codes, the options
// every subcommand has, the progress printer and the error mapping. Each
// subcommand (info.cpp, field.cpp, constraints.cpp, remesh.cpp, batch.cpp) parses its
// options, calls the library's API layer (hquad/hquad.h) and prints.
#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hquad/hquad.h"

namespace hquad_cli {

/// The documented exit codes (docs/ERRORS.md).
enum ExitCode { kOk = 0, kUsage = 1, kBadInput = 2, kBadOptions = 3, kInternal = 4, kBatchFailures = 5 };

extern const char* const kExitCodesHelp;

/// A command line the parser accepted but that is still malformed, e.g. a
/// list item of --spacing that is not a number: exit 1, like CLI11's errors.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Options of every subcommand.
struct CommonArgs {
  std::string input;
  double weld = 1e-7;
  bool strict = false;
  bool json = false;
  bool quiet = false;
};

/// How constraints are chosen without a constraint file.
struct AutoArgs {
  bool auto_mode = false;     // --auto
  bool diameter = false;      // --diameter
  std::string seed;           // --auto-seed VERTEX or x,y,z
  double cluster_radius = 0;  // --cluster-radius R (model units; 0 = default)
};

void add_common(CLI::App* cmd, CommonArgs& a);

/// The load options of these common options.
hquad::api::LoadOptions load_options(const CommonArgs& a);
void add_auto(CLI::App* cmd, AutoArgs& a);

/// The constraint request of these options and constraint file (may be
/// empty; read now, so a typo there fails before the mesh is read).
hquad::api::ConstraintRequest constraint_request(const AutoArgs& a, const std::string& constraint_file);

/// Progress lines on stderr ("hquad: stage  1.234 s  detail"), or nothing
/// when quiet.
hquad::api::Progress stderr_progress(bool quiet);

/// Writes `content` to `path` atomically; OutputError when it cannot.
void write_output_file(const std::string& path, const std::string& content);

/// A comma-separated list of numbers ("0.01,0.02"), each item with the text
/// it was given as (the "{}" label). Throws UsageError naming `option` for an
/// item that is not a number; the range is the library's to check.
std::vector<hquad::api::RunValue> parse_number_list(const std::string& text, const char* option);

/// A subcommand: its CLI11 app (to test whether it was given) and its run.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
Subcommand add_info(CLI::App& app);
Subcommand add_field(CLI::App& app);
Subcommand add_constraints(CLI::App& app);
Subcommand add_remesh(CLI::App& app);
Subcommand add_batch(CLI::App& app);
Subcommand add_serve(CLI::App& app);

/// Runs `f`, mapping every error to its exit code and one stderr line:
/// "hquad: error: MESSAGE", or "hquad: internal error: MESSAGE" for exit 4.
int run_mapping_errors(const std::function<int()>& f);

/// The one line a usage error prints.
void print_usage_error(const std::string& message);

}  // namespace hquad_cli
