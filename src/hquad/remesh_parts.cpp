#include "hquad/remesh_parts.h"

#include <algorithm>
#include <cmath>

#include "hquad/keep_input_components.h"
#include "hquad/minimal_part_mesh.h"

namespace hquad::remesh_detail {

const std::vector<Triangle>& MinimalPartMeshes::get(Index c, double vertices, Index fewest, bool relax) {
  MinimalPartOptions mo;
  mo.target_vertices = Index(std::clamp(std::round(vertices), double(std::max<Index>(4, fewest)), 1e9));
  // Fewer than min_vertices only for a share of a small target, which the
  // collapses should reach (min_vertices stay as they were).
  mo.relax_turn = relax || mo.target_vertices < min_vertices_;
  const Key key{c, mo.target_vertices, mo.relax_turn};
  auto it = meshes_.find(key);
  if (it == meshes_.end()) it = meshes_.emplace(key, minimal_part_mesh(m_, c, mo)).first;
  return it->second;
}

namespace {

std::size_t used_vertices(const std::vector<Triangle>& tris) {
  std::vector<Index> v;
  for (const Triangle& t : tris) v.insert(v.end(), t.begin(), t.end());
  std::sort(v.begin(), v.end());
  return std::size_t(std::unique(v.begin(), v.end()) - v.begin());
}

}  // namespace

std::size_t substitute_parts(const TriMesh& m, const std::vector<char>& replace,
                             const std::vector<std::vector<Triangle>>& tris, ExtractResult& ex) {
  const std::size_t added =
      substitute_input_components(m, replace, ex.mesh, ex.vertex_points, ex.straight_vertices,
                                  ex.features.vertices.empty() ? nullptr : &ex.features.vertices, &tris);
  ex.features.chain_edges.clear();
  return added;
}

RoundParts substitute_minimal_parts(const TriMesh& m, const PartSpacings& parts, MinimalPartMeshes& meshes,
                                    ExtractResult& ex, double target) {
  RoundParts r;
  r.not_shared.assign(m.num_components(), 0);
  if (!parts.any()) return r;
  std::vector<char> replace(m.num_components(), 0);
  std::vector<std::vector<Triangle>> tris(m.num_components());
  for (Index c = 0; c < m.num_components(); ++c) {
    r.not_shared[c] = parts.kind[c] != PartSpacing::Shared;
    r.own += parts.kind[c] == PartSpacing::Own;
    if (parts.kind[c] != PartSpacing::Minimal) continue;
    replace[c] = 1;
    // Below minimal_part_vertices only where classify_parts shared a small
    // target out among many parts.
    tris[c] = meshes.get(c, parts.net_vertices[c], Index(std::min(parts.net_vertices[c], 1e9)), false);
    ++r.minimal;
  }
  double excess = 0;
  for (Index c = 0; c < m.num_components(); ++c)
    if (replace[c]) excess += std::max(0.0, double(used_vertices(tris[c])) - parts.net_vertices[c]);
  if (target > 0 && excess > 0.05 * target)
    for (Index c = 0; c < m.num_components(); ++c)
      if (replace[c] && double(used_vertices(tris[c])) > parts.net_vertices[c])
        tris[c] = meshes.get(c, parts.net_vertices[c], Index(std::min(parts.net_vertices[c], 1e9)), true);
  if (r.minimal > 0) substitute_parts(m, replace, tris, ex);
  return r;
}

std::size_t replace_wrapped_parts(const TriMesh& m, const PartSpacings& parts, const RemeshOptions& o,
                                  MinimalPartMeshes& meshes, ExtractResult& ex, std::vector<char>& not_shared) {
  const std::vector<double> facing = facing_fraction(m, ex.mesh, ex.vertex_points);
  std::vector<double> on(m.num_components(), 0);
  for (const SurfacePoint& p : ex.vertex_points) on[component_of(m, p)] += 1;
  std::vector<char> replace(m.num_components(), 0);
  std::vector<std::vector<Triangle>> tris(m.num_components());
  std::size_t wrapped = 0;
  for (Index c = 0; c < m.num_components(); ++c)
    if (parts.minor[c] && parts.kind[c] != PartSpacing::Minimal &&
        (facing[c] < o.minor_net_facing ||
         (parts.kind[c] == PartSpacing::Own && on[c] < 0.5 * parts.net_vertices[c]))) {
      replace[c] = 1;
      not_shared[c] = 1;
      tris[c] = meshes.get(c, parts.kind[c] == PartSpacing::Own ? parts.net_vertices[c]
                                                                 : std::max(on[c], parts.shared_vertices[c]));
      ++wrapped;
    }
  if (wrapped > 0) substitute_parts(m, replace, tris, ex);
  return wrapped;
}

double vertices_on_parts(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                         const std::vector<char>& on, const RemeshOptions& o) {
  std::vector<char> comp_of(mesh.num_vertices(), 0);
  double n = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Index c = component_of(m, points[v]);
    comp_of[v] = c != kInvalid && on[c];
    n += comp_of[v];
  }
  if (!o.quads_only) return n;
  double edges = 0, faces = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if (comp_of[mesh.face(f)[0]]) {
      faces += 1;
      edges += 0.5 * double(mesh.face_size(f));
    }
  return split_every_face(o) ? n + edges + faces : n;
}

}  // namespace hquad::remesh_detail
