#include "hquad/postprocess/check_mesh.h"

#include "hquad/mesh/union_find.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace hquad {

long MeshCheck::euler_characteristic() const { return long(vertices) - long(edges) + long(faces); }

MeshCheck check_mesh(const PolyMesh& m) {
  MeshCheck c;
  const std::size_t nf = m.num_faces();
  c.faces = Index(nf);
  struct Half {
    Index lo, hi, face;
    bool forward;
  };
  std::vector<Half> halves;
  halves.reserve(m.face_vertices.size());
  std::vector<char> used(m.num_vertices(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = m.face_size(f);
    const Index* v = m.face(f);
    if (c.faces_by_size.size() <= n) c.faces_by_size.resize(n + 1, 0);
    ++c.faces_by_size[n];
    std::vector<Index> sorted(v, v + n);
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) ++c.repeated_vertex_faces;
    for (Index i = 0; i < n; ++i) {
      used[v[i]] = 1;
      const Index a = v[i], b = v[(i + 1) % n];
      halves.push_back({std::min(a, b), std::max(a, b), Index(f), a < b});
    }
  }
  c.vertices = Index(std::count(used.begin(), used.end(), 1));
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  std::vector<Index> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  // Boundary halfedges per vertex, to count loops and fans.
  std::vector<Index> boundary_out(m.num_vertices(), 0);
  std::vector<std::pair<Index, Index>> boundary;  // directed, as the face uses it
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    const std::size_t k = j - i;
    ++c.edges;
    if (k == 1) {
      ++c.boundary_edges;
      const Half& h = halves[i];
      boundary.emplace_back(h.forward ? h.lo : h.hi, h.forward ? h.hi : h.lo);
    } else if (k > 2) {
      ++c.nonmanifold_edges;
    } else if (halves[i].forward == halves[i + 1].forward) {
      ++c.inconsistent_edges;
    }
    for (std::size_t q = i + 1; q < j; ++q) {
      const Index a = find_root(parent, halves[i].face), b = find_root(parent, halves[q].face);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    i = j;
  }
  // Boundary loops: follow boundary halfedges from vertex to vertex.
  std::sort(boundary.begin(), boundary.end());
  std::vector<char> done(boundary.size(), 0);
  for (auto& b : boundary) ++boundary_out[b.first];
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (boundary_out[v] > 1) ++c.nonmanifold_vertices;
  for (std::size_t s = 0; s < boundary.size(); ++s) {
    if (done[s]) continue;
    ++c.boundary_loops;
    std::size_t cur = s;
    for (std::size_t guard = 0; guard <= boundary.size() && !done[cur]; ++guard) {
      done[cur] = 1;
      auto it = std::lower_bound(boundary.begin(), boundary.end(), std::make_pair(boundary[cur].second, Index(0)));
      if (it == boundary.end() || it->first != boundary[cur].second) break;
      cur = std::size_t(it - boundary.begin());
    }
  }
  // Per component chi.
  std::vector<Index> comp(nf, kInvalid);
  std::vector<Index> comp_of_root(nf, kInvalid);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index r = find_root(parent, Index(f));
    if (comp_of_root[r] == kInvalid) comp_of_root[r] = c.components++;
    comp[f] = comp_of_root[r];
  }
  c.component_euler.assign(c.components, 0);
  for (std::size_t f = 0; f < nf; ++f) c.component_euler[comp[f]] += 1;
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) ++j;
    c.component_euler[comp[halves[i].face]] -= 1;
    i = j;
  }
  std::vector<Index> vcomp(m.num_vertices(), kInvalid);
  for (std::size_t f = 0; f < nf; ++f)
    for (Index i = 0; i < m.face_size(f); ++i) vcomp[m.face(f)[i]] = comp[f];
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (vcomp[v] != kInvalid) c.component_euler[vcomp[v]] += 1;
  // Fans: an interior vertex whose corners do not form one cycle is pinched.
  // (Counted cheaply: around each vertex, corners are linked through shared edges.)
  {
    std::vector<Index> vstart(m.num_vertices() + 1, 0);
    for (Index x : m.face_vertices) ++vstart[x + 1];
    for (Index v = 0; v < m.num_vertices(); ++v) vstart[v + 1] += vstart[v];
    std::vector<std::pair<Index, Index>> corner(m.face_vertices.size());  // (prev, next) around v
    std::vector<Index> fill(vstart.begin(), vstart.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      const Index n = m.face_size(f);
      const Index* fv = m.face(f);
      for (Index i = 0; i < n; ++i) corner[fill[fv[i]]++] = {fv[(i + n - 1) % n], fv[(i + 1) % n]};
    }
    for (Index v = 0; v < m.num_vertices(); ++v) {
      const Index b = vstart[v], e = vstart[v + 1];
      if (e - b < 2 || boundary_out[v] > 1) continue;
      // Walk corners: from a corner (p, q), the next corner is the one whose prev is q.
      Index seen = 0, cur = b;
      std::vector<char> vis(e - b, 0);
      // Start at a corner whose "prev" edge is a boundary edge, if any.
      for (Index k = b; k < e; ++k) {
        bool has = false;
        for (Index q = b; q < e; ++q) has = has || corner[q].second == corner[k].first;
        if (!has) {
          cur = k;
          break;
        }
      }
      while (cur != kInvalid && !vis[cur - b]) {
        vis[cur - b] = 1;
        ++seen;
        Index nxt = kInvalid;
        for (Index q = b; q < e; ++q)
          if (corner[q].first == corner[cur].second) nxt = q;
        cur = nxt;
      }
      if (seen != e - b) ++c.nonmanifold_vertices;
    }
  }
  return c;
}

