#include "hquad/field/critical_points.h"

#include <cmath>
#include <cstdint>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"
#include "hquad/mesh/union_find.h"

namespace hquad {

namespace {

constexpr Index kVertexGrain = 4096;

// What one vertex contributes to its plateau. Every simplex (vertex, edge,
// face) is owned by its highest vertex in the order (u, id); a plateau's lower
// star is exactly the simplices owned by its vertices (the highest vertices
// of a simplex, if tied, are adjacent and so in one plateau).
struct VertexContribution {
  int euler = 0;      // sum of (-1)^dim over owned simplices
  int boundary = 0;   // the same over owned boundary simplices (boundary vertex and edges)
  bool lower = false, upper = false, flat = false, on_boundary = false;
};

}  // namespace

CriticalPoints classify_critical_points(const TriMesh& mesh, const VertexData<double>& u) {
  const Index nv = mesh.num_vertices();
  HQUAD_ASSERT(u.size() == nv, "classify_critical_points: u needs one value per vertex");
  for (Index v = 0; v < nv; ++v) HQUAD_ASSERT(std::isfinite(u[v]), "classify_critical_points: u is not finite");

  auto above = [&](Index a, Index b) { return u[a] > u[b] || (u[a] == u[b] && a > b); };

  std::vector<VertexContribution> contrib(nv);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, kVertexGrain), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      if (mesh.vertex_halfedge(v) == kInvalid) continue;
      VertexContribution c;
      c.euler = 1;
      c.on_boundary = mesh.is_boundary_vertex(v);
      c.boundary = c.on_boundary ? 1 : 0;
      auto edge_to = [&](Index w, bool boundary_edge) {
        if (u[w] < u[v]) c.lower = true;
        if (u[w] > u[v]) c.upper = true;
        if (u[w] == u[v]) c.flat = true;
        if (above(v, w)) {
          c.euler -= 1;
          if (boundary_edge) c.boundary -= 1;
        }
      };
      Index last = kInvalid;
      mesh.for_each_outgoing(v, [&](Index h) {
        const Index w = mesh.to(h);
        edge_to(w, mesh.is_boundary_halfedge(h));
        const Index x = mesh.to(TriMesh::next(h));  // third corner of the face of h
        if (above(v, w) && above(v, x)) c.euler += 1;
        last = h;
      });
      if (c.on_boundary) edge_to(mesh.from(TriMesh::prev(last)), true);  // the incoming boundary edge
      contrib[v] = c;
    }
  });

  // Plateaus: components of the flat-edge graph (only vertices with a flat edge
  // can be in a plateau of more than one vertex).
  std::vector<Index> parent(nv);
  std::iota(parent.begin(), parent.end(), Index(0));
  for (Index v = 0; v < nv; ++v) {
    if (!contrib[v].flat) continue;
    mesh.for_each_outgoing(v, [&](Index h) {
      if (u[mesh.to(h)] == u[v]) unite(parent, v, mesh.to(h));
    });
  }
  for (Index v = 0; v < nv; ++v) parent[v] = find_root(parent, v);  // root = smallest vertex of the plateau

  // Accumulate multi-vertex plateaus at their root (the root precedes its members).
  for (Index v = 0; v < nv; ++v) {
    const Index root = parent[v];
    if (root == v) continue;
    VertexContribution& R = contrib[root];
    const VertexContribution& c = contrib[v];
    R.euler += c.euler;
    R.boundary += c.boundary;
    R.lower |= c.lower;
    R.upper |= c.upper;
    R.on_boundary |= c.on_boundary;
  }

  CriticalPoints cp;
  cp.vertex_kind.assign(nv, CriticalKind::Regular);
  cp.vertex_set.assign(nv, kInvalid);
  cp.components.assign(mesh.num_components(), CriticalCounts{});
  for (Index v = 0; v < nv; ++v) {
    if (mesh.vertex_halfedge(v) == kInvalid) continue;
    const Index root = parent[v];
    if (root != v) {  // a member of an earlier plateau
      cp.vertex_set[v] = cp.vertex_set[root];
      cp.vertex_kind[v] = cp.vertex_kind[root];
      if (cp.vertex_set[v] != kInvalid) cp.sets[cp.vertex_set[v]].vertices.push_back(v);
      continue;
    }
    const VertexContribution& c = contrib[v];
    const int index_doubled = 2 * c.euler - c.boundary;
    if (index_doubled == 0 && c.lower && c.upper) continue;
    CriticalSet s;
    s.vertices.push_back(v);
    s.index_doubled = index_doubled;
    s.on_boundary = c.on_boundary;
    s.lower_link_empty = !c.lower;
    s.upper_link_empty = !c.upper;
    s.component = mesh.vertex_component(v);
    s.value = u[v];
    if (index_doubled > 0)
      // A positive index with neighbours on both sides needs a plateau with a
      // non-manifold link; it counts as a minimum so the totals stay exact.
      s.kind = (!c.upper && c.lower) ? CriticalKind::Maximum : CriticalKind::Minimum;
    else if (index_doubled < 0)
      s.kind = CriticalKind::Saddle;
    cp.vertex_set[v] = Index(cp.sets.size());
    cp.vertex_kind[v] = s.kind;
    cp.sets.push_back(std::move(s));
  }

  for (Index c = 0; c < mesh.num_components(); ++c)
    cp.components[c].twice_euler_characteristic = 2 * mesh.components()[c].euler_characteristic;
  for (const CriticalSet& s : cp.sets) {
    CriticalCounts& k = cp.components[s.component];
    k.index_doubled_sum += s.index_doubled;
    const Index m = Index(s.multiplicity());
    switch (s.kind) {
      case CriticalKind::Minimum: (s.on_boundary ? k.boundary_minima : k.minima) += m; break;
      case CriticalKind::Maximum: (s.on_boundary ? k.boundary_maxima : k.maxima) += m; break;
      case CriticalKind::Saddle: (s.on_boundary ? k.boundary_saddles : k.saddles) += m; break;
      case CriticalKind::Regular: break;
    }
  }
  cp.morse_ok = true;
  for (CriticalCounts& k : cp.components) {
    k.morse_ok = k.index_doubled_sum == k.twice_euler_characteristic;
    cp.morse_ok = cp.morse_ok && k.morse_ok;
    cp.total.minima += k.minima;
    cp.total.maxima += k.maxima;
    cp.total.saddles += k.saddles;
    cp.total.boundary_minima += k.boundary_minima;
    cp.total.boundary_maxima += k.boundary_maxima;
    cp.total.boundary_saddles += k.boundary_saddles;
    cp.total.index_doubled_sum += k.index_doubled_sum;
    cp.total.twice_euler_characteristic += k.twice_euler_characteristic;
  }
  cp.total.morse_ok = cp.morse_ok;
  return cp;
}

}  // namespace hquad
