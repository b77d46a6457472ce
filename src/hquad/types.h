#pragma once
// Scalar and index types shared by every stage. double throughout; uint32
// indices into flat arrays (a mesh beyond 4 billion elements is out of scope).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

namespace hquad {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Index = std::uint32_t;

/// Marks a missing element: a boundary halfedge's twin, an unmapped vertex.
inline constexpr Index kInvalid = std::numeric_limits<Index>::max();

/// Per-vertex and per-face data are plain vectors indexed by element id.
template <class T>
using VertexData = std::vector<T>;
template <class T>
using FaceData = std::vector<T>;

}  // namespace hquad
