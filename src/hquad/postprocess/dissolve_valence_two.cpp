#include "hquad/postprocess/dissolve_valence_two.h"

#include <algorithm>
#include <cmath>

#include "hquad/postprocess/face_edits.h"
#include "hquad/trace/proximity_grid.h"

namespace hquad {

namespace {

using Face = face_edits::Face;

// Faces around each vertex, as flat lists (a face holding a vertex twice is
// listed twice, which the valence test below refuses).
struct VertexFaces {
  std::vector<Index> start, faces;
  VertexFaces(const std::vector<Face>& all, std::size_t n) : start(n + 1, 0) {
    for (const Face& f : all)
      for (Index v : f) ++start[v + 1];
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    faces.resize(start[n]);
    std::vector<Index> at(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < all.size(); ++f)
      for (Index v : all[f]) faces[at[v]++] = Index(f);
  }
  std::size_t count(Index v) const { return start[v + 1] - start[v]; }
  const Index* begin(Index v) const { return faces.data() + start[v]; }
  const Index* end(Index v) const { return faces.data() + start[v + 1]; }
};

std::size_t position_in(const Face& f, Index v) { return std::size_t(std::find(f.begin(), f.end(), v) - f.begin()); }

bool repeats_a_vertex(Face f) {
  std::sort(f.begin(), f.end());
  return std::adjacent_find(f.begin(), f.end()) != f.end();
}

// Interior vertices of valence two, as qmeval counts them: two faces, each
// holding v once, and v's two edges both shared by exactly those two faces
// in opposite directions.
struct Candidate {
  Index v = kInvalid, a = kInvalid, b = kInvalid;  // a -> v -> b in f1, b -> v -> a in f2
  Index f1 = kInvalid, f2 = kInvalid;
};

bool valence_two(const std::vector<Face>& faces, const VertexFaces& at, Index v, Candidate& c) {
  if (at.count(v) != 2) return false;
  const Index f1 = at.begin(v)[0], f2 = at.begin(v)[1];
  if (f1 == f2) return false;
  const Face& p = faces[f1];
  const Face& q = faces[f2];
  // Within a pass the face lists are those of the pass's start: a face an
  // earlier removal emptied (a triangle a-v-b gone) or took v from is no
  // candidate (it divided by its size 0: octopus about y, SIGFPE).
  if (p.size() < 3 || q.size() < 3) return false;
  const std::size_t i = position_in(p, v), j = position_in(q, v);
  if (i == p.size() || j == q.size()) return false;
  const Index a = p[(i + p.size() - 1) % p.size()], b = p[(i + 1) % p.size()];
  if (a == b) return false;
  if (q[(j + 1) % q.size()] != a || q[(j + q.size() - 1) % q.size()] != b) return false;
  c = {v, a, b, f1, f2};
  return true;
}

std::size_t count_valence_two(const std::vector<Face>& faces, std::size_t n) {
  const VertexFaces at(faces, n);
  std::size_t k = 0;
  Candidate c;
  for (Index v = 0; v < n; ++v) k += valence_two(faces, at, v, c) ? 1 : 0;
  return k;
}

Face without(const Face& f, Index v) {
  Face g;
  g.reserve(f.size());
  for (Index w : f)
    if (w != v) g.push_back(w);
  return g;
}

}  // namespace

DissolveValenceTwoStats dissolve_valence_two(const TriMesh& m, PolyMesh& mesh, std::vector<SurfacePoint>& points,
                                             std::vector<char>& flags, std::vector<char>* keep,
                                             const RepairFacesOptions& repair,
                                             std::shared_ptr<const InputTriangleGrid> grid,
                                             const DissolveValenceTwoOptions& options) {
  DissolveValenceTwoStats st;
  const std::size_t n = mesh.num_vertices();
  if (points.size() != n || flags.size() != n || (keep && keep->size() != n)) return st;
  std::vector<Face> faces(mesh.num_faces());
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  st.found = count_valence_two(faces, n);
  if (st.found == 0) return st;
  // One test for the whole pass: the mesh's bounding box only shrinks by
  // dropping vertices in the middle of an edge path, and the degenerate
  // length is a fraction of it.
  const FaceDefectTest judge(m, mesh, repair, std::move(grid));
  const double diagonal = judge.diagonal();
  std::vector<char> removed(n, 0);
  for (int pass = 0; pass < options.max_passes; ++pass) {
    const VertexFaces at(faces, n);
    // Faces changed in this pass: a candidate touching one waits for the
    // next pass, so each decision sees the faces it changes as they are.
    std::vector<char> touched(faces.size(), 0);
    std::size_t done = 0;
    Candidate c;
    for (Index v = 0; v < n; ++v) {
      if (removed[v] || !valence_two(faces, at, v, c)) continue;
      if (keep && (*keep)[v]) {
        ++st.kept_marked;
        continue;
      }
      if (touched[c.f1] || touched[c.f2]) continue;
      const Face p = without(faces[c.f1], v), q = without(faces[c.f2], v);
      // A triangle a-v-b leaves nothing: its edge a-b passes to the other face.
      const bool p_goes = p.size() < 3, q_goes = q.size() < 3;
      if ((p_goes && q_goes) || (!p_goes && repeats_a_vertex(p)) || (!q_goes && repeats_a_vertex(q))) {
        ++st.kept_topology;
        continue;
      }
      // a-b may be an edge already only of the triangle that goes (and of the
      // face across it, which then borders the face that stays).
      std::size_t others = 0;
      for (const Index* f = at.begin(c.a); f != at.end(c.a); ++f)
        if (*f != c.f1 && *f != c.f2 && face_edits::has_edge(faces[*f], c.a, c.b)) ++others;
      const bool triangle_goes = p_goes || q_goes;
      const bool edge_in_triangle = triangle_goes && face_edits::has_edge(p_goes ? faces[c.f1] : faces[c.f2], c.a, c.b);
      if (others > (edge_in_triangle ? 1u : 0u) || (triangle_goes && !edge_in_triangle)) {
        ++st.kept_topology;
        continue;
      }
      // The quads a user counts stay: a quad left a triangle is paid for by a
      // pentagon made a quad, or the vertex stays.
      auto quads = [](std::size_t n1, std::size_t n2) { return int(n1 == 4) + int(n2 == 4); };
      if (quads(p.size(), q.size()) < quads(faces[c.f1].size(), faces[c.f2].size())) {
        ++st.kept_quads;
        continue;
      }
      if (point_segment_distance(mesh.positions[c.v], mesh.positions[c.a], mesh.positions[c.b]) >
          options.max_deviation * diagonal) {
        ++st.kept_deviation;
        continue;
      }
      // Only where no face turns against the input or collapses.
      const int bad_before = int(judge.bad(mesh.positions, faces[c.f1])) + int(judge.bad(mesh.positions, faces[c.f2]));
      const int bad_after = (p_goes ? 0 : int(judge.bad(mesh.positions, p))) + (q_goes ? 0 : int(judge.bad(mesh.positions, q)));
      if (bad_after > bad_before || (bad_after > 0 && bad_after == bad_before)) {
        ++st.kept_geometry;
        continue;
      }
      faces[c.f1] = p_goes ? Face{} : p;
      faces[c.f2] = q_goes ? Face{} : q;
      touched[c.f1] = touched[c.f2] = 1;
      removed[v] = 1;
      ++done;
    }
    st.dissolved += done;
    if (done == 0) break;
  }
  if (st.dissolved > 0) {
    const std::vector<Index> id = face_edits::rebuild_mesh(faces, mesh, points, flags);
    if (keep) *keep = face_edits::renumbered(*keep, id, mesh.num_vertices());
    faces.assign(mesh.num_faces(), Face{});
    for (std::size_t f = 0; f < faces.size(); ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  }
  st.left = count_valence_two(faces, mesh.num_vertices());
  return st;
}

}  // namespace hquad