std::vector<int> vertex_valences(const PolyMesh& m) {
  std::vector<std::pair<Index, Index>> edges;
  edges.reserve(m.face_vertices.size());
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (Index i = 0; i < m.face_size(f); ++i) {
      const Index a = m.face(f)[i], b = m.face(f)[(i + 1) % m.face_size(f)];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<int> val(m.num_vertices(), 0);
  for (const auto& e : edges) {
    ++val[e.first];
    ++val[e.second];
  }
  return val;
}

}  // namespace hquad

namespace hquad {

std::size_t count_t_junctions(const PolyMesh& m, double relative_tolerance) {
  const std::size_t nv = m.num_vertices();
  if (nv == 0) return 0;
  Vec3 lo = m.positions[0], hi = m.positions[0];
  for (const Vec3& p : m.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  const double tol = relative_tolerance * diag;
  // Each edge with the faces it bounds: a vertex of such a face lying on the
  // edge makes a degenerate face (counted as such), not a T-junction.
  std::map<std::pair<Index, Index>, std::vector<Index>> edge_faces;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (Index i = 0; i < m.face_size(f); ++i) {
      const Index a = m.face(f)[i], b = m.face(f)[(i + 1) % m.face_size(f)];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(Index(f));
    }
  std::vector<std::pair<Index, Index>> edges;
  for (const auto& e : edge_faces) edges.push_back(e.first);
  if (edges.empty() || !(diag > 0)) return 0;
  auto in_own_face = [&](const std::pair<Index, Index>& e, Index v) {
    for (Index f : edge_faces.at(e))
      if (std::find(m.face(f), m.face(f) + m.face_size(f), v) != m.face(f) + m.face_size(f)) return true;
    return false;
  };
  double mean = 0;
  for (const auto& [a, b] : edges) mean += (m.positions[a] - m.positions[b]).norm();
  mean /= double(edges.size());
  // Vertices bucketed in a grid of cells about an edge long.
  const double cell = std::max(mean, 1e-12 * diag);
  auto key = [&](const Vec3& p) {
    const Eigen::Vector3d q = (p - lo) / cell;
    return std::array<long, 3>{long(std::floor(q.x())), long(std::floor(q.y())), long(std::floor(q.z()))};
  };
  std::map<std::array<long, 3>, std::vector<Index>> grid;
  for (Index v = 0; v < nv; ++v) grid[key(m.positions[v])].push_back(v);
  std::vector<char> hit(nv, 0);
  for (const auto& e : edges) {
    const auto [a, b] = e;
    const Vec3 A = m.positions[a], B = m.positions[b], AB = B - A;
    const double L2 = AB.squaredNorm(), L = std::sqrt(L2);
    if (L <= 2 * tol) continue;
    const auto k0 = key(A.cwiseMin(B) - Vec3::Constant(tol)), k1 = key(A.cwiseMax(B) + Vec3::Constant(tol));
    for (long x = k0[0]; x <= k1[0]; ++x)
      for (long y = k0[1]; y <= k1[1]; ++y)
        for (long z = k0[2]; z <= k1[2]; ++z) {
          auto it = grid.find({x, y, z});
          if (it == grid.end()) continue;
          for (Index v : it->second) {
            if (v == a || v == b) continue;
            const Vec3 AP = m.positions[v] - A;
            const double s = AP.dot(AB) / L2;
            if (s * L <= tol || (1 - s) * L <= tol) continue;
            if ((AP - s * AB).norm() <= tol && !in_own_face(e, v)) hit[v] = 1;
          }
        }
  }
  return std::size_t(std::count(hit.begin(), hit.end(), 1));
}

}  // namespace hquad
