#pragma once
// Ear-clipping triangulation of one planar-ish polygon in 3-D.
#include <vector>

#include "hquad/mesh/tri_mesh.h"

namespace hquad {

/// Triangulates the polygon (v[0], ..., v[n-1]) (indices into `positions`,
/// counter-clockwise around its Newell normal) by ear clipping in the plane of
/// that normal. Returns n-2 triangles with the polygon's orientation. Handles
/// non-convex polygons; a polygon with no usable normal falls back to a fan.
std::vector<Triangle> triangulate_polygon(const std::vector<Vec3>& positions, const Index* v,
                                          std::size_t n);

}  // namespace hquad
