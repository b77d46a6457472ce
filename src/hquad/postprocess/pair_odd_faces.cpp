#include "hquad/postprocess/pair_odd_faces.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <tuple>

#include "hquad/errors.h"
#include "hquad/postprocess/local_closest.h"

namespace hquad {

namespace {

std::uint64_t edge_key(Index a, Index b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// Face sides: side s = face_start[f] + i runs from corner i to corner i+1.
struct Sides {
  std::vector<Index> face;  // side -> its face
  std::vector<Index> opp;   // side -> the other face's side on that edge, kInvalid on the boundary
};

Sides face_sides(const PolyMesh& mesh) {
  Sides s;
  const std::size_t ns = mesh.face_vertices.size();
  s.face.resize(ns);
  s.opp.assign(ns, kInvalid);
  std::vector<std::pair<std::uint64_t, Index>> keyed(ns);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    for (Index i = 0; i < n; ++i) {
      const Index side = mesh.face_start[f] + i;
      s.face[side] = Index(f);
      keyed[side] = {edge_key(fv[i], fv[(i + 1) % n]), side};
    }
  }
  std::sort(keyed.begin(), keyed.end());
  // Only edges of exactly two sides pair up; a non-manifold edge (a checked
  // output has none) is treated as boundary and ends strips.
  for (std::size_t i = 0; i < ns;) {
    std::size_t j = i;
    while (j < ns && keyed[j].first == keyed[i].first) ++j;
    if (j - i == 2) {
      s.opp[keyed[i].second] = keyed[i + 1].second;
      s.opp[keyed[i + 1].second] = keyed[i].second;
    }
    i = j;
  }
  return s;
}

struct Strip {
  Index t = kInvalid;       // the triangle it starts at
  Index u = kInvalid;       // the triangle it ends at; kInvalid: the boundary
  std::vector<Index> cut;   // sides cut: cut[0] is t's, cut[i] the side quads[i-1] is left through
  std::vector<Index> quads; // the quads crossed, in order
  double cost = 0;
};

// The strips, their choice and how each end is made (all combinatorial).
struct Plan {
  Sides sides;
  std::vector<Strip> strips;
  std::vector<char> chosen;
  std::vector<int> ends;       // per face: chosen strip ends at it (triangles)
  std::vector<int> crossings;  // per face: chosen strips crossing it (quads)
  std::vector<char> merged;    // per face: a triangle merged away by its strip
  std::vector<char> merge_start, merge_end;  // per strip: its end merged
  std::size_t new_vertices = 0, unpaired = 0;
};

Index apex(const PolyMesh& mesh, const Sides& s, Index side) {
  const Index f = s.face[side];
  return mesh.face(f)[(side - mesh.face_start[f] + 2) % 3];
}

bool chain_side(const PolyMesh& mesh, const std::vector<char>* marks, Index side) {
  if (!marks) return false;
  // The side's face is found from the offsets: side s of face f.
  const auto it = std::upper_bound(mesh.face_start.begin(), mesh.face_start.end(), side);
  const std::size_t f = std::size_t(it - mesh.face_start.begin()) - 1;
  const Index n = mesh.face_size(f), i = side - mesh.face_start[f];
  return (*marks)[mesh.face(f)[i]] && (*marks)[mesh.face(f)[(i + 1) % n]];
}

bool contains(const PolyMesh& mesh, Index f, Index v) {
  const Index* fv = mesh.face(f);
  return std::find(fv, fv + mesh.face_size(f), v) != fv + mesh.face_size(f);
}

// The minimum spanning forest of the strip graph (triangles and one node
// for the boundary), the T-join of its trees (a node's edge to its parent
// is chosen when the tree below it has an odd number of triangles), then
// cycles flipped while that shortens the strips.
void choose_strips(Plan& p, std::size_t num_triangles, const std::vector<Index>& node_of,
                   const PairOddFacesOptions& o) {
  const std::size_t nn = num_triangles + 1, boundary = num_triangles, ne = p.strips.size();
  auto a_of = [&](std::size_t e) { return node_of[p.strips[e].t]; };
  auto b_of = [&](std::size_t e) {
    return p.strips[e].u == kInvalid ? Index(boundary) : node_of[p.strips[e].u];
  };
  std::vector<std::size_t> order(ne);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return p.strips[x].cost < p.strips[y].cost; });
  std::vector<Index> uf(nn);
  std::iota(uf.begin(), uf.end(), 0);
  auto find = [&](Index x) {
    while (uf[x] != x) x = uf[x] = uf[uf[x]];
    return x;
  };
  std::vector<char> tree(ne, 0);
  std::vector<std::vector<std::pair<Index, std::size_t>>> adj(nn);
  for (std::size_t e : order) {
    const Index a = a_of(e), b = b_of(e);
    const Index ra = find(a), rb = find(b);
    if (ra == rb) continue;
    uf[ra] = rb;
    tree[e] = 1;
    adj[a].push_back({b, e});
    adj[b].push_back({a, e});
  }
  // Rooted trees, the boundary's first: it takes any parity left over.
  std::vector<Index> parent(nn, kInvalid), depth(nn, 0), bfs;
  std::vector<std::size_t> parent_edge(nn, 0);
  std::vector<char> seen(nn, 0);
  std::vector<Index> roots;
  auto grow = [&](Index root) {
    roots.push_back(root);
    seen[root] = 1;
    std::size_t head = bfs.size();
    bfs.push_back(root);
    for (; head < bfs.size(); ++head) {
      const Index v = bfs[head];
      for (const auto& [w, e] : adj[v])
        if (!seen[w]) {
          seen[w] = 1;
          parent[w] = v;
          parent_edge[w] = e;
          depth[w] = depth[v] + 1;
          bfs.push_back(w);
        }
    }
  };
  grow(Index(boundary));
  for (Index v = 0; v < nn; ++v)
    if (!seen[v]) grow(v);
  std::vector<char> need(nn, 0);
  for (std::size_t v = 0; v < num_triangles; ++v) need[v] = 1;
  p.chosen.assign(ne, 0);
  for (std::size_t k = bfs.size(); k-- > 0;) {
    const Index v = bfs[k];
    if (parent[v] == kInvalid || !need[v]) continue;
    p.chosen[parent_edge[v]] = 1;
    need[parent[v]] ^= 1;
  }
  for (Index r : roots)
    if (r != boundary && need[r]) ++p.unpaired;
  // A strip outside the tree closes a cycle with the tree path between its
  // ends; flipping the choice along a cycle keeps every node's parity.
  std::vector<std::size_t> cycle;
  for (int round = 0; round < o.improvement_rounds; ++round) {
    bool better = false;
    for (std::size_t e = 0; e < ne; ++e) {
      if (tree[e]) continue;
      Index x = a_of(e), y = b_of(e);
      cycle.assign(1, e);
      while (x != y) {
        if (depth[x] < depth[y]) std::swap(x, y);
        cycle.push_back(parent_edge[x]);
        x = parent[x];
      }
      double delta = 0;
      for (std::size_t c : cycle) delta += p.chosen[c] ? -p.strips[c].cost : p.strips[c].cost;
      if (delta < -1e-9) {
        for (std::size_t c : cycle) p.chosen[c] ^= 1;
        better = true;
      }
    }
    if (!better) break;
  }
}

