// Shared by the subcommands: options, progress printing, output writing and
// the mapping of errors to exit codes (docs/ERRORS.md).
#include "cli.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <sstream>

namespace hquad_cli {

const char* const kExitCodesHelp =
    "Exit codes: 0 success; 1 usage error; 2 bad input file (unreadable, malformed, non-orientable,\n"
    "non-manifold with --strict); 3 bad constraints or options (including an unwritable output path);\n"
    "4 internal failure; 5 (batch) finished, but some jobs failed (see DIR/results.jsonl).";

void add_common(CLI::App* cmd, CommonArgs& a) {
  cmd->add_option("input", a.input, "Input mesh (.obj, .off, .ply, .stl, .gltf, .glb)")->required();
  cmd->add_option("--weld", a.weld,
                  "Merge vertices closer than this fraction of the bounding-box diagonal (0 = off)")
      ->capture_default_str();
  cmd->add_flag("--strict", a.strict,
                "Refuse non-manifold edges (exit 2) instead of cutting them into manifold sheets");
  cmd->add_flag("--json", a.json, "Print one JSON object on stdout instead of text");
  cmd->add_flag("-q,--quiet", a.quiet, "No progress output on stderr");
}

hquad::api::LoadOptions load_options(const CommonArgs& a) {
  hquad::api::LoadOptions lo;
  lo.weld = a.weld;
  lo.strict = a.strict;
  return lo;
}

void add_auto(CLI::App* cmd, AutoArgs& a) {
  cmd->add_flag("--auto", a.auto_mode,
                "Automatic constraints (paper 7.1; the default without -c): maxima of a Poisson field, "
                "clustered, and a seed as minimum");
  cmd->add_flag("--diameter", a.diameter, "A minimum and a maximum at the ends of each component's diameter");
  cmd->add_option("--auto-seed", a.seed, "Seed of the Poisson field: an input vertex index (0-based) or x,y,z");
  cmd->add_option("--cluster-radius", a.cluster_radius,
                  "Maxima closer than this (model units) merge (default 5 h for remesh, 5% of the diagonal for field)");
}

hquad::api::ConstraintRequest constraint_request(const AutoArgs& a, const std::string& constraint_file) {
  hquad::api::ConstraintRequest r;
  hquad::api::read_constraint_file(r, constraint_file);
  r.auto_mode = a.auto_mode;
  r.diameter = a.diameter;
  r.auto_seed = a.seed;
  r.cluster_radius = a.cluster_radius;
  return r;
}

hquad::api::Progress stderr_progress(bool quiet) {
  hquad::api::Progress p;
  if (quiet) return p;
  p.stage = [](const std::string& name, double seconds, const std::string& detail) {
    std::fprintf(stderr, "hquad: %-10s %8.3f s%s%s\n", name.c_str(), seconds, detail.empty() ? "" : "  ",
                 detail.c_str());
  };
  p.note = [](const std::string& text) { std::fprintf(stderr, "hquad: %s\n", text.c_str()); };
  return p;
}

void write_output_file(const std::string& path, const std::string& content) {
  try {
    hquad::write_file_atomically(path, content);
  } catch (const hquad::IoError& e) {
    throw hquad::api::OutputError(e.what());
  }
}

std::vector<hquad::api::RunValue> parse_number_list(const std::string& text, const char* option) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) items.push_back(part);
  if (text.empty() || text.back() == ',') items.push_back("");
  std::vector<hquad::api::RunValue> out;
  for (const std::string& item : items) {
    // strtod takes "nan", "inf" and overflows to inf: numbers, refused later
    // by the library's range check (exit 3) rather than here (exit 1).
    char* end = nullptr;
    const double x = item.empty() || std::isspace(static_cast<unsigned char>(item[0]))
                         ? 0.0
                         : std::strtod(item.c_str(), &end);
    if (!end || end != item.c_str() + item.size())
      throw UsageError(std::string(option) + ": '" + item + "' is not a number");
    out.push_back({x, item});
  }
  return out;
}

namespace {

// One line, whatever the message holds.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

int fail(int code, const std::string& message) {
  if (code == kInternal) {
    std::string m = message;
    // HQUAD_ASSERT's messages begin with it already.
    const std::string prefix = "internal error: ";
    if (m.compare(0, prefix.size(), prefix) == 0) m.erase(0, prefix.size());
    std::cerr << "hquad: internal error: " << one_line(m) << "\n";
  } else {
    std::cerr << "hquad: error: " << one_line(message) << "\n";
  }
  return code;
}

}  // namespace

void print_usage_error(const std::string& message) {
  std::cerr << "hquad: error: " << one_line(message) << " (run 'hquad --help' for usage)\n";
}

int run_mapping_errors(const std::function<int()>& f) {
  try {
    return f();
  } catch (const UsageError& e) {
    print_usage_error(e.what());
    return kUsage;
  } catch (const hquad::InputError& e) {
    return fail(kBadInput, e.what());
  } catch (const hquad::TopologyError& e) {
    return fail(kBadInput, e.what());
  } catch (const hquad::IoError& e) {  // on reading; output failures are OutputError
    return fail(kBadInput, e.what());
  } catch (const hquad::ConstraintError& e) {
    return fail(kBadOptions, e.what());
  } catch (const hquad::OptionError& e) {
    return fail(kBadOptions, e.what());
  } catch (const hquad::api::OutputError& e) {
    return fail(kBadOptions, e.what());
  } catch (const hquad::Error& e) {  // SolverError, InternalError
    return fail(kInternal, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kInternal, "out of memory");
  } catch (const std::exception& e) {
    return fail(kInternal, e.what());
  }
}

}  // namespace hquad_cli
