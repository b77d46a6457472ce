#include "hquad/symmetry/mirror_and_weld.h"

#include <algorithm>
#include <map>
#include <string>

#include "hquad/errors.h"

namespace hquad {

namespace {

// `mesh` without the faces whose corners all lie on the seam: such a face
// lies in the plane (an ear of the net at the cut), where it and its mirror
// image would cover each other; its edge across the part becomes seam.
// Vertices no face uses any more are dropped; `keep` maps old to new.
PolyMesh without_faces_in_plane(const PolyMesh& mesh, const std::vector<char>& on_seam, std::vector<Index>& keep,
                                Index& dropped_faces) {
  PolyMesh out;
  std::vector<char> used(mesh.num_vertices(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index* c = mesh.face(f);
    bool all = true;
    for (Index i = 0; i < mesh.face_size(f); ++i) all = all && on_seam[c[i]];
    if (all) {
      ++dropped_faces;
      continue;
    }
    for (Index i = 0; i < mesh.face_size(f); ++i) used[c[i]] = 1;
    out.add_face(c, mesh.face_size(f));
  }
  keep.assign(mesh.num_vertices(), kInvalid);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) {
      keep[v] = Index(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
    }
  for (Index& v : out.face_vertices) v = keep[v];
  return out;
}

}  // namespace

MirroredMesh mirror_and_weld(const PolyMesh& input_half, const std::vector<std::uint8_t>& input_on_planes,
                             const std::vector<char>& input_straight, const SymmetryPlane& plane, int plane_bit) {
  HQUAD_ASSERT(input_on_planes.size() == input_half.num_vertices(), "mirror_and_weld: one plane flag per vertex");
  HQUAD_ASSERT(input_straight.empty() || input_straight.size() == input_half.num_vertices(),
               "mirror_and_weld: one straight-vertex flag per vertex");
  const std::uint8_t seam_bit = std::uint8_t(1u << plane_bit);
  std::vector<char> seam(input_half.num_vertices(), 0);
  for (std::size_t v = 0; v < seam.size(); ++v) seam[v] = (input_on_planes[v] & seam_bit) != 0;
  std::vector<Index> keep;
  Index dropped_faces = 0;
  const PolyMesh half = without_faces_in_plane(input_half, seam, keep, dropped_faces);
  std::vector<std::uint8_t> on_planes(half.num_vertices(), 0);
  std::vector<char> straight_vertices(input_straight.empty() ? 0 : half.num_vertices(), 0);
  for (std::size_t v = 0; v < keep.size(); ++v)
    if (keep[v] != kInvalid) {
      on_planes[keep[v]] = input_on_planes[v];
      if (!input_straight.empty()) straight_vertices[keep[v]] = input_straight[v];
    }
  const std::size_t nv = half.num_vertices();
  const std::uint8_t bit = std::uint8_t(1u << plane_bit);
  auto on_seam = [&](Index v) { return (on_planes[v] & bit) != 0; };

  // An edge between two seam vertices must be a boundary edge of the half
  // (the copy's face then lies across it); an inner one would get 4 faces.
  std::map<std::pair<Index, Index>, int> seam_edges;
  for (std::size_t f = 0; f < half.num_faces(); ++f) {
    const Index* c = half.face(f);
    const Index n = half.face_size(f);
    for (Index i = 0; i < n; ++i) {
      const Index a = c[i], b = c[(i + 1) % n];
      if (on_seam(a) && on_seam(b)) ++seam_edges[std::minmax(a, b)];
    }
  }
  for (const auto& [e, uses] : seam_edges)
    if (uses != 1)
      throw InnerSeamEdgeError("mirror_and_weld: the edge between seam vertices " + std::to_string(e.first) + " and " +
                          std::to_string(e.second) + " is inside the half, so the mirrored mesh would not be a manifold");

  MirroredMesh out;
  out.faces_in_plane = dropped_faces;
  out.mesh.positions = half.positions;
  out.on_planes = on_planes;
  out.straight_vertices = straight_vertices;
  out.mirror_of.assign(nv, kInvalid);
  for (std::size_t v = 0; v < nv; ++v)
    if (on_seam(Index(v))) {
      out.mesh.positions[v] = plane.project(half.positions[v]);
      out.mirror_of[v] = Index(v);
      ++out.seam_vertices;
    }
  for (std::size_t v = 0; v < nv; ++v) {
    if (on_seam(Index(v))) continue;
    const Index copy = Index(out.mesh.positions.size());
    out.mirror_of[v] = copy;
    out.mesh.positions.push_back(plane.mirror(half.positions[v]));
    out.on_planes.push_back(on_planes[v]);
    if (!straight_vertices.empty()) out.straight_vertices.push_back(straight_vertices[v]);
  }
  out.mirror_of.resize(out.mesh.positions.size());
  for (std::size_t v = 0; v < nv; ++v)
    if (!on_seam(Index(v))) out.mirror_of[out.mirror_of[v]] = Index(v);

  out.mesh.face_start = half.face_start;
  out.mesh.face_vertices = half.face_vertices;
  std::vector<Index> corners;
  for (std::size_t f = 0; f < half.num_faces(); ++f) {
    const Index* c = half.face(f);
    corners.assign(c, c + half.face_size(f));
    // A mirror turns orientation round; reversing the corners turns it back.
    std::reverse(corners.begin(), corners.end());
    for (Index& v : corners) v = out.mirror_of[v];
    out.mesh.add_face(corners);
  }
  return out;
}

}  // namespace hquad
