#pragma once
// The deviation bound (RemeshOptions::max_deviation): rounds of the
// pipeline, each with a sizing field made finer around the input faces
// where the previous output strayed too far, until the two-sided distance
// holds. Internal to the pipeline (remesh.cpp), not part of the library's API.
#include <functional>

#include "hquad/remesh.h"

namespace hquad::remesh_detail {

/// Runs `once` (one remesh with the given options) first with `options` as
/// they are, then with a sizing field refined where the output misses the
/// bound, until it holds (the result's deviation fields and rounds set).
/// Throws OptionError naming the deviation reached when the vertex budget
/// or the rounds run out, and what `once` throws.
RemeshResult remesh_within_deviation(const PreparedMesh& input, const RemeshOptions& options,
                                     const std::function<RemeshResult(const RemeshOptions&)>& once);

}  // namespace hquad::remesh_detail
