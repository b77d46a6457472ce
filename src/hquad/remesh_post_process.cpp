#include "hquad/remesh_post_process.h"

#include <algorithm>

#include "hquad/errors.h"
#include "hquad/postprocess/check_mesh.h"
#include "hquad/postprocess/conforming.h"
#include "hquad/postprocess/dissolve_valence_two.h"
#include "hquad/extract/output_features.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/postprocess/pair_odd_faces.h"
#include "hquad/postprocess/split_into_quads.h"

namespace hquad::remesh_detail {

// V - E + F of the output per input component.
std::vector<long> euler_per_input_component(const TriMesh& m, const PolyMesh& mesh,
                                            const std::vector<SurfacePoint>& points) {
  std::vector<long> chi(m.num_components(), 0);
  std::vector<Index> comp(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) comp[v] = component_of(m, points[v]);
  std::vector<char> used(mesh.num_vertices(), 0);
  std::vector<std::pair<Index, Index>> edges;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    chi[comp[fv[0]]] += 1;
    for (Index i = 0; i < n; ++i) {
      used[fv[i]] = 1;
      edges.emplace_back(std::min(fv[i], fv[(i + 1) % n]), std::max(fv[i], fv[(i + 1) % n]));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& e : edges) chi[comp[e.first]] -= 1;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) chi[comp[v]] += 1;
  return chi;
}

