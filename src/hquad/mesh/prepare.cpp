#include "hquad/mesh/prepare.h"

#include "hquad/mesh/union_find.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include <tbb/parallel_sort.h>

#include "hquad/errors.h"
#include "hquad/mesh/pair_halfedges.h"
#include "hquad/mesh/triangulate_polygon.h"

namespace hquad {

namespace {

// Twice the area below this fraction of the longest edge squared means the
// three corners are collinear to within double rounding: cot weights and
// gradients of such a face are meaningless.
constexpr double kCollinear = 1e-12;

std::string vertex_pair(Index a, Index b) {
  return "vertices " + std::to_string(a) + " and " + std::to_string(b) + " (0-based)";
}

// Union-find of referenced vertices closer than `tol` (absolute). Points are
// bucketed in cells several times the tolerance wide, so most points need no
// neighbour-cell lookup at all.
void weld_vertices(const std::vector<Vec3>& pos, const std::vector<char>& referenced, double tol,
                   std::vector<Index>& parent) {
  struct Entry {
    std::int64_t x, y, z;
    Index v;
  };
  const double width = tol * 16.0;
  std::vector<Entry> entries;
  entries.reserve(pos.size());
  for (Index v = 0; v < pos.size(); ++v) {
    if (!referenced[v]) continue;
    entries.push_back({std::int64_t(std::floor(pos[v].x() / width)), std::int64_t(std::floor(pos[v].y() / width)),
                       std::int64_t(std::floor(pos[v].z() / width)), v});
  }
  auto key_less = [](const Entry& a, const Entry& b) {
    return std::tie(a.x, a.y, a.z, a.v) < std::tie(b.x, b.y, b.z, b.v);
  };
  // Keys are distinct (the vertex id is the last one), so the parallel sort
  // gives the serial order.
  tbb::parallel_sort(entries.begin(), entries.end(), key_less);
  const double tol2 = tol * tol;
  // A cell's points are one run of the sorted entries: a point's own cell is
  // the run it is in, and the rare neighbour cell (a point within tol of its
  // cell's side) is found by binary search, so no map of cells is built.
  auto same_cell = [](const Entry& a, const Entry& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  auto cell_less = [](const Entry& a, const Entry& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  Index run_start = 0;
  for (Index i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    if (i > 0 && !same_cell(e, entries[i - 1])) run_start = i;
    const Vec3& p = pos[e.v];
    int lo[3], hi[3];
    const std::int64_t c[3] = {e.x, e.y, e.z};
    for (int d = 0; d < 3; ++d) {
      const double rel = p[d] - double(c[d]) * width;
      lo[d] = rel < tol ? -1 : 0;
      hi[d] = width - rel < tol ? 1 : 0;
    }
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          const Entry k{e.x + dx, e.y + dy, e.z + dz, 0};
          const Index start = dx == 0 && dy == 0 && dz == 0
                                  ? run_start
                                  : Index(std::lower_bound(entries.begin(), entries.end(), k, cell_less) -
                                          entries.begin());
          for (Index j = start; j < entries.size() && same_cell(entries[j], k); ++j) {
            const Index w = entries[j].v;
            if (w < e.v && (pos[w] - p).squaredNorm() <= tol2) unite(parent, e.v, w);
          }
        }
  }
}

double twice_area(const std::vector<Vec3>& pos, const Triangle& t) {
  return (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm();
}

bool is_collinear(const std::vector<Vec3>& pos, const Triangle& t) {
  double l2 = 0;
  for (int i = 0; i < 3; ++i) l2 = std::max(l2, (pos[t[(i + 1) % 3]] - pos[t[i]]).squaredNorm());
  return !(twice_area(pos, t) > kCollinear * l2);
}

// Orients every component consistently; in each, the orientation covering
// more area wins so a few wrongly wound faces are the ones flipped. Marks
// the flipped faces in `flipped_faces`.
Index orient_components(const std::vector<Vec3>& pos, std::vector<Triangle>& tris,
                        const std::vector<Index>& source_face, const std::vector<Index>& partner,
                        std::vector<char>& flipped_faces) {
  const Index nf = Index(tris.size());
  std::vector<signed char> flip(nf, -1);
  std::vector<Index> stack, members;
  Index flipped = 0;
  flipped_faces.assign(nf, 0);
  for (Index seed = 0; seed < nf; ++seed) {
    if (flip[seed] != -1) continue;
    members.clear();
    flip[seed] = 0;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      members.push_back(t);
      for (Index i = 0; i < 3; ++i) {
        const Index h = 3 * t + i, g = partner[h];
        if (g == kInvalid) continue;
        const Index u = g / 3;
        const bool same_direction = tris[t][i] == tris[u][g % 3];
        const auto want = static_cast<signed char>(flip[t] ^ (same_direction ? 1 : 0));
        if (flip[u] == -1) {
          flip[u] = want;
          stack.push_back(u);
        } else if (flip[u] != want) {
          throw TopologyError("the component containing input face " + std::to_string(source_face[t]) +
                              " is not orientable (a Moebius-like band), detected at the edge between " +
                              vertex_pair(tris[t][i], tris[t][(i + 1) % 3]));
        }
      }
    }
    // A component wound one way throughout (the usual case) keeps its
    // winding: the areas only decide between two windings present.
    bool mixed = false;
    for (Index t : members) mixed = mixed || flip[t];
    double area[2] = {0, 0};
    if (mixed)
      for (Index t : members) area[flip[t]] += twice_area(pos, tris[t]);
    const bool invert = area[1] > area[0];
    if (!invert && !mixed) continue;
    for (Index t : members) {
      if (invert) flip[t] ^= 1;
      if (flip[t]) {
        std::swap(tris[t][1], tris[t][2]);
        ++flipped;
        flipped_faces[t] = 1;
      }
    }
  }
  return flipped;
}

std::uint64_t edge_key(Index a, Index b) { return (std::uint64_t(a) << 32) | b; }

// Removes collinear faces. A collinear face's apex lies on its longest edge;
// splitting the neighbour across that edge at the apex closes the sliver-thin
// gap removing the face would leave, without moving any point.
void repair_collinear_faces(const std::vector<Vec3>& pos, std::vector<Triangle>& tris,
                            std::vector<Index>& source_face, RepairReport& report) {
  std::vector<Index> queue;
  for (Index t = 0; t < tris.size(); ++t)
    if (is_collinear(pos, tris[t])) queue.push_back(t);
  if (queue.empty()) return;
  std::unordered_map<std::uint64_t, Index> edge_face;
  edge_face.reserve(tris.size() * 3);
  for (Index t = 0; t < tris.size(); ++t)
    for (int i = 0; i < 3; ++i) edge_face[edge_key(tris[t][i], tris[t][(i + 1) % 3])] = t;
  std::vector<char> dead(tris.size(), 0);
  auto unmap = [&](Index t) {
    for (int i = 0; i < 3; ++i) {
      auto it = edge_face.find(edge_key(tris[t][i], tris[t][(i + 1) % 3]));
      if (it != edge_face.end() && it->second == t) edge_face.erase(it);
    }
  };
  auto map = [&](Index t) {
    for (int i = 0; i < 3; ++i) edge_face[edge_key(tris[t][i], tris[t][(i + 1) % 3])] = t;
  };
  std::size_t budget = 8 * queue.size() + 16;  // each split may expose a new collinear face; bound the work
  while (!queue.empty() && budget-- > 0) {
    const Index t = queue.back();
    queue.pop_back();
    if (dead[t] || !is_collinear(pos, tris[t])) continue;
    int k = 0;  // longest edge runs from corner k to k+1
    double best = -1;
    for (int i = 0; i < 3; ++i) {
      const double l = (pos[tris[t][(i + 1) % 3]] - pos[tris[t][i]]).squaredNorm();
      if (l > best) {
        best = l;
        k = i;
      }
    }
    const Index a = tris[t][k], b = tris[t][(k + 1) % 3], c = tris[t][(k + 2) % 3];
    unmap(t);
    dead[t] = 1;
    ++report.degenerate_faces;
    auto it = edge_face.find(edge_key(b, a));
    if (it == edge_face.end() || best == 0) continue;  // boundary edge: the new boundary a-c-b has the same shape
    const Index n = it->second;
    int j = 0;
    while (tris[n][j] != b) ++j;
    const Index d = tris[n][(j + 2) % 3];
    if (d == c || edge_face.count(edge_key(b, c)) || edge_face.count(edge_key(c, a)) ||
        edge_face.count(edge_key(c, d)) || edge_face.count(edge_key(d, c)))
      continue;  // splitting would make an edge non-manifold: leave the gap as a small boundary
    unmap(n);
    tris[n] = {b, c, d};
    tris.push_back({c, a, d});
    source_face.push_back(source_face[n]);
    dead.push_back(0);
    map(n);
    map(Index(tris.size() - 1));
    ++report.edge_splits;
    queue.push_back(n);
    queue.push_back(Index(tris.size() - 1));
  }
  for (Index t = 0; t < tris.size(); ++t)
    if (!dead[t] && is_collinear(pos, tris[t])) {  // budget ran out: drop what is left
      dead[t] = 1;
      ++report.degenerate_faces;
    }
  std::size_t w = 0;
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (!dead[t]) {
      tris[w] = tris[t];
      source_face[w] = source_face[t];
      ++w;
    }
  tris.resize(w);
  source_face.resize(w);
}

// The pairing of halfedges after the faces marked in `flipped_faces` had
// corners 1 and 2 swapped: halfedge 3t+i of such a face is now 3t+(2-i).
std::vector<Index> after_flips(const std::vector<Index>& partner, const std::vector<char>& flipped_faces) {
  auto moved = [&](Index h) { return h == kInvalid || !flipped_faces[h / 3] ? h : h - h % 3 + (2 - h % 3); };
  std::vector<Index> out(partner.size(), kInvalid);
  for (Index h = 0; h < partner.size(); ++h) out[moved(h)] = moved(partner[h]);
  return out;
}

// On each edge `pairing` cut, keeps the first sheet (a pair of faces, or a
// lone face) on the edge's two vertices and gives every other sheet its own
// copies of them. Returns the number of copies made.
Index detach_extra_sheets(std::vector<Vec3>& pos, std::vector<Triangle>& tris, std::vector<Index>& origin_of,
                          const HalfedgePairing& pairing) {
  Index copies = 0;
  for (const std::vector<Index>& group : pairing.cut_edges) {
    const Index a = tris[group[0] / 3][group[0] % 3], b = tris[group[0] / 3][(group[0] % 3 + 1) % 3];
    Index keep = group[0];
    for (Index h : group)
      if (pairing.partner[h] != kInvalid) {
        keep = h;
        break;
      }
    std::vector<char> done(group.size(), 0);
    for (std::size_t k = 0; k < group.size(); ++k) {
      const Index h = group[k];
      if (done[k] || h == keep || pairing.partner[keep] == h) continue;
      const Index copy_a = Index(pos.size()), copy_b = copy_a + 1;
      pos.push_back(pos[a]);
      pos.push_back(pos[b]);
      origin_of.push_back(origin_of[a]);
      origin_of.push_back(origin_of[b]);
      copies += 2;
      for (std::size_t j = k; j < group.size(); ++j) {
        if (group[j] != h && group[j] != pairing.partner[h]) continue;
        done[j] = 1;
        for (Index& v : tris[group[j] / 3]) v = v == a ? copy_a : v == b ? copy_b : v;
      }
    }
  }
  return copies;
}

// Gives each extra fan of a pinched vertex its own copy of the vertex; fans
// are walked across the halfedge pairs `twin` (consistently oriented).
Index split_pinched_vertices(std::vector<Vec3>& pos, std::vector<Triangle>& tris, std::vector<Index>& origin_of,
                             const std::vector<Index>& twin) {
  const Index nv = Index(pos.size());
  const Index nh = Index(3 * tris.size());
  auto from = [&](Index h) { return tris[h / 3][h % 3]; };
  auto next = [](Index h) { return h - h % 3 + (h % 3 + 1) % 3; };
  auto prev = [](Index h) { return h - h % 3 + (h % 3 + 2) % 3; };
  std::vector<Index> start(nv + 1, 0);
  for (Index h = 0; h < nh; ++h) ++start[from(h) + 1];
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Index> out(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index h = 0; h < nh; ++h) out[fill[from(h)]++] = h;
  }
  std::vector<char> seen(nh, 0);
  Index splits = 0;
  std::vector<Index> fan;
  for (Index v = 0; v < nv; ++v) {
    bool first = true;
    for (Index k = start[v]; k < start[v + 1]; ++k) {
      const Index h0 = out[k];
      if (seen[h0]) continue;
      // Rotate clockwise to the fan's first halfedge, then collect it counter-clockwise.
      Index h = h0;
      for (Index guard = 0; guard < nh; ++guard) {
        const Index t = twin[h];
        if (t == kInvalid || next(t) == h0) break;
        h = next(t);
      }
      fan.clear();
      const Index first_he = h;
      for (Index guard = 0; guard < nh && h != kInvalid && !seen[h]; ++guard) {
        seen[h] = 1;
        fan.push_back(h);
        h = twin[prev(h)];
        if (h == first_he) break;
      }
      if (first) {
        first = false;
        continue;
      }
      const Index copy = Index(pos.size());
      pos.push_back(pos[v]);
      origin_of.push_back(origin_of[v]);
      for (Index g : fan) tris[g / 3][g % 3] = copy;
      ++splits;
    }
  }
  return splits;
}

}  // namespace

PreparedMesh prepare_mesh(const PolyMesh& input, const PrepareOptions& options) {
  if (!(options.weld_tolerance >= 0.0) || !std::isfinite(options.weld_tolerance))
    throw OptionError("weld tolerance must be a finite number >= 0 (a fraction of the bounding-box diagonal)");
  if (input.num_vertices() == 0) throw InputError("the mesh has no vertices");
  if (input.num_faces() == 0) throw InputError("the mesh has no faces");
  if (input.num_vertices() >= kInvalid / 2) throw InputError("the mesh has too many vertices");
  input.validate();
  const Index nv_in = Index(input.num_vertices());
  for (Index v = 0; v < nv_in; ++v)
    if (!input.positions[v].allFinite())
      throw InputError("vertex " + std::to_string(v) + " (0-based) has a non-finite coordinate");

  PreparedMesh out;
  RepairReport& rep = out.repairs;
  std::vector<char> referenced(nv_in, 0);
  for (Index i : input.face_vertices) referenced[i] = 1;
  Eigen::AlignedBox3d box;
  for (Index v = 0; v < nv_in; ++v)
    if (referenced[v]) box.extend(input.positions[v]);
  const Vec3 origin = box.center();
  const double diag = box.diagonal().norm();
  if (!std::isfinite(diag)) throw InputError("the mesh's coordinates are too large to process (bounding box overflows)");

  std::vector<Vec3> pos(nv_in);
  for (Index v = 0; v < nv_in; ++v) pos[v] = input.positions[v] - origin;

  std::vector<Index> parent(nv_in);
  std::iota(parent.begin(), parent.end(), 0);
  const double tol = options.weld_tolerance * diag;
  if (tol > 0 && tol > diag * 1e-15) weld_vertices(pos, referenced, tol, parent);
  for (Index v = 0; v < nv_in; ++v) {
    parent[v] = find_root(parent, v);
    if (parent[v] != v) ++rep.welded;
  }

  std::vector<Triangle> tris;
  std::vector<Index> source_face;
  tris.reserve(input.num_faces());
  source_face.reserve(input.num_faces());
  std::vector<Index> poly;
  for (Index f = 0; f < input.num_faces(); ++f) {
    poly.clear();
    const Index* fv = input.face(f);
    const Index n = input.face_size(f);
    for (Index i = 0; i < n; ++i) {
      const Index v = parent[fv[i]];
      if (poly.empty() || poly.back() != v) poly.push_back(v);
    }
    while (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
    if (poly.size() < 3) {
      ++rep.degenerate_faces;
      continue;
    }
    if (poly.size() > 3) ++rep.triangulated_polygons;
    for (const Triangle& t : triangulate_polygon(pos, poly.data(), poly.size())) {
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
        ++rep.degenerate_faces;
        continue;
      }
      tris.push_back(t);
      source_face.push_back(f);
    }
  }
  if (tris.empty()) throw InputError("no usable face is left after removing degenerate faces");

  const HalfedgePairing pairing = pair_halfedges(pos, tris, !options.strict);
  rep.non_manifold_edges_split = pairing.non_manifold_edges;
  std::vector<char> flipped_faces;
  rep.flipped = orient_components(pos, tris, source_face, pairing.partner, flipped_faces);
  std::vector<Index> origin_of(nv_in);
  std::iota(origin_of.begin(), origin_of.end(), 0);
  // A cut edge's sheets still share its two vertices; splitting them as
  // pinched vertices across the cut pairing gives each sheet its own copy, so
  // the faces are manifold by index before the zero-area repair looks them up.
  if (pairing.non_manifold_edges > 0) {
    rep.split_vertices = split_pinched_vertices(pos, tris, origin_of, after_flips(pairing.partner, flipped_faces));
    // A sheet that comes back to a cut edge through its own fans (a pocket
    // glued on along a triangle's edges) still shares the edge's vertices;
    // each further sheet there gets its own copies of them. Every round
    // leaves fewer such edges; what a few rounds cannot undo is refused below.
    for (int round = 0; round < 8; ++round) {
      const HalfedgePairing again = pair_halfedges(pos, tris, true);
      if (again.non_manifold_edges == 0) break;
      rep.split_vertices += detach_extra_sheets(pos, tris, origin_of, again);
    }
  }
  const std::size_t collinear_before = rep.degenerate_faces + rep.edge_splits;
  repair_collinear_faces(pos, tris, source_face, rep);
  if (tris.empty()) throw InputError("no usable face is left after removing zero-area faces");

  // Where a cut sheet comes back to the same edge through its own fans, the
  // edge stays shared by more than two faces: refused here, naming input vertices.
  // A mesh that needed neither cut nor repair (the usual case) has the
  // triangles the first pairing saw, flipped where oriented: its pairing is
  // that one's, so the second pass over every edge is skipped.
  const bool unchanged = pairing.non_manifold_edges == 0 && rep.degenerate_faces + rep.edge_splits == collinear_before;
  rep.split_vertices += split_pinched_vertices(
      pos, tris, origin_of,
      unchanged ? after_flips(pairing.partner, flipped_faces) : pair_halfedges(pos, tris, false, origin_of).partner);

  // Compact: keep used vertices in their input order, then the split copies.
  std::vector<Index> new_id(pos.size(), kInvalid);
  for (const Triangle& t : tris)
    for (Index v : t) new_id[v] = 0;
  std::vector<Vec3> positions;
  positions.reserve(pos.size());
  for (Index v = 0; v < pos.size(); ++v) {
    if (new_id[v] == kInvalid) {
      if (v < nv_in && parent[v] == v) ++rep.unreferenced;
      continue;
    }
    new_id[v] = Index(positions.size());
    positions.push_back(pos[v]);
    out.mesh_to_input.push_back(origin_of[v]);
  }
  for (Triangle& t : tris)
    for (Index& v : t) v = new_id[v];
  out.input_to_mesh.resize(nv_in);
  for (Index v = 0; v < nv_in; ++v) out.input_to_mesh[v] = new_id[parent[v]];
  out.mesh = TriMesh::build(std::move(positions), std::move(tris), origin);
  return out;
}

}  // namespace hquad
