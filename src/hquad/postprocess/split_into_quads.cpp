#include "hquad/postprocess/split_into_quads.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "hquad/errors.h"
#include "hquad/postprocess/local_closest.h"

namespace hquad {

namespace {

std::uint64_t edge_key(Index a, Index b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// How well the quads of a face's split sit with a centre at c: the least,
// over its quads, of the area along the input's normal there (`normal[i]`
// for the quad at corner i, unit) over the sum of the squared side lengths:
// 1/4 for a square, 0 for a quad of no area, below 0 for one turned against
// the surface (a face wrapped round a curved part has no normal of its own
// that would tell).
double centre_score(const std::vector<Vec3>& corner, const std::vector<Vec3>& mid, const Vec3& c,
                    const std::vector<Vec3>& normal) {
  const std::size_t n = corner.size();
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    // The quad (corner i, mid i, c, mid i-1).
    const Vec3 q[4] = {corner[i], mid[i], c, mid[(i + n - 1) % n]};
    Vec3 area = Vec3::Zero();
    double sides = 0;
    for (int k = 0; k < 4; ++k) {
      area += q[k].cross(q[(k + 1) % 4]);
      sides += (q[(k + 1) % 4] - q[k]).squaredNorm();
    }
    worst = std::min(worst, sides > 0 ? 0.5 * area.dot(normal[i]) / sides : -1.0);
  }
  return worst;
}

// Pairs of triangles sharing an edge merged into quads where the quad turns
// one way at every corner (sines against the pair's normal at least
// `min_sine`): a triangle's split has a valence-3 centre and thin quads
// where it is skinny, a quad's a valence-4 one. Greedy in face order, each
// triangle with the neighbour giving the best quad; never across an edge
// whose ends are both feature vertices (it may be a crease) or a vertex of
// three edges (it would be left with two). The merged quad takes the first
// triangle's place; vertices are untouched.
PolyMesh paired_triangles(const PolyMesh& mesh, const std::vector<char>* marks, double min_sine) {
  const std::size_t nf = mesh.num_faces();
  std::unordered_map<std::uint64_t, std::vector<Index>> sides;  // edge -> faces with a side on it
  std::vector<Index> valence(mesh.num_vertices(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) {
      std::vector<Index>& s = sides[edge_key(fv[i], fv[(i + 1) % n])];
      if (s.empty()) {
        ++valence[fv[i]];
        ++valence[fv[(i + 1) % n]];
      }
      s.push_back(Index(f));
    }
  }
  std::vector<std::vector<Index>> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  const bool use_marks = marks && marks->size() == mesh.num_vertices();
  auto turn = [&](const Vec3& prev, const Vec3& at, const Vec3& next, const Vec3& n) {
    const Vec3 u = at - prev, w = next - at;
    const double l = u.norm() * w.norm();
    return l > 0 ? u.cross(w).dot(n) / l : -1.0;
  };
  std::vector<char> used(nf, 0), dropped(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (faces[f].size() != 3 || used[f]) continue;
    double best = min_sine;
    Index best_g = kInvalid;
    std::vector<Index> best_quad;
    for (Index i = 0; i < 3; ++i) {
      const Index a = faces[f][i], b = faces[f][(i + 1) % 3], c = faces[f][(i + 2) % 3];
      const std::vector<Index>& s = sides[edge_key(a, b)];
      if (s.size() != 2 || valence[a] <= 3 || valence[b] <= 3) continue;
      if (use_marks && (*marks)[a] && (*marks)[b]) continue;
      const Index g = s[0] == f ? s[1] : s[0];
      if (g == f || used[g] || faces[g].size() != 3) continue;
      Index d = kInvalid;
      for (Index v : faces[g])
        if (v != a && v != b) d = v;
      if (d == kInvalid || d == c) continue;
      const std::vector<Index> quad = {a, d, b, c};
      const Vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c], &pd = mesh.positions[d];
      Vec3 n = (pb - pa).cross(pc - pa) + (pa - pb).cross(pd - pb);
      if (!(n.norm() > 0)) continue;
      n.normalize();
      const Vec3 q[4] = {pa, pd, pb, pc};
      double worst = 1;
      for (int k = 0; k < 4; ++k) worst = std::min(worst, turn(q[(k + 3) % 4], q[k], q[(k + 1) % 4], n));
      if (worst > best) {
        best = worst;
        best_g = g;
        best_quad = quad;
      }
    }
    if (best_g == kInvalid) continue;
    faces[f] = best_quad;
    used[f] = used[best_g] = 1;
    dropped[best_g] = 1;
    // Its ends lose the edge between the two.
    --valence[best_quad[0]];
    --valence[best_quad[2]];
  }
  PolyMesh out;
  out.positions = mesh.positions;
  for (std::size_t f = 0; f < nf; ++f)
    if (!dropped[f]) out.add_face(faces[f]);
  return out;
}

}  // namespace

