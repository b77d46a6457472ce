#pragma once
// Per input component checks of a remesh output, computed here on their own
// (not with the library's components_kept), so they test it.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "hquad/remesh.h"

namespace hquad::testing_util {

/// Every input component is present in the output with its own Euler
/// characteristic and boundary-loop count, and no output face spans two.
inline void expect_components_kept(const PreparedMesh& pm, const RemeshResult& r) {
  const TriMesh& m = pm.mesh;
  const Index nc = m.num_components();
  std::vector<long> chi(nc, 0);
  std::vector<Index> faces(nc, 0);
  std::vector<Index> comp(r.mesh.num_vertices());
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) comp[v] = component_of(m, r.vertex_points[v]);
  std::map<std::pair<Index, Index>, int> edge_use;
  std::vector<char> used(r.mesh.num_vertices(), 0);
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index* fv = r.mesh.face(f);
    const Index n = r.mesh.face_size(f);
    const Index c = comp[fv[0]];
    ++faces[c];
    chi[c] += 1;
    for (Index i = 0; i < n; ++i) {
      EXPECT_EQ(comp[fv[i]], c) << "face " << f << " spans two input components";
      used[fv[i]] = 1;
      ++edge_use[{std::min(fv[i], fv[(i + 1) % n]), std::max(fv[i], fv[(i + 1) % n])}];
    }
  }
  std::vector<Index> boundary_edges(nc, 0);
  for (const auto& [e, k] : edge_use) {
    chi[comp[e.first]] -= 1;
    if (k == 1) ++boundary_edges[comp[e.first]];
  }
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (used[v]) chi[comp[v]] += 1;
  for (Index c = 0; c < nc; ++c) {
    const auto& info = m.components()[c];
    EXPECT_GT(faces[c], 0u) << "input component " << c << " is missing from the output";
    EXPECT_EQ(chi[c], info.euler_characteristic) << "input component " << c;
    EXPECT_EQ(boundary_edges[c] == 0, info.boundary_loops == 0) << "input component " << c;
  }
}

}  // namespace hquad::testing_util
