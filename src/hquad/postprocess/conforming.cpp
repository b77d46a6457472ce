#include "hquad/postprocess/conforming.h"

#include "hquad/postprocess/conforming_internal.h"

#include <cmath>
#include <string>
#include <vector>

#include "hquad/errors.h"
#include "hquad/mesh/triangulate_polygon.h"

namespace hquad::conforming_internal {

namespace {

// Builds the output face by face, recomputing each split against the edges
// made so far so no diagonal is created twice.
class Builder {
 public:
  Builder(const Context& c, EdgeSet& edges, ConformResult& r) : c_(c), edges_(edges), r_(r) {}

  void single(const Polygon& p) {
    const ConformOptions& o = *c_.options;
    if (p.size() > o.max_polygon_size) {
      ++r_.stats.ear_clipped;
      ++r_.stats.split_polygons;
      for (const Triangle& t : triangulate_polygon(c_.pos, p.data(), p.size())) emit({t[0], t[1], t[2]});
      return;
    }
    Split s = best_split(c_, edges_, p);
    if (s.possible && s.cost.invalid() > 0 && p.size() > 4) {
      // The input normals at the corners disagree so much (a polygon wrapped
      // around a thin part) that no split agrees with them: split it so the
      // pieces agree with the polygon itself, which is no worse than it was;
      // failing that, take the split with the fewest misaligned triangles,
      // since a polygon of more than four sides is no output at all.
      const Vec3 own = newell_normal(c_, p.data(), p.size());
      Split t = best_split(c_, edges_, p, &own);
      if (t.possible && t.cost.invalid() == 0) {
        ++r_.stats.fallback_splits;
        r_.stats.fallback_faces += t.pieces.size();
        emit_split(p, t);
        return;
      }
      // Every split has a degenerate piece when the polygon itself has
      // coincident or collinear corners; the fewest such pieces carry that
      // defect on, unless the caller wants to see the polygon instead.
      if (s.cost.degenerate == 0 || !c_.options->keep_unsplittable) {
        ++r_.stats.forced_splits;
        r_.stats.fallback_faces += s.pieces.size();
        emit_split(p, s);
        return;
      }
    }
    if (!s.possible || s.cost.invalid() > 0) {
      // Every way to split it is invalid (a quad or triangle is kept as it
      // is; a larger polygon only with keep_unsplittable, or when every chord
      // is an edge already): keep it and let the caller see it.
      if (p.size() > 4) ++r_.stats.unsplit_polygons;
      emit(p);
      return;
    }
    emit_split(p, s);
  }

  // Tries the merged group; falls back to its faces one by one when, against
  // the edges as they are now, the merge no longer pays.
  void group(const std::vector<Polygon>& faces, const std::vector<Index>& g) {
    const Split merged = split_group(c_, edges_, faces, g);
    Cost separate;
    for (Index f : g) separate += cost_or_worst(best_split(c_, edges_, faces[f]));
    if (!merged.possible || merged.cost.invalid() > 0 || !merged.cost.counts_less(separate)) {
      ++r_.stats.ungrouped;
      for (Index f : g) single(faces[f]);
      return;
    }
    Polygon unused;
    std::vector<Edge> removed;
    merge_group(faces, g, &unused, &removed);
    for (const Edge& e : removed) edges_.erase(e.first, e.second);
    ++r_.stats.merged_groups;
    r_.stats.merged_faces += g.size();
    ++r_.stats.split_polygons;
    for (const Polygon& q : merged.pieces) emit(q);
  }

 private:
  void emit_split(const Polygon& p, const Split& s) {
    if (s.pieces.size() > 1) {
      ++r_.stats.split_polygons;
      if (p.size() == 4) ++r_.stats.split_quads;
    }
    for (const Polygon& q : s.pieces) emit(q);
  }

  void emit(const Polygon& p) {
    r_.mesh.add_face(p);
    edges_.insert_face(p.data(), p.size());
  }
  const Context& c_;
  EdgeSet& edges_;
  ConformResult& r_;
};

}  // namespace

void count_output(const Context& c, ConformResult& r) {
  const ConformOptions& o = *c.options;
  ConformStats& st = r.stats;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index n = r.mesh.face_size(f);
    const FaceShape s = measure_face(c, r.mesh.face(f), n);
    if (n == 3)
      ++st.triangles_out;
    else if (n == 4)
      ++st.quads_out;
    else
      ++st.other_out;
    if (n == 4 && s.min_sine < o.min_quad_sine) ++st.poor_quads_out;
    st.inverted_out += s.inverted;
    // Only triangles and quads: a kept polygon's straight corners are not degeneracy.
    st.degenerate_out += n <= 4 && !(s.min_sine > o.degenerate_sine);
    st.straight_corners_out += s.straight_corners;
  }
}

