#pragma once
// Which halfedge of a triangle soup meets which across each edge, with edges
// shared by more than two faces cut into manifold sheets.
#include <vector>

#include "hquad/mesh/tri_mesh.h"
#include "hquad/types.h"

namespace hquad {

struct HalfedgePairing {
  /// For each halfedge 3t+i (corner i to i+1 of triangle t): the halfedge of
  /// another face across the same undirected edge, in either direction, or
  /// kInvalid where the edge is a boundary (or was cut off that face).
  std::vector<Index> partner;
  /// Edges shared by more than two faces whose faces were paired into sheets.
  Index non_manifold_edges = 0;
  /// The halfedges of each edge that was cut, in halfedge order.
  std::vector<std::vector<Index>> cut_edges;
};

/// Pairs the halfedges of `tris` (indices into `pos`) across their edges.
/// An edge with more than two faces is non-manifold: with `cut_non_manifold`
/// false it throws TopologyError naming the edge's two (0-based) vertices,
/// mapped through `vertex_name`; otherwise its faces are sorted by angle
/// around the edge and consecutive ones are paired where one runs the edge
/// one way and the other the other way (so each pair can be oriented as one
/// sheet), choosing the non-crossing set of pairs that leaves the fewest
/// faces of the sheets around it with a boundary there (a pocket or a fin
/// loses its face, not the large surface it is glued to; sheets counted as
/// the faces joined across manifold edges), then encloses the fewest other
/// faces in the wedges its pairs turn their backs to (two solids touching
/// along an edge stay two closed solids), then is nearest flat
/// continuations. The faces of one pair meet only each other there, so
/// splitting pinched vertices afterwards gives every sheet its own copy of
/// the edge.
/// `vertex_name[v]` is the input vertex shown in messages (may be empty: v).
HalfedgePairing pair_halfedges(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris,
                               bool cut_non_manifold, const std::vector<Index>& vertex_name = {});

}  // namespace hquad