Plan make_plan(const PolyMesh& mesh, const std::vector<char>* marks, const PairOddFacesOptions& o) {
  Plan p;
  p.sides = face_sides(mesh);
  const Sides& s = p.sides;
  const std::size_t nf = mesh.num_faces();
  std::vector<Index> node_of(nf, kInvalid);
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < nf; ++f)
    if (mesh.face_size(f) == 3) node_of[f] = Index(triangles++);
  // Valence (distinct edges) of every vertex, and which lie on the boundary
  // (their valence is not counted: qmeval counts interior vertices).
  std::vector<int> valence(mesh.num_vertices(), 0);
  std::vector<char> on_boundary(mesh.num_vertices(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    for (Index i = 0; i < n; ++i) {
      const Index side = mesh.face_start[f] + i, a = mesh.face(f)[i], b = mesh.face(f)[(i + 1) % n];
      if (s.opp[side] == kInvalid) on_boundary[a] = on_boundary[b] = 1;
      if (s.opp[side] == kInvalid || side < s.opp[side]) {
        ++valence[a];
        ++valence[b];
      }
    }
  }
  auto irregular = [&](Index v, int change) {
    return on_boundary[v] ? 0 : int(valence[v] + change != 4) - int(valence[v] != 4);
  };
  // Irregular vertices a merge across `side` (of a triangle) adds.
  auto merge_change = [&](Index side, bool apex_gains) {
    const Index f = s.face[side], i = side - mesh.face_start[f];
    const Index* fv = mesh.face(f);
    return irregular(fv[i], -1) + irregular(fv[(i + 1) % 3], -1) + (apex_gains ? irregular(fv[(i + 2) % 3], 1) : 0);
  };
  // Every triangle side starts a strip (a strip from t to u is traced once,
  // from the lower of its two end sides). The walk is reversible, so it
  // cannot cycle without coming back to its start, a triangle: it ends.
  for (std::size_t f = 0; f < nf; ++f) {
    if (mesh.face_size(f) != 3) continue;
    for (Index i = 0; i < 3; ++i) {
      Strip st;
      st.t = Index(f);
      const Index start = mesh.face_start[f] + i;
      Index side = start;
      st.cut.push_back(side);
      double chains = chain_side(mesh, marks, side);
      for (std::size_t steps = 0;; ++steps) {
        const Index o_side = s.opp[side];
        if (o_side == kInvalid || steps > 2 * nf) break;
        const Index g = s.face[o_side];
        if (mesh.face_size(g) == 3) {
          st.u = g;
          break;
        }
        st.quads.push_back(g);
        side = mesh.face_start[g] + (o_side - mesh.face_start[g] + 2) % 4;
        st.cut.push_back(side);
        chains += chain_side(mesh, marks, side);
      }
      if (st.u == st.t) continue;  // back to itself: of no use for the parity
      if (st.u == kInvalid && s.opp[st.cut.back()] != kInvalid) continue;  // ran too long (not expected)
      if (st.u != kInvalid && s.opp[st.cut.back()] < start) continue;  // the same strip, traced from its other end
      const bool start_straight = chain_side(mesh, marks, st.cut.front()) || (st.u == kInvalid && st.quads.empty());
      const bool end_straight = st.u != kInvalid && chain_side(mesh, marks, st.cut.back());
      st.cost = double(st.quads.size()) + 1.0 + o.chain_crossing_cost * chains +
                o.straight_corner_cost * (double(start_straight) + double(end_straight));
      // Two triangles merged into a quad keep their far corners' valence.
      const bool apex_gains = !st.quads.empty();
      if (!start_straight) st.cost += o.valence_cost * merge_change(st.cut.front(), apex_gains);
      if (st.u != kInvalid && !end_straight)
        st.cost += o.valence_cost * merge_change(s.opp[st.cut.back()], apex_gains);
      p.strips.push_back(std::move(st));
    }
  }
  choose_strips(p, triangles, node_of, o);
  p.ends.assign(nf, 0);
  p.crossings.assign(nf, 0);
  for (std::size_t e = 0; e < p.strips.size(); ++e) {
    if (!p.chosen[e]) continue;
    const Strip& st = p.strips[e];
    ++p.ends[st.t];
    if (st.u != kInvalid) ++p.ends[st.u];
    for (Index q : st.quads) ++p.crossings[q];
  }
  // Which ends are merged into the quad (or triangle) beyond. A merge takes
  // the side's edge from both its ends: never from an interior vertex of
  // three edges or fewer (two would leave a straight corner of two edges,
  // one a vertex inside a face; fandisk had one) nor from a boundary vertex
  // of two, counted as the merges are made.
  auto side_ends = [&](Index side) {
    const Index f = s.face[side], i = side - mesh.face_start[f], n = mesh.face_size(f);
    return std::make_pair(mesh.face(f)[i], mesh.face(f)[(i + 1) % n]);
  };
  auto can_take_edge = [&](Index side) {
    const auto [a, b] = side_ends(side);
    return valence[a] > 3 - on_boundary[a] && valence[b] > 3 - on_boundary[b];
  };
  auto take_edge = [&](Index side) {
    const auto [a, b] = side_ends(side);
    --valence[a];
    --valence[b];
  };
  p.merged.assign(nf, 0);
  p.merge_start.assign(p.strips.size(), 0);
  p.merge_end.assign(p.strips.size(), 0);
  for (std::size_t e = 0; e < p.strips.size(); ++e) {
    if (!p.chosen[e]) continue;
    const Strip& st = p.strips[e];
    const Index c = apex(mesh, s, st.cut.front());
    const bool t_ok = p.ends[st.t] == 1 && !chain_side(mesh, marks, st.cut.front());
    if (st.quads.empty()) {
      if (st.u == kInvalid) continue;
      const Index d = apex(mesh, s, s.opp[st.cut.front()]);
      if (t_ok && p.ends[st.u] == 1 && c != d && can_take_edge(st.cut.front())) {
        p.merge_start[e] = p.merge_end[e] = 1;
        take_edge(st.cut.front());
      }
      continue;
    }
    const Index q0 = st.quads.front(), qk = st.quads.back();
    p.merge_start[e] = t_ok && p.crossings[q0] == 1 && !contains(mesh, q0, c) && can_take_edge(st.cut.front());
    if (p.merge_start[e]) take_edge(st.cut.front());
    if (st.u != kInvalid) {
      const Index d = apex(mesh, s, s.opp[st.cut.back()]);
      p.merge_end[e] = p.ends[st.u] == 1 && !chain_side(mesh, marks, st.cut.back()) && p.crossings[qk] == 1 &&
                       !contains(mesh, qk, d) && !(st.quads.size() == 1 && p.merge_start[e] && c == d) &&
                       can_take_edge(st.cut.back());
      if (p.merge_end[e]) take_edge(st.cut.back());
    }
  }
  for (std::size_t e = 0; e < p.strips.size(); ++e) {
    if (!p.chosen[e]) continue;
    const Strip& st = p.strips[e];
    if (p.merge_start[e]) p.merged[st.t] = 1;
    if (p.merge_end[e]) p.merged[st.u] = 1;
    // Every side cut gets a new vertex but those merged across (a strip of
    // no quads has one side, which both its merged ends remove).
    if (st.quads.empty())
      p.new_vertices += p.merge_start[e] ? 0 : 1;
    else
      p.new_vertices += st.cut.size() - std::size_t(p.merge_start[e]) - std::size_t(p.merge_end[e]);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (mesh.face_size(f) == 3 && p.ends[f] == 3) ++p.new_vertices;
    if (mesh.face_size(f) == 4 && p.crossings[f] >= 2) ++p.new_vertices;
  }
  return p;
}

