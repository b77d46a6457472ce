#pragma once
// The immutable input triangle mesh with directed-edge connectivity
// (halfedge h = 3f + i runs from corner i to corner i+1 of face f; next and
// prev are arithmetic, twin and vertex->halfedge are stored). Every stage
// after preparation walks this structure.
#include <array>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/types.h"

namespace hquad {

using Triangle = std::array<Index, 3>;

class TriMesh {
 public:
  TriMesh() = default;

  /// Builds connectivity for a consistently oriented manifold triangle mesh.
  /// `positions` are relative to `origin` (model coordinates = p + origin).
  /// Every triangle must have three distinct in-range vertices. Unreferenced
  /// vertices are allowed (they get no halfedge).
  /// Throws TopologyError naming the edge or vertex when an edge has more than
  /// two faces, two faces use an edge in the same direction, or a vertex's
  /// faces form more than one fan; InputError on a bad index.
  static TriMesh build(std::vector<Vec3> positions, std::vector<Triangle> triangles,
                       Vec3 origin = Vec3::Zero());

  // ---- sizes ---------------------------------------------------------------
  Index num_vertices() const { return static_cast<Index>(positions_.size()); }
  Index num_faces() const { return static_cast<Index>(triangles_.size()); }
  Index num_halfedges() const { return 3 * num_faces(); }
  /// Number of undirected edges.
  Index num_edges() const { return num_edges_; }

  // ---- geometry ------------------------------------------------------------
  const Vec3& position(Index v) const { return positions_[v]; }
  const std::vector<Vec3>& positions() const { return positions_; }
  /// Offset added to every position to get model coordinates (computation
  /// happens on recentred coordinates so georeferenced models lose no digits).
  const Vec3& origin() const { return origin_; }
  /// Bounding-box diagonal length; every tolerance is relative to it.
  double bbox_diagonal() const { return bbox_diagonal_; }
  /// Unnormalised normal (twice the area times the unit normal) of face f.
  Vec3 face_vector_area(Index f) const;
  /// Unit normal of face f (zero for a zero-area face).
  Vec3 face_normal(Index f) const;
  double face_area(Index f) const { return 0.5 * face_vector_area(f).norm(); }

  // ---- connectivity ----------------------------------------------------------
  const Triangle& triangle(Index f) const { return triangles_[f]; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  static Index face_of(Index h) { return h / 3; }
  static Index next(Index h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static Index prev(Index h) { return h - h % 3 + (h % 3 + 2) % 3; }
  Index from(Index h) const { return triangles_[h / 3][h % 3]; }
  Index to(Index h) const { return triangles_[h / 3][(h % 3 + 1) % 3]; }
  /// Opposite halfedge, or kInvalid on a boundary edge.
  Index twin(Index h) const { return twin_[h]; }
  bool is_boundary_halfedge(Index h) const { return twin_[h] == kInvalid; }
  /// The smaller of h and twin(h): one id per undirected edge.
  Index canonical(Index h) const { return twin_[h] == kInvalid || h < twin_[h] ? h : twin_[h]; }
  /// An outgoing halfedge of v; for a boundary vertex the outgoing boundary
  /// halfedge (the most clockwise), so a counter-clockwise walk visits all.
  /// kInvalid for an unreferenced vertex.
  Index vertex_halfedge(Index v) const { return vertex_he_[v]; }
  bool is_boundary_vertex(Index v) const {
    return vertex_he_[v] != kInvalid && twin_[vertex_he_[v]] == kInvalid;
  }
  /// Next outgoing halfedge of from(h) counter-clockwise, kInvalid past the boundary.
  Index ccw_rotate(Index h) const { return twin_[prev(h)]; }
  /// Next outgoing halfedge of from(h) clockwise, kInvalid past the boundary.
  Index cw_rotate(Index h) const { return twin_[h] == kInvalid ? kInvalid : next(twin_[h]); }
  /// Calls f(h) for each outgoing halfedge of v in counter-clockwise order.
  template <class F>
  void for_each_outgoing(Index v, F&& f) const {
    const Index start = vertex_he_[v];
    if (start == kInvalid) return;
    Index h = start;
    do {
      f(h);
      h = ccw_rotate(h);
    } while (h != kInvalid && h != start);
  }
  /// Calls f(w) for each neighbour w of v, counter-clockwise (a boundary
  /// vertex's last neighbour is reached through its incoming boundary edge).
  template <class F>
  void for_each_neighbour(Index v, F&& f) const {
    for_each_outgoing(v, [&](Index h) {
      f(to(h));
      if (ccw_rotate(h) == kInvalid) f(from(prev(h)));
    });
  }
  /// Number of edges at v.
  Index valence(Index v) const;

  // ---- components and boundaries -------------------------------------------
  Index num_components() const { return num_components_; }
  Index face_component(Index f) const { return face_component_[f]; }
  /// Component of v, kInvalid for an unreferenced vertex.
  Index vertex_component(Index v) const { return vertex_component_[v]; }
  /// Each boundary loop as its boundary halfedges in order (faces on the left).
  const std::vector<std::vector<Index>>& boundary_loops() const { return boundary_loops_; }
  /// Component of boundary loop l.
  Index loop_component(Index l) const { return face_component_[face_of(boundary_loops_[l][0])]; }

  struct ComponentInfo {
    Index vertices = 0, edges = 0, faces = 0, boundary_loops = 0;
    long euler_characteristic = 0;  ///< V - E + F
    long genus = 0;                 ///< (2 - chi - boundary_loops) / 2
  };
  /// Counts per connected component, indexed by component id.
  const std::vector<ComponentInfo>& components() const { return component_info_; }

 private:
  std::vector<Vec3> positions_;
  std::vector<Triangle> triangles_;
  std::vector<Index> twin_;
  std::vector<Index> vertex_he_;
  std::vector<Index> face_component_;
  std::vector<Index> vertex_component_;
  std::vector<std::vector<Index>> boundary_loops_;
  std::vector<ComponentInfo> component_info_;
  Vec3 origin_ = Vec3::Zero();
  double bbox_diagonal_ = 0.0;
  Index num_edges_ = 0;
  Index num_components_ = 0;
};

/// The triangles as a polygon mesh in model coordinates (position + origin).
PolyMesh to_poly_mesh(const TriMesh& mesh);

}  // namespace hquad
