#include "hquad/postprocess/conforming.h"

#include "hquad/postprocess/conforming_internal.h"

#include <vector>

namespace hquad {

using conforming_internal::Context;
using conforming_internal::EdgeSet;
using conforming_internal::MadeStrip;
using conforming_internal::Polygon;
using conforming_internal::Split;
using conforming_internal::best_split;
using conforming_internal::check_inputs;
using conforming_internal::count_output;
using conforming_internal::make_context;
using conforming_internal::make_strips;

ConformResult join_t_junctions(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& vertex_points,
                               const std::vector<char>& straight_vertices, const ConformOptions& options,
                               std::vector<char>* straight_out) {
  check_inputs(input, mesh, vertex_points, straight_vertices, options);
  Context c = make_context(input, vertex_points, straight_vertices, options);
  const std::size_t nf = mesh.num_faces();
  std::vector<Polygon> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  const std::vector<Polygon> original = faces;
  ConformResult all;
  all.mesh.positions = mesh.positions;
  all.vertex_points = vertex_points;
  std::vector<MadeStrip> strips;
  make_strips(input, c, faces, all, &strips);
  // A strip is kept only if every face of it splits into good quads along
  // the carried-on line; otherwise its faces stay as they were.
  EdgeSet edges(faces);
  std::vector<std::vector<Polygon>> pieces(nf);
  std::vector<char> straight = c.straight;
  std::size_t kept = 0;
  for (const MadeStrip& st : strips) {
    std::vector<Split> splits;
    bool good = true;
    for (Index f : st.faces) {
      splits.push_back(best_split(c, edges, faces[f]));
      const Split& sp = splits.back();
      good = good && sp.possible && sp.cost.invalid() == 0 && sp.cost.triangles == 0 && sp.cost.poor == 0;
    }
    if (!good) continue;
    ++kept;
    for (std::size_t k = 0; k < st.faces.size(); ++k) {
      pieces[st.faces[k]] = splits[k].pieces;
      for (const Polygon& q : splits[k].pieces) edges.insert_face(q.data(), q.size());
    }
    for (Index v : st.ends) straight[v] = 0;
  }
  // The output, without the vertices of strips given up.
  ConformResult r;
  std::vector<Index> id(c.pos.size(), kInvalid);
  std::vector<char> straight_kept;
  auto use = [&](Index v) {
    if (id[v] == kInvalid) {
      id[v] = Index(r.mesh.positions.size());
      r.mesh.positions.push_back(all.mesh.positions[v]);
      r.vertex_points.push_back(all.vertex_points[v]);
      straight_kept.push_back(straight[v]);
    }
    return id[v];
  };
  for (Index v = 0; v < vertex_points.size(); ++v) use(v);  // the input's vertices keep their indices
  for (std::size_t f = 0; f < nf; ++f) {
    const std::vector<Polygon> own = {original[f]};
    for (const Polygon& q : pieces[f].empty() ? own : pieces[f]) {
      Polygon out;
      for (Index v : q) out.push_back(use(v));
      r.mesh.add_face(out);
    }
    if (!pieces[f].empty() && pieces[f].size() > 1) ++r.stats.split_polygons;
  }
  r.stats.strips = kept;
  r.stats.added_vertices = r.mesh.positions.size() - vertex_points.size();
  count_output(make_context(input, r.vertex_points, straight_kept, options), r);
  if (straight_out) *straight_out = straight_kept;
  return r;
}

}  // namespace hquad
