#include "hquad/postprocess/feature_edits.h"

#include <algorithm>

#include "hquad/postprocess/face_edits.h"

namespace hquad {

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
