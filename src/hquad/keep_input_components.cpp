#include "hquad/keep_input_components.h"

#include "hquad/errors.h"
#include "hquad/extract/check_mesh.h"

namespace hquad {

std::vector<char> components_kept(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points) {
  const Index nc = m.num_components();
  std::vector<char> ok(nc, 1);
  std::vector<Index> vcomp(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) vcomp[v] = component_of(m, points[v]);
  // Faces grouped by the component of their first corner; a face reaching
  // another component spoils both.
  std::vector<std::vector<std::size_t>> faces(nc);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index* fv = mesh.face(f);
    const Index c = vcomp[fv[0]];
    for (Index k = 1; k < mesh.face_size(f); ++k)
      if (vcomp[fv[k]] != c) {
        ok[c] = 0;
        ok[vcomp[fv[k]]] = 0;
      }
    faces[c].push_back(f);
  }
  std::vector<Index> local(mesh.num_vertices(), kInvalid);
  for (Index c = 0; c < nc; ++c) {
    if (!ok[c]) continue;
    if (faces[c].empty()) {
      ok[c] = 0;
      continue;
    }
    PolyMesh sub;
    std::vector<Index> used;
    for (std::size_t f : faces[c]) {
      std::vector<Index> poly(mesh.face(f), mesh.face(f) + mesh.face_size(f));
      for (Index& v : poly) {
        if (local[v] == kInvalid) {
          local[v] = Index(sub.positions.size());
          sub.positions.push_back(mesh.positions[v]);
          used.push_back(v);
        }
        v = local[v];
      }
      sub.add_face(poly);
    }
    for (Index v : used) local[v] = kInvalid;
    const MeshCheck chk = check_mesh(sub);
    const auto& info = m.components()[c];
    ok[c] = chk.manifold() && chk.euler_characteristic() == info.euler_characteristic &&
            chk.boundary_loops == info.boundary_loops;
  }
  return ok;
}

std::size_t substitute_input_components(const TriMesh& m, const std::vector<char>& replace, PolyMesh& mesh,
                                        std::vector<SurfacePoint>& points, std::vector<char>& straight,
                                        std::vector<char>* marks) {
  HQUAD_ASSERT(replace.size() == m.num_components() && points.size() == mesh.num_vertices() &&
                   straight.size() == mesh.num_vertices() && (!marks || marks->size() == mesh.num_vertices()),
               "substitute_input_components: per-vertex data of the wrong size");
  std::vector<char> keep_vertex(mesh.num_vertices(), 0);
  std::vector<char> keep_face(mesh.num_faces(), 1);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    for (Index k = 0; k < mesh.face_size(f); ++k)
      if (replace[component_of(m, points[mesh.face(f)[k]])]) keep_face[f] = 0;
    if (keep_face[f])
      for (Index k = 0; k < mesh.face_size(f); ++k) keep_vertex[mesh.face(f)[k]] = 1;
  }
  PolyMesh out;
  std::vector<SurfacePoint> out_points;
  std::vector<char> out_straight, out_marks;
  std::vector<Index> renumber(mesh.num_vertices(), kInvalid);
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (!keep_vertex[v]) continue;
    renumber[v] = Index(out.positions.size());
    out.positions.push_back(mesh.positions[v]);
    out_points.push_back(points[v]);
    out_straight.push_back(straight[v]);
    if (marks) out_marks.push_back((*marks)[v]);
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (!keep_face[f]) continue;
    std::vector<Index> poly(mesh.face(f), mesh.face(f) + mesh.face_size(f));
    for (Index& v : poly) v = renumber[v];
    out.add_face(poly);
  }
  const std::size_t before = out.positions.size();
  std::vector<Index> input_vertex(m.num_vertices(), kInvalid);
  for (Index f = 0; f < m.num_faces(); ++f) {
    if (!replace[m.face_component(f)]) continue;
    Index tri[3];
    for (int i = 0; i < 3; ++i) {
      const Index v = m.triangle(f)[i];
      if (input_vertex[v] == kInvalid) {
        input_vertex[v] = Index(out.positions.size());
        out.positions.push_back(m.position(v) + m.origin());
        out_points.push_back(SurfacePoint::at_vertex(v));
        out_straight.push_back(0);
        if (marks) out_marks.push_back(0);
      }
      tri[i] = input_vertex[v];
    }
    out.add_face(tri, 3);
  }
  const std::size_t added = out.positions.size() - before;
  mesh = std::move(out);
  points = std::move(out_points);
  straight = std::move(out_straight);
  if (marks) *marks = std::move(out_marks);
  return added;
}

}  // namespace hquad
