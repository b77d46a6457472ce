#include "hquad/extract/output_features.h"

#include <algorithm>

namespace hquad {

std::vector<char> feature_marks(const TriMesh& mesh, const FeatureSkeleton& skeleton,
                                const std::vector<SurfacePoint>& points) {
  std::vector<char> out(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SurfacePoint& p = points[i];
    if (p.kind == SurfacePoint::Kind::Vertex && p.element < mesh.num_vertices()) {
      if (std::binary_search(skeleton.corners.begin(), skeleton.corners.end(), p.element)) out[i] = 2;
      else if (p.element < skeleton.vertex_chain.size() && skeleton.vertex_chain[p.element] != kInvalid) out[i] = 1;
    } else if (p.kind == SurfacePoint::Kind::Edge && p.element < skeleton.feature_halfedge.size() &&
               skeleton.feature_halfedge[p.element]) {
      out[i] = 1;
    }
  }
  return out;
}

void tidy_features(OutputFeatures& f) {
  auto& edges = f.chain_edges;
  for (auto& e : edges)
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  edges.erase(std::remove_if(edges.begin(), edges.end(), [](const auto& e) { return e[0] == e[1]; }), edges.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

}  // namespace hquad