bool tri_quad_only(const PolyMesh& mesh) {
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if (mesh.face_size(f) != 3 && mesh.face_size(f) != 4) return false;
  return true;
}

}  // namespace

std::size_t pair_odd_faces_vertex_count(const PolyMesh& mesh, const std::vector<char>* feature_vertices,
                                        const PairOddFacesOptions& options) {
  if (!tri_quad_only(mesh)) return mesh.num_vertices();
  const bool marks = feature_vertices && feature_vertices->size() == mesh.num_vertices();
  return mesh.num_vertices() + make_plan(mesh, marks ? feature_vertices : nullptr, options).new_vertices;
}

PairOddFacesResult pair_odd_faces(const TriMesh& m, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                                  const FeatureSkeleton* skeleton, const std::vector<char>* feature_vertices,
                                  const PairOddFacesOptions& options) {
  if (points.size() != mesh.num_vertices())
    throw InternalError("pair_odd_faces: " + std::to_string(points.size()) + " surface points for " +
                        std::to_string(mesh.num_vertices()) + " vertices");
  if (!tri_quad_only(mesh)) throw InternalError("pair_odd_faces: the mesh has faces that are neither quads nor triangles");
  if (!(options.curve_snap >= 0) || !(options.chain_crossing_cost >= 0) || !(options.straight_corner_cost >= 0))
    throw OptionError("pair_odd_faces: curve_snap and the costs must be >= 0");
  const bool marks = feature_vertices && feature_vertices->size() == mesh.num_vertices();
  const Plan p = make_plan(mesh, marks ? feature_vertices : nullptr, options);
  const Sides& s = p.sides;
  PairOddFacesResult r;
  r.mesh.positions = mesh.positions;
  r.vertex_points = points;
  if (marks) r.feature_vertices = *feature_vertices;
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
  auto corner = [&](Index side, Index k) {  // corner k of side's face, counted from the side's start
    const Index f = s.face[side];
    return mesh.face(f)[(side - mesh.face_start[f] + k) % mesh.face_size(f)];
  };
  // The point on every side a chosen strip cuts: a new vertex, or the far
  // corner of a triangle merged across it (seen from the quad only).
  std::vector<Index> point(mesh.face_vertices.size(), kInvalid);
  auto cut_side = [&](Index side) {
    const Index a = corner(side, 0), b = corner(side, 1);
    const Index o = s.opp[side];
    const std::vector<char>* curve = nullptr;
    char mark = 0;
    if (o == kInvalid) {
      curve = &boundary_halfedge;
    } else if (chain_halfedge && marks && (*feature_vertices)[a] && (*feature_vertices)[b]) {
      curve = chain_halfedge;
      mark = 1;
    }
    bool on_curve = false;
    const SurfacePoint sp = edge_midpoint(closest, m, points[a], points[b], curve, options.curve_snap, on_curve);
    const Index w = add_vertex(sp, on_curve ? mark : 0);
    r.stats.curve_vertices += on_curve;
    ++r.stats.edge_vertices;
    point[side] = w;
    if (o != kInvalid) point[o] = w;
  };
  std::vector<std::vector<Index>> merged_quads;  // two adjacent triangles ending one strip
  for (std::size_t e = 0; e < p.strips.size(); ++e) {
    if (!p.chosen[e]) continue;
    const Strip& st = p.strips[e];
    ++r.stats.strips;
    r.stats.strip_quads += st.quads.size();
    if (st.quads.empty() && p.merge_start[e]) {
      // Triangles (x, y, c) and (y, x, d): the quad (y, c, x, d).
      const Index side = st.cut.front();
      merged_quads.push_back({corner(side, 1), corner(side, 2), corner(side, 0), apex(mesh, s, s.opp[side])});
      r.stats.merged_ends += 2;
      continue;
    }
    for (std::size_t i = 0; i < st.cut.size(); ++i) {
      const Index side = st.cut[i];
      if (i == 0 && p.merge_start[e]) {
        point[s.opp[side]] = apex(mesh, s, side);
        ++r.stats.merged_ends;
      } else if (i + 1 == st.cut.size() && p.merge_end[e]) {
        point[side] = apex(mesh, s, s.opp[side]);
        ++r.stats.merged_ends;
      } else {
        cut_side(side);
      }
    }
  }
  auto centre_of = [&](const std::vector<Index>& ring) {
    std::vector<SurfacePoint> seeds;
    Vec3 c = Vec3::Zero();
    for (Index v : ring) {
      seeds.push_back(r.vertex_points[v]);
      c += r.vertex_points[v].position(m);
    }
    c /= double(ring.size());
    ++r.stats.centre_vertices;
    ++r.stats.centre_splits;
    return add_vertex(closest.near(seeds.data(), seeds.size(), c), 0);
  };
  std::vector<Index> ring;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    const Index s0 = mesh.face_start[f];
    Index cuts = 0;
    for (Index i = 0; i < n; ++i) cuts += point[s0 + i] != kInvalid;
    if (n == 3 && p.merged[f]) continue;
    if (cuts == 0) {
      if (n == 3) ++r.stats.unpaired;
      r.mesh.add_face(fv, n);
      continue;
    }
    if (n == 4 && cuts == 2) {
      const Index j = point[s0] != kInvalid ? 0 : 1;
      if (point[s0 + j + 2] == kInvalid) throw InternalError("pair_odd_faces: a strip turned inside a quad");
      const Index pj = point[s0 + j], pk = point[s0 + j + 2];
      r.mesh.add_face({pj, fv[j + 1], fv[(j + 2) % 4], pk});
      r.mesh.add_face({pk, fv[(j + 3) % 4], fv[j], pj});
      continue;
    }
    if (cuts == n) {  // a triangle ending three strips, a quad crossed twice
      ring.assign(fv, fv + n);
      for (Index i = 0; i < n; ++i) ring.push_back(point[s0 + i]);
      const Index c = centre_of(ring);
      for (Index i = 0; i < n; ++i) r.mesh.add_face({fv[i], point[s0 + i], c, point[s0 + (i + n - 1) % n]});
      continue;
    }
    if (n == 3 && cuts == 1) {  // a straight corner at the new vertex
      ++r.stats.straight_corners;
      ring.clear();
      for (Index i = 0; i < n; ++i) {
        ring.push_back(fv[i]);
        if (point[s0 + i] != kInvalid) ring.push_back(point[s0 + i]);
      }
      r.mesh.add_face(ring);
      continue;
    }
    // Two ends at one triangle: only where no strip set pairs every triangle.
    ++r.stats.unpaired;
    ring.clear();
    for (Index i = 0; i < n; ++i) {
      ring.push_back(fv[i]);
      if (point[s0 + i] != kInvalid) ring.push_back(point[s0 + i]);
    }
    r.mesh.add_face(ring);
  }
  for (const auto& q : merged_quads) r.mesh.add_face(q);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) r.stats.triangles += mesh.face_size(f) == 3;
  return r;
}

}  // namespace hquad
