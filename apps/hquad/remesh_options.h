#pragma once
// The options of a remesh that `hquad remesh` and `hquad batch` share: both
// register them from here, so a new remesh option is one line and batch
// passes it to its workers without knowing it.
#include <CLI/CLI.hpp>

#include <string>
#include <utility>
#include <vector>

#include "cli.h"
#include "hquad/batch/option_words.h"
#include "hquad/symmetry/symmetry_plane.h"

namespace hquad_cli {

/// Everything that chooses how one mesh is remeshed (not where it goes).
struct RemeshOptionArgs {
  AutoArgs autoc;
  double weld = 1e-7;
  bool strict = false;
  std::string constraints;
  std::string weights = "cotan";
  std::string field;
  std::string spacing;                   // one value or a comma-separated list
  std::string target_vertices = "5000";  // likewise
  double alpha = 1;
  double tau = 0.5;
  double feature_angle = 40;
  bool no_features = false;
  bool conforming = false;
  bool triangulate = false;
  bool quads_only = false;
  std::string quads_method;  // split (every face split; the default) or pair (triangles paired by strips)
  bool keep_t_junctions = false;
  std::string symmetry;        // x, y, z or a list x,y
  std::string symmetry_plane;  // nx,ny,nz,d
  double symmetry_tolerance = 1e-3;
  std::string sizing;  // a sizing file (PLY with property h, or one number per input vertex)
  double sizing_scale = 1;
  double max_deviation = 0;       // fraction of the bounding-box diagonal; 0 = no bound
  std::size_t max_vertices = 0;   // 0 = 10 x the target
};

/// The symmetry options of `a` for a RemeshRequest. Throws OptionError.
hquad::SymmetryOptions symmetry_options(const RemeshOptionArgs& a);

/// The registered options, to tell which were given and to pass them on.
struct RemeshOptionSet {
  std::vector<CLI::Option*> all;
  CLI::Option* spacing = nullptr;
  CLI::Option* target_vertices = nullptr;
};

/// Registers --weld, --strict, -c, --spacing, --target-vertices, --field, --alpha,
/// --tau, --weights, --feature-angle, --no-features, --conforming,
/// --keep-t-junctions, --triangulate, --quads-only, --symmetry, --symmetry-plane,
/// --symmetry-tolerance, --sizing, --sizing-scale, --max-deviation, --max-vertices and the
/// automatic-constraint options
/// on `cmd`, storing into `a` (which must outlive the parse).
RemeshOptionSet add_remesh_options(CLI::App* cmd, RemeshOptionArgs& a);

/// The given options of `set` as (name, value) pairs: {"--alpha", "0.5"},
/// {"--conforming", ""} for a flag; in registration order, each value as it
/// was typed.
std::vector<std::pair<std::string, std::string>> given_options(const RemeshOptionSet& set);

/// The names of `set`'s options for JSON keys (batch manifests, the
/// server's remesh options): long names, and which are flags.
hquad::batch::OptionNames option_names(const RemeshOptionSet& set);

/// The remesh request these options give (no output or report paths): the
/// options, the values of --spacing or --target-vertices (whichever was
/// given; `spacing_given` and `target_given` say which, both is an
/// OptionError), the field file, the weld and the constraint options with
/// the file's name (not read yet). Throws UsageError for a value list item
/// that is not a number.
hquad::api::RemeshRequest remesh_request_of(const RemeshOptionArgs& a, bool spacing_given, bool target_given);

}  // namespace hquad_cli
