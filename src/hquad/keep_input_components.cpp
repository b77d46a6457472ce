#include "hquad/keep_input_components.h"

#include <algorithm>

#include "hquad/errors.h"
#include "hquad/minimal_part_mesh.h"
#include "hquad/postprocess/check_mesh.h"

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

std::vector<double> facing_fraction(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points) {
  std::vector<double> agree(m.num_components(), 0), total(m.num_components(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    Vec3 area = Vec3::Zero(), ref = Vec3::Zero();
    const Vec3& o = mesh.positions[fv[0]];
    for (Index i = 0; i < n; ++i) {
      area += (mesh.positions[fv[i]] - o).cross(mesh.positions[fv[(i + 1) % n]] - o);
      ref += surface_normal(m, points[fv[i]]);
    }
    const Index c = component_of(m, points[fv[0]]);
    const double a = 0.5 * area.norm();
    if (c == kInvalid || !(a > 0)) continue;
    total[c] += a;
    if (area.dot(ref) > 0) agree[c] += a;
  }
  std::vector<double> out(m.num_components(), 1.0);
  for (Index c = 0; c < m.num_components(); ++c)
    if (total[c] > 0) out[c] = agree[c] / total[c];
  return out;
}

std::vector<Index> topology_defect_vertices(const PolyMesh& mesh) {
  const std::size_t nv = mesh.num_vertices();
  std::vector<char> bad(nv, 0);
  // Directed edges sorted by their undirected key: more than two uses, or
  // two in one direction, is a defect at both ends.
  struct Half {
    Index lo, hi;
    bool forward;
    bool operator<(const Half& o) const { return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : forward < o.forward; }
  };
  std::vector<Half> halves;
  halves.reserve(mesh.face_vertices.size());
  // Per vertex, its corners as (previous, next) pairs, for the fan count.
  std::vector<std::vector<std::pair<Index, Index>>> corners(nv);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) {
      const Index a = fv[i], b = fv[(i + 1) % n];
      halves.push_back({std::min(a, b), std::max(a, b), a < b});
      corners[a].emplace_back(fv[(i + n - 1) % n], b);
      for (Index j = i + 1; j < n; ++j)
        if (fv[j] == a)
          for (Index k = 0; k < n; ++k) bad[fv[k]] = 1;
    }
  }
  std::sort(halves.begin(), halves.end());
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    int fwd = 0, bwd = 0;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) {
      (halves[j].forward ? fwd : bwd) += 1;
      ++j;
    }
    if (fwd + bwd > 2 || fwd > 1 || bwd > 1) bad[halves[i].lo] = bad[halves[i].hi] = 1;
    i = j;
  }
  // Fans: corners of v joined where one's next is another's previous.
  for (Index v = 0; v < nv; ++v) {
    const auto& c = corners[v];
    if (c.size() < 2 || bad[v]) continue;
    std::vector<std::size_t> parent(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) parent[k] = k;
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::size_t a = 0; a < c.size(); ++a)
      for (std::size_t b = 0; b < c.size(); ++b)
        if (a != b && c[a].second == c[b].first) parent[find(a)] = find(b);
    std::size_t groups = 0;
    for (std::size_t k = 0; k < c.size(); ++k) groups += find(k) == k;
    if (groups > 1) bad[v] = 1;
  }
  std::vector<Index> out;
  for (Index v = 0; v < nv; ++v)
    if (bad[v]) out.push_back(v);
  return out;
}

std::size_t substitute_input_components(const TriMesh& m, const std::vector<char>& replace, PolyMesh& mesh,
                                        std::vector<SurfacePoint>& points, std::vector<char>& straight,
                                        std::vector<char>* marks,
                                        const std::vector<std::vector<Triangle>>* part_triangles) {
  HQUAD_ASSERT(replace.size() == m.num_components() && points.size() == mesh.num_vertices() &&
                   straight.size() == mesh.num_vertices() && (!marks || marks->size() == mesh.num_vertices()),
               "substitute_input_components: per-vertex data of the wrong size");
  HQUAD_ASSERT(!part_triangles || part_triangles->size() == m.num_components(),
               "substitute_input_components: part triangles of the wrong size");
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
  auto own = [&](Index c) { return part_triangles && !(*part_triangles)[c].empty(); };
  auto add_polygon = [&](const Index* corners, std::size_t n) {
    Index poly[4];
    for (std::size_t i = 0; i < n; ++i) {
      const Index v = corners[i];
      if (input_vertex[v] == kInvalid) {
        input_vertex[v] = Index(out.positions.size());
        out.positions.push_back(m.position(v) + m.origin());
        out_points.push_back(SurfacePoint::at_vertex(v));
        out_straight.push_back(0);
        if (marks) out_marks.push_back(0);
      }
      poly[i] = input_vertex[v];
    }
    out.add_face(poly, n);
  };
  auto add = [&](const Triangle& t) { add_polygon(t.data(), 3); };
  // Components in order, each from its own triangles or the input's.
  for (Index f = 0; f < m.num_faces(); ++f)
    if (replace[m.face_component(f)] && !own(m.face_component(f))) add(m.triangle(f));
  if (part_triangles)
    for (Index c = 0; c < replace.size(); ++c)
      if (replace[c] && own(c))
        // A part's own mesh (a minimal one) has its well shaped pairs of
        // triangles joined into quads (octopus at 5000: its eyes cost quad
        // fraction 0.892 -> 0.864 as triangles).
        for (const std::vector<Index>& f : pair_triangles_into_quads(m, (*part_triangles)[c]))
          add_polygon(f.data(), f.size());
  const std::size_t added = out.positions.size() - before;
  mesh = std::move(out);
  points = std::move(out_points);
  straight = std::move(out_straight);
  if (marks) *marks = std::move(out_marks);
  return added;
}

}  // namespace hquad
