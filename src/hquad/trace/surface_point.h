#pragma once
// A point on the input surface: a mesh vertex, a point on an edge, or a point
// inside a face (geometry-central's SurfacePoint). Flow lines, crossings and
// output vertices are all surface points, so every output vertex provably lies
// on the input surface.
#include "hquad/mesh/tri_mesh.h"

namespace hquad {

struct SurfacePoint {
  enum class Kind : std::uint8_t { Vertex, Edge, Face };
  Kind kind = Kind::Vertex;
  /// Vertex id, halfedge id (the point is from(h) + t (to(h) - from(h))), or face id.
  Index element = kInvalid;
  /// Edge parameter in [0, 1] along the halfedge.
  double t = 0.0;
  /// Barycentric coordinates for a face point (corner order of the triangle).
  Vec3 bary = Vec3::Zero();

  static SurfacePoint at_vertex(Index v) { return {Kind::Vertex, v, 0.0, Vec3::Zero()}; }
  /// Edge point stored on the canonical halfedge of the edge, so equal points compare equal.
  static SurfacePoint on_edge(const TriMesh& m, Index h, double t);
  static SurfacePoint in_face(Index f, const Vec3& bary) { return {Kind::Face, f, 0.0, bary}; }

  /// Position in mesh (recentred) coordinates.
  Vec3 position(const TriMesh& m) const;
  /// Linear interpolation of per-vertex values at this point.
  double interpolate(const TriMesh& m, const VertexData<double>& values) const;
  /// Barycentric coordinates of this point with respect to face f (which must contain it).
  Vec3 bary_in(const TriMesh& m, Index f) const;
  /// Throws InternalError if the point is not a valid point of the mesh.
  void validate(const TriMesh& m) const;
};

/// Unit normal of the surface at p: the face's at a face point, the mean of
/// the two faces' at an edge point, the area-weighted mean of the faces
/// around a vertex; zero where those cancel.
Vec3 surface_normal(const TriMesh& m, const SurfacePoint& p);

/// The connected component of the mesh that holds p.
Index component_of(const TriMesh& m, const SurfacePoint& p);

}  // namespace hquad
