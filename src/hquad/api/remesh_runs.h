#pragma once
// Remesh, once or for a list of spacings or target vertex counts from one
// field solve, writing every output (and report) or none: all runs are
// computed first, their files staged, and renamed into place together at
// the end, so a failure on a later value leaves no output of an earlier one
// and an existing OUT survives a failed run.
#include <string>
#include <vector>

#include "hquad/api/constraints.h"
#include "hquad/api/load.h"
#include "hquad/api/progress.h"
#include "hquad/api/symmetric_remesh.h"
#include "hquad/remesh.h"

namespace hquad::api {

/// Which option a list of values varies.
enum class RunParameter { Spacing, TargetVertices };

/// One value of the list and its label, the text that replaces "{}" in the
/// output and report paths ("0.01", "2000"). An empty label is made from
/// the value.
struct RunValue {
  double value = 0;
  std::string label;
};

/// Everything one `hquad remesh` does.
struct RemeshRequest {
  /// Output mesh path (.obj, .off, .ply, .gltf, .glb). With several values it needs a
  /// "{}", replaced by each value's label.
  std::string output;
  /// JSON report path; empty = none. With several values: with "{}" one
  /// report per run, without it one {"runs": [...]}.
  std::string report;
  /// Options of every run; `spacing` / `target_vertices` are set per value.
  RemeshOptions options;
  /// What `values` gives. Spacing: the report's options.spacing is the
  /// value and target_vertices null; TargetVertices: the other way round.
  RunParameter vary = RunParameter::TargetVertices;
  /// One run per value; empty = one run with `options` as they are.
  std::vector<RunValue> values;
  /// How constraints are chosen (ignored with field_file).
  ConstraintRequest constraints;
  /// A field written by `hquad field -o` for this mesh, used instead of
  /// solving; empty = solve.
  std::string field_file;
  /// A field given in memory, one value per prepared-mesh vertex (see
  /// field_from_input), used instead of solving; empty = solve. Not with
  /// field_file or constraints options.
  VertexData<double> field_values;
  /// Mirror symmetry (`--symmetry`, `--symmetry-plane`): each run remeshes
  /// the part on the kept side of the planes and mirrors it back
  /// (symmetric_remesh.h). Not with field_file or field_values (the field
  /// is solved on the part). Default off.
  SymmetryOptions symmetry;
  /// A sizing file (io/read_sizing.h: a PLY of the input with vertex
  /// property h, or one number per input vertex), read once the mesh is;
  /// empty = none. With a target count (`values` or options.target_vertices
  /// > 0) the field is scaled to it; with options.target_vertices 0 and no
  /// values it is used as given. Not with a spacing.
  std::string sizing_file;
  /// The same in memory: one value per input vertex (input order); empty =
  /// none. Not with sizing_file.
  std::vector<double> sizing_values;
  /// Multiplies the sizing field (finite, > 0; default 1).
  double sizing_scale = 1;
  /// The weld the mesh was loaded with (the report gives it).
  double weld = LoadOptions().weld;
};

/// One run of a request, as planned before any work.
struct PlannedRun {
  std::string label;
  std::string output;  ///< path with the label filled in
  std::string report;  ///< its own report path, empty when none (or when it goes to the combined report)
  RemeshOptions options;
};

/// The --quads-only method named `name`: "split" or "pair"; "" is the
/// default (split). A method given without quads_only is an OptionError, not
/// an option silently ignored; so is an unknown name.
RemeshOptions::QuadsMethod parse_quads_method(const std::string& name, bool quads_only);

/// The name parse_quads_method reads for `method` (reports, help).
const char* quads_method_name(RemeshOptions::QuadsMethod method);

/// Checks the request and expands it into runs, before the mesh is read:
/// values (positive spacings; whole target counts in [4, 1e8]), the "{}"
/// a list needs, every output and report path (writable, a mesh extension),
/// and constraints options next to a field file. Throws OptionError or
/// OutputError.
std::vector<PlannedRun> plan_runs(const RemeshRequest& request);

/// plan_runs for runs kept in memory (compute_runs): the same checks of the
/// values and of constraints options next to a given field, and no output
/// paths: request.output and request.report must be empty (OptionError).
std::vector<PlannedRun> plan_memory_runs(const RemeshRequest& request);

/// The request's sizing field (file or values, times sizing_scale) on the
/// prepared mesh's vertices (each takes the value of the input vertex it
/// came from); empty when the request has none. Throws OptionError for a
/// bad file or values (read_sizing) or a bad scale.
VertexData<double> request_sizing(const LoadedMesh& mesh, const RemeshRequest& request);

struct RemeshRunRecord {
  PlannedRun run;
  RemeshResult result;
  double write_seconds = 0;  ///< serialising and staging the output mesh
};

struct RemeshRunsResult {
  ChosenConstraints constraints;  ///< method FieldFile with a field file
  RemeshField field;              ///< the one field every run used
  std::vector<RemeshRunRecord> runs;
  /// With symmetry: the planes and the input's mirror distances; the field
  /// and constraints above are then those of the part (constraints' summary
  /// in input numbering).
  bool symmetric = false;
  SymmetryReport symmetry;
};

/// Computes every planned run on `mesh`, then writes every output and report
/// at once (nothing is written if any run fails). Progress: the
/// constraints' note and stage, "field", each run's stages and "write".
/// Throws what plan_runs, choose_constraints, read_field_for and remesh
/// throw, and OutputError when a file cannot be written.
RemeshRunsResult remesh_runs(const LoadedMesh& mesh, const RemeshRequest& request,
                             const std::vector<PlannedRun>& plan, const Progress& progress = {});

/// The runs of remesh_runs, kept in memory and nothing written (for front
/// ends that hand the meshes on, such as the Python module). Progress as
/// remesh_runs without "write"; write_seconds stay 0. Throws what
/// remesh_runs throws but OutputError, and OptionError for field_values of
/// the wrong size or not finite (and so for sizing_values).
RemeshRunsResult compute_runs(const LoadedMesh& mesh, const RemeshRequest& request,
                              const std::vector<PlannedRun>& plan, const Progress& progress = {});

}  // namespace hquad::api
