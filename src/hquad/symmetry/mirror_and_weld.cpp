#include "hquad/symmetry/mirror_and_weld.h"

#include <algorithm>
#include <map>
#include <string>

#include "hquad/errors.h"

namespace hquad {

MirroredMesh mirror_and_weld(const PolyMesh& half, const std::vector<std::uint8_t>& on_planes,
                             const std::vector<char>& straight_vertices, const SymmetryPlane& plane, int plane_bit) {
  const std::size_t nv = half.num_vertices();
  HQUAD_ASSERT(on_planes.size() == nv, "mirror_and_weld: one plane flag per vertex");
  HQUAD_ASSERT(straight_vertices.empty() || straight_vertices.size() == nv,
               "mirror_and_weld: one straight-vertex flag per vertex");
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
      throw InternalError("mirror_and_weld: the edge between seam vertices " + std::to_string(e.first) + " and " +
                          std::to_string(e.second) + " is inside the half, so the mirrored mesh would not be a manifold");

  MirroredMesh out;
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