// The output keeps the input's topology: manifold, the Euler characteristic
// of every input component, the input's boundary loop count. `check` and
// `chi` (optional) receive what was measured.
bool keeps_topology(const TriMesh& m, const std::vector<long>& want_chi, const PolyMesh& mesh,
                    const std::vector<SurfacePoint>& points, MeshCheck* check, std::vector<long>* chi) {
  const MeshCheck chk = check_mesh(mesh);
  std::vector<long> got = euler_per_input_component(m, mesh, points);
  // Every input component must have faces: an empty output (no line to
  // trace) has the Euler characteristic of a torus and no boundary.
  std::vector<char> covered(m.num_components(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) covered[component_of(m, points[mesh.face(f)[0]])] = 1;
  const bool all_covered = std::find(covered.begin(), covered.end(), 0) == covered.end();
  const bool ok = all_covered && chk.manifold() && got == want_chi && chk.boundary_loops == m.boundary_loops().size();
  if (check) *check = chk;
  if (chi) *chi = std::move(got);
  return ok;
}

// The face repair on a copy of an output that keeps the topology, taken
// only if the repaired one keeps it too (it always should); when it is not
// taken, nothing counts as applied and what is left is what was found.
// `check` follows the mesh kept.
RepairFacesStats repair_keeping_topology(const TriMesh& m, const std::vector<long>& want_chi,
                                         const RepairFacesOptions& o,
                                         const std::shared_ptr<const InputTriangleGrid>& grid, PolyMesh& mesh,
                                         std::vector<SurfacePoint>& points, std::vector<char>& flags,
                                         std::vector<char>* feature_vertices, MeshCheck& check) {
  PolyMesh repaired = mesh;
  std::vector<SurfacePoint> repaired_points = points;
  std::vector<char> repaired_flags = flags;
  std::vector<char> repaired_features = feature_vertices ? *feature_vertices : std::vector<char>{};
  RepairFacesStats st = repair_faces(m, repaired, repaired_points, repaired_flags, o,
                                     feature_vertices ? &repaired_features : nullptr, grid);
  if (st.splits + st.collapses + st.relocations == 0) return st;
  MeshCheck chk;
  if (!keeps_topology(m, want_chi, repaired, repaired_points, &chk)) {
    st.splits = st.collapses = st.relocations = 0;
    st.after = st.before;
    return st;
  }
  mesh = std::move(repaired);
  points = std::move(repaired_points);
  flags = std::move(repaired_flags);
  if (feature_vertices) *feature_vertices = std::move(repaired_features);
  check = chk;
  return st;
}

// The conforming and triangulating post-processes, each checked like the
// extraction: a result that lost the topology is an internal error, never a
// file.
void post_process(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                  const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                  RemeshResult& r) {
  auto verify = [&](const char* step) {
    if (!keeps_topology(m, want_chi, r.mesh, r.vertex_points, &r.check))
      throw InternalError(std::string("the ") + step + " step broke the mesh topology");
  };
  bool changed = false;
  if (o.conforming) {
    changed = true;
    ConformResult c = make_conforming(m, r.mesh, r.vertex_points, r.straight_vertices, o.conform);
    r.mesh = std::move(c.mesh);
    r.vertex_points = std::move(c.vertex_points);
    r.conform = c.stats;
    r.straight_vertices.assign(r.mesh.num_vertices(), 0);
    verify("conforming");
    if (c.stats.other_out > 0)
      throw InternalError(std::to_string(c.stats.other_out) +
                          " polygons with more than four sides could not be split into valid quads and triangles");
  } else if (o.join_t_junctions) {
    // Stopped lines carried on to each other: kept only if the topology
    // checks out (it always should), else the mesh stays as extracted.
    std::vector<char> straight;
    ConformResult c = join_t_junctions(m, r.mesh, r.vertex_points, r.straight_vertices, o.conform, &straight);
    MeshCheck chk;
    if (c.stats.strips > 0 && keeps_topology(m, want_chi, c.mesh, c.vertex_points, &chk)) {
      r.mesh = std::move(c.mesh);
      r.vertex_points = std::move(c.vertex_points);
      r.straight_vertices = std::move(straight);
      r.check = chk;
      r.joined_t_junctions = c.stats.strips;
      changed = true;
    }
  }
  if (o.triangulate) {
    changed = true;
    r.mesh = triangulate_faces(r.mesh);
    r.straight_vertices.assign(r.mesh.num_vertices(), 0);
    verify("triangulating");
  }
  // Cutting polygons into quads and triangles on a curved surface can leave
  // a piece facing away from the surface under it: repair once more (splits
  // and collapses keep the mesh conforming), keeping the unrepaired mesh
  // should the topology check disagree.
  if (o.repair_faces && changed) {
    std::vector<char> marks;
    if (features) marks = feature_marks(m, *features, r.vertex_points);
    const RepairFacesStats st = repair_keeping_topology(m, want_chi, o.repair, grid, r.mesh, r.vertex_points,
                                                        r.straight_vertices, features ? &marks : nullptr, r.check);
    r.repair.splits += st.splits;
    r.repair.collapses += st.collapses;
    r.repair.relocations += st.relocations;
    // What is left is of the mesh kept: the repaired one, or the one repaired before.
    r.repair.after = st.after;
  }
}

void finish_repair(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                   const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                   RemeshResult& r) {
  if (!o.repair_faces || (r.repair.after.inverted.empty() && r.repair.after.degenerate.empty())) return;
  RepairFacesOptions ro = o.repair;
  ro.relocate_along_edges = true;
  std::vector<char> marks;
  if (features) marks = feature_marks(m, *features, r.vertex_points);
  const RepairFacesStats st = repair_keeping_topology(m, want_chi, ro, grid, r.mesh, r.vertex_points,
                                                      r.straight_vertices, features ? &marks : nullptr, r.check);
  r.repair.splits += st.splits;
  r.repair.collapses += st.collapses;
  r.repair.relocations += st.relocations;
  r.repair.after = st.after;
}

void dissolve_valence_two_vertices(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                                   const FeatureSkeleton* features,
                                   const std::shared_ptr<const InputTriangleGrid>& grid, RemeshResult& r) {
  r.valence_two_dissolved = 0;
  if (!o.dissolve_valence_two || o.quads_only || o.triangulate) return;
  // Feature vertices stay, and so does every vertex at an input vertex:
  // extrema, saddles and the vertices of constraint curves, which output
  // edges must draw (crossings of the net lie on input edges and faces).
  std::vector<char> marks;
  if (features) marks = feature_marks(m, *features, r.vertex_points);
  marks.resize(r.mesh.num_vertices(), 0);
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (r.vertex_points[v].kind == SurfacePoint::Kind::Vertex) marks[v] = 1;
  PolyMesh mesh = r.mesh;
  std::vector<SurfacePoint> points = r.vertex_points;
  std::vector<char> flags = r.straight_vertices;
  // Without a grid (no face repair) the pass builds one only when it finds
  // a vertex to judge.
  const DissolveValenceTwoStats st = dissolve_valence_two(m, mesh, points, flags, &marks, o.repair, grid);
  if (st.dissolved == 0) return;
  MeshCheck chk;
  if (!keeps_topology(m, want_chi, mesh, points, &chk)) return;
  r.mesh = std::move(mesh);
  r.vertex_points = std::move(points);
  r.straight_vertices = std::move(flags);
  r.check = chk;
  r.valence_two_dissolved = st.dissolved;
  // The defects left are of this mesh (no face was made worse, a few were
  // made better: a bent side straightened).
  if (o.repair_faces) r.repair.after = find_face_defects(m, r.mesh, o.repair, grid);
}

void split_quads_only(const TriMesh& m, const std::vector<long>& want_chi, const RemeshOptions& o,
                      const FeatureSkeleton* features, const std::shared_ptr<const InputTriangleGrid>& grid,
                      RemeshResult& r) {
  std::vector<char> marks;
  if (features) marks = feature_marks(m, *features, r.vertex_points);
  std::vector<char> new_marks;
  if (o.quads_method == RemeshOptions::QuadsMethod::SplitEveryFace) {
    SplitIntoQuadsResult q =
        split_into_quads(m, r.mesh, r.vertex_points, features, features ? &marks : nullptr, o.quads_split);
    r.mesh = std::move(q.mesh);
    r.vertex_points = std::move(q.vertex_points);
    r.quads_split = q.stats;
    new_marks = std::move(q.feature_vertices);
  } else {
    PairOddFacesResult q =
        pair_odd_faces(m, r.mesh, r.vertex_points, features, features ? &marks : nullptr, o.quads_pairing);
    if (q.stats.unpaired > 0)
      throw InternalError("the pairing of triangles left " + std::to_string(q.stats.unpaired) +
                          " faces that are not quads");
    r.mesh = std::move(q.mesh);
    r.vertex_points = std::move(q.vertex_points);
    r.quads_pairing = q.stats;
    // The report's figures of the split, for both methods: faces cut, new vertices.
    r.quads_split = {};
    r.quads_split.faces_split = q.stats.strip_quads + q.stats.merged_ends + q.stats.centre_splits;
    r.quads_split.edge_vertices = q.stats.edge_vertices;
    r.quads_split.curve_vertices = q.stats.curve_vertices;
    r.quads_split.centre_vertices = q.stats.centre_vertices;
    new_marks = std::move(q.feature_vertices);
  }
  // The ends of stopped lines stay where they were; the new vertices are none.
  r.straight_vertices.resize(r.mesh.num_vertices(), 0);
  if (!keeps_topology(m, want_chi, r.mesh, r.vertex_points, &r.check))
    throw InternalError("the split into quads broke the mesh topology");
  if (!o.repair_faces) return;
  // A diagonal split or a collapse would leave a triangle: only moves along
  // the surface, also part of the way along an edge, as the last repair.
  RepairFacesOptions ro = o.repair;
  ro.split = false;
  ro.collapse = false;
  ro.relocate_along_edges = true;
  const FaceDefects left = find_face_defects(m, r.mesh, ro, grid);
  r.repair.after = left;
  if (left.inverted.empty() && left.degenerate.empty()) return;
  if (features) marks = std::move(new_marks);
  const RepairFacesStats st = repair_keeping_topology(m, want_chi, ro, grid, r.mesh, r.vertex_points,
                                                      r.straight_vertices, features ? &marks : nullptr, r.check);
  r.repair.relocations += st.relocations;
  r.repair.after = st.after;
}

}  // namespace hquad::remesh_detail
