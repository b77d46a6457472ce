// Shared by the postprocess tests that judge output faces against a flat
// input: the input square and vertex tags that say which vertices survived.
#pragma once

#include <vector>

#include "../shapes.h"
#include "hquad/mesh/poly_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad::test {

/// The input: a flat 4 x 4 square at z = 0 (normal +z); output meshes lie in it.
inline TriMesh flat_input() { return shapes::grid(16, 16, 4.0, 4.0).mesh(); }

/// Every vertex tagged with its own index, so a test can see which vertices survived.
inline std::vector<SurfacePoint> tags(const PolyMesh& m) {
  std::vector<SurfacePoint> p;
  for (Index v = 0; v < m.num_vertices(); ++v) p.push_back(SurfacePoint::at_vertex(v));
  return p;
}

}  // namespace hquad::test