void check_inputs(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                  const std::vector<char>& straight, const ConformOptions& o) {
  mesh.validate();
  if (points.size() != mesh.num_vertices())
    throw InputError("make_conforming: " + std::to_string(points.size()) + " surface points for " +
                     std::to_string(mesh.num_vertices()) + " vertices");
  if (!straight.empty() && straight.size() != mesh.num_vertices())
    throw InputError("make_conforming: " + std::to_string(straight.size()) + " straight-vertex flags for " +
                     std::to_string(mesh.num_vertices()) + " vertices");
  if (!(o.min_quad_sine >= 0 && o.min_quad_sine < 1) || !(o.degenerate_sine >= 0 && o.degenerate_sine < 1) ||
      !(o.straight_angle_deg > 0 && o.straight_angle_deg <= 180) || !(o.straight_penalty >= 0) ||
      !(o.max_normal_angle_deg > 0 && o.max_normal_angle_deg <= 90) ||
      !(o.group_min_sine >= 0 && o.group_min_sine < 1) ||
      !(o.feature_angle_deg > 0 && o.feature_angle_deg <= 180) || o.max_bridge_faces > 8 ||
      o.max_polygon_size < 4)
    throw OptionError("make_conforming: options out of range");
  for (const SurfacePoint& p : points) p.validate(input);
}

Context make_context(const TriMesh& input, const std::vector<SurfacePoint>& vertex_points,
                     const std::vector<char>& straight_vertices, const ConformOptions& options) {
  Context c;
  c.options = &options;
  c.straight = straight_vertices.empty() ? std::vector<char>(vertex_points.size(), 0) : straight_vertices;
  c.straight_cos = std::cos(options.straight_angle_deg * kPi / 180.0);
  c.normal_cos = std::cos(options.max_normal_angle_deg * kPi / 180.0);
  c.pos.reserve(vertex_points.size());
  c.normal.reserve(vertex_points.size());
  for (const SurfacePoint& p : vertex_points) {
    c.pos.push_back(p.position(input));
    c.normal.push_back(surface_normal(input, p));
  }
  return c;
}

}  // namespace hquad::conforming_internal

namespace hquad {

using conforming_internal::Builder;
using conforming_internal::Context;
using conforming_internal::EdgeSet;
using conforming_internal::Polygon;
using conforming_internal::check_inputs;
using conforming_internal::count_output;
using conforming_internal::group_faces;
using conforming_internal::make_context;
using conforming_internal::make_strips;

ConformResult make_conforming(const TriMesh& input, const PolyMesh& mesh,
                              const std::vector<SurfacePoint>& vertex_points,
                              const std::vector<char>& straight_vertices, const ConformOptions& options) {
  check_inputs(input, mesh, vertex_points, straight_vertices, options);
  Context c = make_context(input, vertex_points, straight_vertices, options);

  const std::size_t nf = mesh.num_faces();
  std::vector<Polygon> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));

  ConformResult r;
  r.mesh.positions = mesh.positions;
  r.vertex_points = vertex_points;
  if (options.strips) {
    const std::size_t before = c.pos.size();
    r.stats.strips = make_strips(input, c, faces, r);
    r.stats.added_vertices = c.pos.size() - before;
  }
  std::vector<Index> group_of(nf, kInvalid);
  std::vector<std::vector<Index>> groups;
  if (options.pair_faces) {
    EdgeSet edges(faces);
    groups = group_faces(c, edges, faces, group_of);
  }
  EdgeSet edges(faces);
  Builder build(c, edges, r);
  // Each group is built where its first face was, so output order follows input order.
  std::vector<char> done(groups.size(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index g = group_of[f];
    if (g == kInvalid) {
      build.single(faces[f]);
    } else if (!done[g]) {
      done[g] = 1;
      build.group(faces, groups[g]);
    }
  }
  count_output(c, r);
  return r;
}

}  // namespace hquad
