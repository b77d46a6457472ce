#pragma once
// Which output vertices and edges carry an input feature chain. The
// extraction knows (a node on a chain, a dart along one); the post-passes
// that edit the polygon mesh keep it, so a crease stays a crease.
#include <array>
#include <vector>

#include "hquad/mesh/features.h"
#include "hquad/trace/surface_point.h"
#include "hquad/types.h"

namespace hquad {

struct OutputFeatures {
  /// Per output vertex: 0 off the features, 1 on a feature chain, 2 a feature corner.
  std::vector<char> vertices;
  /// Output edges that follow a feature chain, as vertex pairs (each once, either order).
  std::vector<std::array<Index, 2>> chain_edges;

  bool empty() const { return chain_edges.empty(); }
};

/// Per vertex at `points`: 2 at a corner of `skeleton`, 1 elsewhere on one of
/// its chains, else 0 (for a mesh whose chain edges are no longer known).
std::vector<char> feature_marks(const TriMesh& mesh, const FeatureSkeleton& skeleton,
                                const std::vector<SurfacePoint>& points);

/// Sorts the chain edges, each as (low, high), without loops and repeats.
void tidy_features(OutputFeatures& f);

}  // namespace hquad
