#include "hquad/mesh/ring_signs.h"

namespace hquad {

RingSigns ring_signs(const TriMesh& m, const VertexData<double>& u, Index v) {
  RingSigns r;
  int first = 0, last = 0;
  m.for_each_neighbour(v, [&](Index w) {
    if (u[w] == u[v]) {
      r.ties = true;
      return;
    }
    const int s = u[w] > u[v] ? 1 : -1;
    if (first == 0) first = s;
    else if (s != last) ++r.changes;
    last = s;
  });
  r.any = first != 0;
  if (r.any && !m.is_boundary_vertex(v) && last != first) ++r.changes;  // close the ring
  return r;
}

bool is_saddle_vertex(const TriMesh& m, const VertexData<double>& u, Index v) {
  const RingSigns r = ring_signs(m, u, v);
  if (r.ties || !r.any) return false;
  return r.changes >= (m.is_boundary_vertex(v) ? 2 : 4);
}

}  // namespace hquad
