#pragma once
// How the passes that edit the polygon mesh keep OutputFeatures in step with
// it: a collapse renames a vertex, a compaction renumbers them all. Apart
// from the extraction's OutputFeatures because these follow the face edits
// (face_edits), which the extraction does not use.
#include <vector>

#include "hquad/extract/output_features.h"
#include "hquad/types.h"

namespace hquad {

/// Renames vertex `from` to `to` in `f` (after a collapse) and drops the chain
/// edges that leaves as loops or repeats.
void rename_feature_vertex(OutputFeatures& f, Index from, Index to);

/// Renumbers after vertices were removed: `id[v]` is the new index of v, or
/// kInvalid; edges with a removed end are dropped.
void renumber_features(OutputFeatures& f, const std::vector<Index>& id, std::size_t new_count);

}  // namespace hquad
