#include "hquad/extract/output_features.h"

#include <algorithm>

#include "hquad/extract/face_edits.h"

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

void rename_feature_vertex(OutputFeatures& f, Index from, Index to) {
  for (auto& e : f.chain_edges)
    for (Index& v : e)
      if (v == from) v = to;
  tidy_features(f);
  if (from < f.vertices.size() && to < f.vertices.size()) f.vertices[to] = std::max(f.vertices[to], f.vertices[from]);
}

void renumber_features(OutputFeatures& f, const std::vector<Index>& id, std::size_t new_count) {
  f.vertices = face_edits::renumbered(f.vertices, id, new_count);
  std::vector<std::array<Index, 2>> edges;
  for (const auto& e : f.chain_edges)
    if (e[0] < id.size() && e[1] < id.size() && id[e[0]] != kInvalid && id[e[1]] != kInvalid)
      edges.push_back({id[e[0]], id[e[1]]});
  f.chain_edges = std::move(edges);
  tidy_features(f);
}

}  // namespace hquad
