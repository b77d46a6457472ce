#pragma once
// The input surface point nearest to a query point, found by a walk over the
// input faces around a few surface points the query lies between (the chord
// midpoint of an output edge, the centre of an output face): no global
// search, and no jump to another sheet of a thin part, since the walk starts
// on the right one.
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/trace/surface_point.h"

namespace hquad {

class LocalClosest {
 public:
  explicit LocalClosest(const TriMesh& m);

  /// The point of the input surface closest to p (recentred coordinates)
  /// among the faces reached from the faces around `seeds` through faces
  /// within 1.5 times the farthest seed's distance to p. `seeds` is not empty.
  SurfacePoint near(const SurfacePoint* seeds, std::size_t n, const Vec3& p);
  SurfacePoint near(const SurfacePoint& a, const SurfacePoint& b, const Vec3& p) {
    const SurfacePoint s[2] = {a, b};
    return near(s, 2, p);
  }
  /// The point closest to p on the input edges whose halfedges `on_curve`
  /// marks (a feature chain, the boundary), among the edges of the faces the
  /// same walk reaches; `found` is false when the walk meets none.
  SurfacePoint near_on_curve(const SurfacePoint* seeds, std::size_t n, const Vec3& p,
                             const std::vector<char>& on_curve, bool& found);

 private:
  // The faces of the walk from `seeds` towards p, closest face first in `best`.
  const std::vector<Index>& walk(const SurfacePoint* seeds, std::size_t n, const Vec3& p, Index& best_face,
                                 Vec3& best_bary);
  void visit(Index f, std::vector<Index>& queue);
  void seed(const SurfacePoint& s, std::vector<Index>& queue);
  const TriMesh& m_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t round_ = 0;
  std::vector<Index> queue_;
};

/// Where a new vertex on the output edge a-b goes (the split into quads and
/// the strips of pair_odd_faces): on the curve `curve` marks (input halfedge
/// mask of the boundary or of the feature chains; null: none) where that
/// runs within `curve_snap` times the edge's length of the chord midpoint
/// and at least a quarter of that length from either end (nearer would make
/// an edge of no length), else the surface point nearest the chord
/// midpoint. `on_curve` tells which it is.
SurfacePoint edge_midpoint(LocalClosest& closest, const TriMesh& m, const SurfacePoint& a, const SurfacePoint& b,
                           const std::vector<char>* curve, double curve_snap, bool& on_curve);

}  // namespace hquad
