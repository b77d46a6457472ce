#pragma once
// The checks of a remesh's options that every entry point of the pipeline
// makes before it works (and, for cancellation, between its stages).
// Internal to the pipeline, not part of the library's API: the library's
// check is check_remesh_options (remesh.h).
#include "hquad/remesh.h"

namespace hquad::remesh_detail {

/// Throws Cancelled when the caller asked to stop (RemeshOptions::cancelled).
void check_cancelled(const RemeshOptions& o);

/// Every option in its range and no two that contradict each other
/// (OptionError naming what to change).
void check_options(const RemeshOptions& o);

/// The sizing field checked against the mesh it is for.
void check_sizing(const TriMesh& m, const RemeshOptions& o);

}  // namespace hquad::remesh_detail