std::size_t quads_only_vertex_count(const PolyMesh& given, const std::vector<char>* feature_vertices,
                                    const SplitIntoQuadsOptions& options) {
  const PolyMesh mesh =
      options.pair_triangles ? paired_triangles(given, feature_vertices, options.pair_min_sine) : given;
  std::vector<std::uint64_t> edges;
  edges.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) edges.push_back(edge_key(fv[i], fv[(i + 1) % n]));
  }
  std::sort(edges.begin(), edges.end());
  const std::size_t e = std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
  return mesh.num_vertices() + e + mesh.num_faces();
}

SplitIntoQuadsResult split_into_quads(const TriMesh& m, const PolyMesh& given, const std::vector<SurfacePoint>& points,
                                      const FeatureSkeleton* skeleton, const std::vector<char>* feature_vertices,
                                      const SplitIntoQuadsOptions& options) {
  const PolyMesh mesh =
      options.pair_triangles ? paired_triangles(given, feature_vertices, options.pair_min_sine) : given;
  if (points.size() != mesh.num_vertices())
    throw InternalError("split_into_quads: " + std::to_string(points.size()) + " surface points for " +
                        std::to_string(mesh.num_vertices()) + " vertices");
  const bool marks = feature_vertices && feature_vertices->size() == mesh.num_vertices();
  SplitIntoQuadsResult r;
  r.stats.triangle_pairs = given.num_faces() - mesh.num_faces();
  r.mesh.positions = mesh.positions;
  r.vertex_points = points;
  if (marks) r.feature_vertices = *feature_vertices;
  if (!(options.curve_snap >= 0)) throw OptionError("split_into_quads: curve_snap must be >= 0");
  const std::size_t nf = mesh.num_faces();

  // Face sides per undirected edge: one side is a boundary edge.
  std::unordered_map<std::uint64_t, int> sides;
  sides.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) ++sides[edge_key(fv[i], fv[(i + 1) % n])];
  }
  // The curves an edge midpoint may have to lie on, as input halfedge masks.
  std::vector<char> boundary_halfedge(3 * std::size_t(m.num_faces()), 0);
  for (Index h = 0; h < boundary_halfedge.size(); ++h) boundary_halfedge[h] = m.twin(h) == kInvalid;
  const std::vector<char>* chain_halfedge =
      skeleton && !skeleton->feature_halfedge.empty() ? &skeleton->feature_halfedge : nullptr;

  LocalClosest closest(m);
  auto add_vertex = [&](const SurfacePoint& sp, char mark) {
    r.vertex_points.push_back(sp);
    r.mesh.positions.push_back(sp.position(m) + m.origin());
    if (marks) r.feature_vertices.push_back(mark);
    return Index(r.mesh.positions.size() - 1);
  };
  // Edge midpoints, numbered in the order the faces first meet their edges.
  std::unordered_map<std::uint64_t, Index> midpoint;
  midpoint.reserve(sides.size());
  auto midpoint_of = [&](Index a, Index b) {
    const std::uint64_t key = edge_key(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    bool on_curve = false;
    char mark = 0;
    // A boundary edge of the output follows a boundary loop of the input,
    // an edge between chain vertices may follow a chain: the midpoint goes
    // onto that curve where it runs close to the chord.
    const std::vector<char>* curve = nullptr;
    if (sides[key] == 1) {
      curve = &boundary_halfedge;
    } else if (chain_halfedge && marks && (*feature_vertices)[a] && (*feature_vertices)[b]) {
      curve = chain_halfedge;
      mark = 1;
    }
    const SurfacePoint sp = edge_midpoint(closest, m, points[a], points[b], curve, options.curve_snap, on_curve);
    if (!on_curve) mark = 0;
    r.stats.curve_vertices += on_curve;
    ++r.stats.edge_vertices;
    const Index w = add_vertex(sp, mark);
    midpoint.emplace(key, w);
    return w;
  };
  std::vector<std::vector<Index>> face_mids(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) face_mids[f].push_back(midpoint_of(fv[i], fv[(i + 1) % n]));
  }
  // Face centres after every midpoint: the surface point nearest to the mean
  // of the corners, found from all of them. Where a polygon is far from
  // convex (a reflex corner) that point can fold a quad over; the surface
  // points nearest to points a half and three quarters of the way from it
  // towards each corner and each midpoint are tried too, and the one whose
  // quads sit best is kept (the mean on a tie).
  std::vector<SurfacePoint> seeds;
  std::vector<Vec3> corner, mid, aims, normal;
  std::vector<Vec3> point_normal(r.vertex_points.size());
  for (std::size_t v = 0; v < r.vertex_points.size(); ++v) point_normal[v] = surface_normal(m, r.vertex_points[v]);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    const std::vector<Index>& fm = face_mids[f];
    seeds.clear();
    corner.clear();
    mid.clear();
    Vec3 c = Vec3::Zero();
    normal.clear();
    for (Index i = 0; i < n; ++i) {
      seeds.push_back(points[fv[i]]);
      corner.push_back(points[fv[i]].position(m));
      mid.push_back(r.vertex_points[fm[i]].position(m));
      c += corner.back();
    }
    c /= double(n);
    // The input's normal under the quad at corner i, from its three fixed corners.
    for (Index i = 0; i < n; ++i) {
      Vec3 nq = point_normal[fv[i]] + point_normal[fm[i]] + point_normal[fm[(i + n - 1) % n]];
      normal.push_back(nq.norm() > 0 ? Vec3(nq.normalized()) : nq);
    }
    // Quads turned against the input triangle nearest to their centre (the
    // defect test's and qmeval's view): fewer of them first, then the shape.
    auto turned = [&](const Vec3& at) {
      int count = 0;
      for (Index i = 0; i < n; ++i) {
        const Vec3 q[4] = {corner[i], mid[i], at, mid[(i + n - 1) % n]};
        Vec3 area = Vec3::Zero();
        for (int k = 0; k < 4; ++k) area += q[k].cross(q[(k + 1) % 4]);
        const SurfacePoint under = closest.near(seeds.data(), seeds.size(), 0.25 * (q[0] + q[1] + q[2] + q[3]));
        count += area.dot(surface_normal(m, under)) < 0;
      }
      return count;
    };
    SurfacePoint best = closest.near(seeds.data(), seeds.size(), c);
    double best_score = centre_score(corner, mid, best.position(m), normal);
    int best_turned = options.avoid_turned_quads ? turned(best.position(m)) : 0;
    if (best_score < options.min_centre_shape || best_turned > 0) {
      aims.clear();
      for (double t : {0.5, 0.75})
        for (Index i = 0; i < n; ++i) {
          aims.push_back(c + t * (corner[i] - c));
          aims.push_back(c + t * (mid[i] - c));
        }
      // A face wrapped round a curved part: its corners' mean is far inside,
      // and points between two of its midpoints lie nearer its own patch.
      for (Index i = 0; i < n; ++i)
        for (Index j = i + 2; j < n; ++j) aims.push_back(0.5 * (mid[i] + mid[j]));
      for (const Vec3& aim : aims) {
        const SurfacePoint sp = closest.near(seeds.data(), seeds.size(), aim);
        const double score = centre_score(corner, mid, sp.position(m), normal);
        const int t = options.avoid_turned_quads ? turned(sp.position(m)) : 0;
        if (t < best_turned || (t == best_turned && score > best_score)) {
          best_turned = t;
          best_score = score;
          best = sp;
        }
      }
      ++r.stats.centres_moved;
    }
    const Index centre = add_vertex(best, 0);
    ++r.stats.centre_vertices;
    ++r.stats.faces_split;
    // Corner i keeps the quad (v_i, mid of v_i v_i+1, centre, mid of v_i-1 v_i),
    // turned as the face.
    for (Index i = 0; i < n; ++i) r.mesh.add_face({fv[i], fm[i], centre, fm[(i + n - 1) % n]});
  }
  return r;
}

}  // namespace hquad
