#pragma once
// The report layer: results to the JSON objects `--report` and every
// subcommand's `--json` print, and to the one-line summaries of the progress
// lines. The only place JSON is made; the CLI, the server and the Python
// module all call these, so the keys are the same everywhere.
//
// Adding a field to a result struct that reports show takes one line here:
// a row in that struct's table in report.cpp (the repair counts, the face
// repair, the conforming step, the chain pass) or one key in the function
// that builds its object.
#include <nlohmann/json.hpp>
#include <string>

#include "hquad/api/constraints.h"
#include "hquad/api/field.h"
#include "hquad/api/load.h"
#include "hquad/api/remesh_runs.h"

namespace hquad::api {

using Json = nlohmann::json;

/// "3 vertices welded, 1 degenerate faces removed" or "no repairs needed".
std::string repairs_summary(const RepairReport& repairs);

/// The progress line after a remesh: "output: 5171 vertices, 5110 faces
/// (96.8% quads), 410 irregular of 4990 interior vertices", then how many
/// small parts are minimal meshes and how many have a spacing of their own
/// (when any).
std::string remesh_summary(const RemeshResult& result);

/// A run asked for a target count (`options`: the run's) below
/// result.vertex_floor, which no output can meet.
bool below_vertex_floor(const RemeshResult& result, const RemeshOptions& options);

/// The warning for such a run (naming the target, the floor, the input's
/// `components` and the count written); empty when the target is not below
/// the floor.
std::string vertex_floor_warning(const RemeshResult& result, const RemeshOptions& options, std::size_t components);

/// {"welded": ..., "degenerate_faces": ..., ...}: every count of RepairReport.
Json repairs_report(const RepairReport& repairs);

/// `hquad info --json`: file, input and prepared counts, components,
/// boundary loops, Euler characteristic, genus, area, diagonal, repairs and
/// per_component.
Json mesh_report(const LoadedMesh& mesh);

/// The `auto_constraints` object: seeds, maxima (vertex, value), raw_maxima,
/// cluster_radius.
Json auto_constraints_report(const AutoConstraintSummary& summary);

/// `hquad field --json`: mesh_report plus weights, constraint_method (and
/// auto_constraints), critical point counts, morse_ok, solve_seconds and
/// `output` when one was written (empty: none). With the mean-value fallback
/// also weights_used and spurious_cotan_extrema.
Json field_report(const LoadedMesh& mesh, const ChosenConstraints& constraints, const FieldOptions& options,
                  const FieldResult& field, const std::string& output);

/// `hquad constraints --json`: output, constraint_method, points (and
/// auto_constraints).
Json constraints_report(const std::string& output, const ChosenConstraints& constraints, std::size_t points);

/// The `--report` object of run `k` of a remesh: input, output, options,
/// stages (seconds), counts, topology, features, repairs, repair (and
/// conforming, with options.conforming).
Json remesh_report(const LoadedMesh& mesh, const RemeshRequest& request, const RemeshRunsResult& result,
                   std::size_t k);

/// remesh_report of the only run, or {"runs": [...]} of several.
Json remesh_reports(const LoadedMesh& mesh, const RemeshRequest& request, const RemeshRunsResult& result);

}  // namespace hquad::api
