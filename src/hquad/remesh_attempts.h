#pragma once
// The attempt loop of the pipeline on a mesh fine enough for the spacing:
// gradient, curvature, features, then rounds of spacing, tracing and
// extraction, each round corrected from the last (the vertex count,
// folded faces, a net that does not cut the surface into disks, a failure
// near a boundary loop), up to the bounds of RemeshOptions; then the
// post-processes. Internal to the pipeline (remesh.cpp), not part of the
// library's API.
#include <string>

#include "hquad/remesh.h"

namespace hquad::remesh_detail {

/// The output of the rounds for field `u` on `input` (whose mesh must be
/// fine enough for the spacing: remesh.cpp refines a coarse input first).
RemeshResult remesh_net(const PreparedMesh& input, VertexData<double> u, const RemeshOptions& options);

/// Adds `seconds` to `stage`'s entry of `r.stage_seconds` (appended when new).
void add_stage_seconds(RemeshResult& r, const std::string& stage, double seconds);

/// Counts an earlier run's rounds into `r`, a later run for the same output:
/// attempts, fold and boundary refinements, and every stage's seconds, so the
/// report covers both.
void add_rounds_of(RemeshResult& r, const RemeshResult& earlier);

}  // namespace hquad::remesh_detail
