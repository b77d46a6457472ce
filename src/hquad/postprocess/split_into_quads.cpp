#include "hquad/postprocess/split_into_quads.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "hquad/errors.h"
#include "hquad/postprocess/local_closest.h"

namespace hquad {

namespace {

std::uint64_t edge_key(Index a, Index b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

}  // namespace

std::size_t quads_only_vertex_count(const PolyMesh& mesh) {
  std::vector<std::uint64_t> edges;
  edges.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) edges.push_back(edge_key(fv[i], fv[(i + 1) % n]));
  }
  std::sort(edges.begin(), edges.end());
  const std::size_t e = std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
  return mesh.num_vertices() + e + mesh.num_faces();
}

SplitIntoQuadsResult split_into_quads(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                                      const FeatureSkeleton* skeleton, const std::vector<char>* feature_vertices,
                                      const SplitIntoQuadsOptions& options) {
  if (points.size() != mesh.num_vertices())
    throw InternalError("split_into_quads: " + std::to_string(points.size()) + " surface points for " +
                        std::to_string(mesh.num_vertices()) + " vertices");
  const bool marks = feature_vertices && feature_vertices->size() == mesh.num_vertices();
  SplitIntoQuadsResult r;
  r.mesh.positions = mesh.positions;
  r.vertex_points = points;
  if (marks) r.feature_vertices = *feature_vertices;
  const std::size_t nf = mesh.num_faces();

  // Face sides per undirected edge: one side is a boundary edge.
  std::unordered_map<std::uint64_t, int> sides;
  sides.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) ++sides[edge_key(fv[i], fv[(i + 1) % n])];
  }
  // The curves an edge midpoint may have to lie on, as input halfedge masks.
  std::vector<char> boundary_halfedge(3 * std::size_t(m.num_faces()), 0);
  for (Index h = 0; h < boundary_halfedge.size(); ++h) boundary_halfedge[h] = m.twin(h) == kInvalid;
  const std::vector<char>* chain_halfedge =
      skeleton && !skeleton->feature_halfedge.empty() ? &skeleton->feature_halfedge : nullptr;

  LocalClosest closest(m);
  auto add_vertex = [&](const SurfacePoint& sp, char mark) {
    r.vertex_points.push_back(sp);
    r.mesh.positions.push_back(sp.position(m) + m.origin());
    if (marks) r.feature_vertices.push_back(mark);
    return Index(r.mesh.positions.size() - 1);
  };
  // Edge midpoints, numbered in the order the faces first meet their edges.
  std::unordered_map<std::uint64_t, Index> midpoint;
  midpoint.reserve(sides.size());
  auto midpoint_of = [&](Index a, Index b) {
    const std::uint64_t key = edge_key(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const Vec3 pa = points[a].position(m), pb = points[b].position(m);
    const Vec3 p = 0.5 * (pa + pb);
    const SurfacePoint seeds[2] = {points[a], points[b]};
    SurfacePoint sp;
    bool on_curve = false;
    char mark = 0;
    if (sides[key] == 1) {
      // A boundary edge of the output follows a boundary loop of the input.
      sp = closest.near_on_curve(seeds, 2, p, boundary_halfedge, on_curve);
    } else if (chain_halfedge && marks && (*feature_vertices)[a] && (*feature_vertices)[b]) {
      sp = closest.near_on_curve(seeds, 2, p, *chain_halfedge, on_curve);
      on_curve = on_curve && (sp.position(m) - p).norm() <= options.chain_snap * (pb - pa).norm();
      mark = on_curve ? 1 : 0;
    }
    if (!on_curve) sp = closest.near(seeds, 2, p);
    r.stats.curve_vertices += on_curve;
    ++r.stats.edge_vertices;
    const Index w = add_vertex(sp, mark);
    midpoint.emplace(key, w);
    return w;
  };
  std::vector<std::vector<Index>> face_mids(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) face_mids[f].push_back(midpoint_of(fv[i], fv[(i + 1) % n]));
  }
  // Face centres after every midpoint: the surface point nearest to the mean
  // of the corners, found from all of them.
  std::vector<SurfacePoint> seeds;
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    seeds.clear();
    Vec3 c = Vec3::Zero();
    for (Index i = 0; i < n; ++i) {
      seeds.push_back(points[fv[i]]);
      c += points[fv[i]].position(m);
    }
    c /= double(n);
    const Index centre = add_vertex(closest.near(seeds.data(), seeds.size(), c), 0);
    ++r.stats.centre_vertices;
    ++r.stats.faces_split;
    // Corner i keeps the quad (v_i, mid of v_i v_i+1, centre, mid of v_i-1 v_i),
    // turned as the face.
    const std::vector<Index>& fm = face_mids[f];
    for (Index i = 0; i < n; ++i) r.mesh.add_face({fv[i], fm[i], centre, fm[(i + n - 1) % n]});
  }
  return r;
}

}  // namespace hquad
