#pragma once
// The remesh options of a viewer request, {"target_vertices": 3000,
// "conforming": true, ...}: the keys a batch manifest line takes (the CLI's
// long option names with '_' for '-'), parsed by the CLI's own remesh
// option parser, so the server spells out no option list of its own.
#include <nlohmann/json.hpp>

#include "hquad/api/remesh_runs.h"

namespace hquad_cli::server {

/// The request these options give: one run (a list of values is refused),
/// no output paths, constraint options (auto, diameter, auto_seed,
/// cluster_radius) in request.constraints. Options that name files on the
/// server or change how the mesh was loaded (constraints, field, weld,
/// strict) are refused: the constraints come in the request body, the mesh
/// was loaded already. Throws OptionError naming the key.
hquad::api::RemeshRequest remesh_request_from_json(const nlohmann::json& options);

}  // namespace hquad_cli::server
