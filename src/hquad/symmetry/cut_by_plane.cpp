#include "hquad/symmetry/cut_by_plane.h"

#include <algorithm>
#include <map>

#include "hquad/errors.h"

namespace hquad {

CutMesh cut_by_plane(const PolyMesh& mesh, const std::vector<std::uint8_t>& on_planes, const SymmetryPlane& plane,
                     int plane_bit, const CutOptions& options) {
  HQUAD_ASSERT(plane_bit >= 0 && plane_bit < 8, "cut_by_plane: plane_bit out of range");
  HQUAD_ASSERT(on_planes.empty() || on_planes.size() == mesh.num_vertices(), "cut_by_plane: one flag per vertex");
  const std::size_t nv = mesh.num_vertices();
  std::vector<Vec3> pos = mesh.positions;
  std::vector<std::uint8_t> flags = on_planes.empty() ? std::vector<std::uint8_t>(nv, 0) : on_planes;
  std::vector<double> s(nv);
  for (std::size_t v = 0; v < nv; ++v) s[v] = plane.signed_distance(pos[v]);
  const std::uint8_t bit = std::uint8_t(1u << plane_bit);

  bool any_positive = false, any_negative = false;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_size(f) != 3) throw InternalError("cut_by_plane takes triangles only");
    for (int i = 0; i < 3; ++i) {
      any_positive = any_positive || s[mesh.face(f)[i]] > 0;
      any_negative = any_negative || s[mesh.face(f)[i]] < 0;
    }
  }
  if (!any_positive || !any_negative)
    throw OptionError("the symmetry plane " + plane.describe() + " misses the mesh: all of it lies on one side");

  CutMesh out;
  // Vertices next to a crossing (by the edge parameter) move onto the plane,
  // decided for all edges before any moves so the order does not matter.
  std::vector<char> snap(nv, 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Index a = mesh.face(f)[i], b = mesh.face(f)[(i + 1) % 3];
      if (!((s[a] > 0 && s[b] < 0) || (s[a] < 0 && s[b] > 0))) continue;
      const double t = s[a] / (s[a] - s[b]);
      if (t < options.snap_fraction) snap[a] = 1;
      if (t > 1.0 - options.snap_fraction) snap[b] = 1;
    }
  for (std::size_t v = 0; v < nv; ++v) {
    if (snap[v]) {
      pos[v] = plane.project(pos[v]);
      s[v] = 0;
      ++out.snapped_vertices;
    }
    if (s[v] == 0) flags[v] |= bit;
  }

  // Kept vertices keep their order; crossing points follow in the order met.
  std::vector<Index> keep(nv, kInvalid);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    bool positive = false;
    for (int i = 0; i < 3; ++i) positive = positive || s[mesh.face(f)[i]] > 0;
    if (!positive) continue;  // a face on the other side, or lying in the plane
    for (int i = 0; i < 3; ++i) {
      const Index v = mesh.face(f)[i];
      if (s[v] >= 0) keep[v] = 0;
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
    if (keep[v] != kInvalid) {
      keep[v] = Index(out.mesh.positions.size());
      out.mesh.positions.push_back(pos[v]);
      out.on_planes.push_back(flags[v]);
      out.source.push_back(Index(v));
    }

  // One new vertex per crossing edge, shared by its two faces, placed from
  // the lower-numbered end so both faces compute the same point.
  std::map<std::pair<Index, Index>, Index> crossing;
  auto crossing_vertex = [&](Index a, Index b) {
    const auto key = std::minmax(a, b);
    auto it = crossing.find(key);
    if (it != crossing.end()) return it->second;
    const Index p = key.first, q = key.second;
    const double t = s[p] / (s[p] - s[q]);
    const Index id = Index(out.mesh.positions.size());
    out.mesh.positions.push_back(plane.project(pos[p] + t * (pos[q] - pos[p])));
    out.on_planes.push_back(std::uint8_t(flags[p] & flags[q]) | bit);
    out.source.push_back(kInvalid);
    ++out.new_vertices;
    crossing.emplace(key, id);
    return id;
  };
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index* t = mesh.face(f);
    bool positive = false, negative = false;
    for (int i = 0; i < 3; ++i) {
      positive = positive || s[t[i]] > 0;
      negative = negative || s[t[i]] < 0;
    }
    if (!positive) continue;
    if (!negative) {
      out.mesh.add_face({keep[t[0]], keep[t[1]], keep[t[2]]});
      continue;
    }
    // The part of the triangle on the kept side, corners in the same turn.
    std::vector<Index> poly;
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      if (s[a] >= 0) poly.push_back(keep[a]);
      if ((s[a] > 0 && s[b] < 0) || (s[a] < 0 && s[b] > 0)) poly.push_back(crossing_vertex(a, b));
    }
    if (poly.size() == 3) {
      out.mesh.add_face(poly);
    } else {
      HQUAD_ASSERT(poly.size() == 4, "cut_by_plane: a clipped triangle has 3 or 4 corners");
      // Split the quad along its shorter diagonal.
      const auto& P = out.mesh.positions;
      if ((P[poly[0]] - P[poly[2]]).squaredNorm() <= (P[poly[1]] - P[poly[3]]).squaredNorm()) {
        out.mesh.add_face({poly[0], poly[1], poly[2]});
        out.mesh.add_face({poly[0], poly[2], poly[3]});
      } else {
        out.mesh.add_face({poly[1], poly[2], poly[3]});
        out.mesh.add_face({poly[1], poly[3], poly[0]});
      }
    }
  }
  if (out.mesh.num_faces() == 0)
    throw OptionError("the symmetry plane " + plane.describe() + " misses the mesh: nothing of it lies on the kept side");
  return out;
}

}  // namespace hquad
