#include "hquad/symmetry/mend_seam_corners.h"

#include <algorithm>
#include <map>

#include "hquad/errors.h"

namespace hquad {
namespace {

std::vector<std::vector<Index>> faces_of(const PolyMesh& m) {
  std::vector<std::vector<Index>> f(m.num_faces());
  for (std::size_t i = 0; i < m.num_faces(); ++i) f[i].assign(m.face(i), m.face(i) + m.face_size(i));
  return f;
}

std::map<std::pair<Index, Index>, int> edge_uses(const std::vector<std::vector<Index>>& faces) {
  std::map<std::pair<Index, Index>, int> uses;
  for (const std::vector<Index>& c : faces)
    for (std::size_t i = 0; i < c.size(); ++i) ++uses[std::minmax(c[i], c[(i + 1) % c.size()])];
  return uses;
}

}  // namespace

MendedSeamCorners mend_seam_corners(PolyMesh& mesh, std::vector<std::uint8_t>& on_planes,
                                    const std::vector<std::uint8_t>& inner_on_planes) {
  HQUAD_ASSERT(on_planes.size() == mesh.num_vertices() && inner_on_planes.size() == mesh.num_vertices(),
               "mend_seam_corners: one flag per vertex");
  MendedSeamCorners out;
  if (std::none_of(inner_on_planes.begin(), inner_on_planes.end(), [](std::uint8_t f) { return f != 0; }))
    return out;  // the usual case: the mesh is left as it is, byte for byte
  std::vector<std::vector<Index>> faces = faces_of(mesh);
  std::vector<char> dropped(faces.size(), 0);
  for (std::size_t v = 0; v < inner_on_planes.size(); ++v) {
    for (int k = 0; k < 8; ++k) {
      const std::uint8_t bit = std::uint8_t(1u << k);
      if (!(inner_on_planes[v] & bit) || (on_planes[v] & bit)) continue;
      // Recounted for each vertex: a change for one moves the boundary.
      const std::map<std::pair<Index, Index>, int> uses = edge_uses(faces);
      auto boundary = [&](Index a, Index b) {
        const auto it = uses.find(std::minmax(a, b));
        return it != uses.end() && it->second == 1;
      };
      auto seam = [&](Index a) { return (on_planes[a] & bit) != 0; };
      std::vector<std::size_t> around;
      for (std::size_t f = 0; f < faces.size(); ++f)
        if (!dropped[f] && std::find(faces[f].begin(), faces[f].end(), Index(v)) != faces[f].end()) around.push_back(f);
      bool mended = false;
      // First a vertex with two faces (a second node at a corner's place,
      // next to the seam vertex there): taking it out leaves both faces
      // whole, where shortening one would leave it against that vertex.
      if (around.size() == 2 && faces[around[0]].size() >= 4 && faces[around[1]].size() >= 4) {
        for (std::size_t f : around) faces[f].erase(std::find(faces[f].begin(), faces[f].end(), Index(v)));
        ++out.vertices_dissolved;
        mended = true;
      }
      for (std::size_t f : around) {
        if (mended) break;
        std::vector<Index>& c = faces[f];
        const std::size_t n = c.size(), i = std::size_t(std::find(c.begin(), c.end(), Index(v)) - c.begin());
        // v u w after one another, or w u v: the boundary edge u-w skips v.
        for (int dir = 1; dir >= -1 && !mended; dir -= 2) {
          const std::size_t iu = (i + n + std::size_t(dir)) % n, iw = (i + n + std::size_t(2 * dir)) % n;
          const Index u = c[iu], w = c[iw];
          if (n < 3 || !seam(u) || !seam(w) || w == Index(v) || !boundary(u, w)) continue;
          if (n == 3)
            dropped[f] = 1;
          else
            c.erase(c.begin() + std::ptrdiff_t(iu));
          on_planes[v] |= bit;
          ++out.corners_cut;
          mended = true;
        }
        if (mended) break;
      }
      if (!mended) ++out.left;
    }
  }
  PolyMesh result;
  result.positions = std::move(mesh.positions);
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (!dropped[f]) result.add_face(faces[f]);
  mesh = std::move(result);
  return out;
}

}  // namespace hquad
