#pragma once
// Internal to the extraction, not a public header: the graph embedded on
// the surface whose faces are the output polygons (extract_mesh). One
// GraphBuilder holds it; its steps live in one file each:
//   flow_graph.cpp           the steps in order (build) and extract_mesh
//   flow_graph_build.cpp     graph building: nodes where lines cross or end,
//                            edges along the lines, boundary loops and plateaus
//   flow_graph_features.cpp  nodes and edges along feature chains, and the
//                            contraction of nodes close to them
//   flow_graph_rotation.cpp  the rotation system: dart angles around a node
//                            and their CCW order
//   flow_graph_cleanup.cpp   clean-up: dangling ends, pass-through crossings,
//                            pieces joined to nothing
//   flow_graph_faces.cpp     face tracing, 1- and 2-gons, self-touching faces,
//                            extremum fans and the output mesh
#include <cstdint>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hquad/extract/flow_graph.h"

namespace hquad::flow_graph_internal {

constexpr double kPi = 3.14159265358979323846;

enum class NodeKind : std::uint8_t { Crossing, Critical, Boundary, Flat, Feature };

struct Node {
  SurfacePoint sp;
  NodeKind kind = NodeKind::Crossing;
  bool fan_center = false;  // a point extremum: faces around it become fans
  bool alive = true;
  bool corner = false;      // a feature corner: always an output vertex
};

struct Dart {
  Index tail = kInvalid;
  Index twin = kInvalid;
  double angle = 0;   // position in the CCW order around the tail node
  bool hole = false;  // runs along a boundary with the outside of the surface on its left
  bool alive = true;
  bool chain = false;  // runs along a feature chain
  Index ring = kInvalid;  // the closed isoline it runs along, if any (drop_thin_rings)
};

// Angles of directions in the tangent plane of a vertex or edge point, in a
// frame unfolded around the point, so darts can be put in CCW order.
class Angles {
 public:
  explicit Angles(const TriMesh& m) : m_(m) {}

  double at_vertex(Index v, Index face, const Vec3& d);

  // Angle of the edge from v towards its neighbour w.
  double edge_at_vertex(Index v, Index w);

  double fan_total(Index v) { return fan_of(v).theta.back(); }

  // At an edge point of canonical halfedge h: face(h) spans (0, pi), the twin
  // face (pi, 2 pi); the edge direction from(h)->to(h) is 0.
  double at_edge(Index h, Index face, const Vec3& d) const;

 private:
  struct Fan {
    std::vector<Index> he;
    std::vector<double> theta;  // theta[k] is the angle of he[k]; last entry is the total
  };
  const Fan& fan_of(Index v);
  const TriMesh& m_;
  std::map<Index, Fan> fans_;
};

class GraphBuilder {
 public:
  GraphBuilder(const TriMesh& m, const VertexData<double>& u, const FaceData<Vec3>& g2, const FlowNet& net,
               const CriticalSeeds& crit, const VertexData<double>& h, const ExtractOptions& opt,
               const FeatureSkeleton* features);

  ExtractResult build();

 private:
  // ---- nodes -----------------------------------------------------------------
  Index new_node(const SurfacePoint& sp, NodeKind kind);

  bool on_boundary(const SurfacePoint& sp) const;

  // Nodes at vertices and edge points are shared by every line ending there.
  Index shared_node(const SurfacePoint& sp, NodeKind kind);

  void register_boundary(Index n);

  void register_flat(Index n);

  // A node on a boundary loop made after the loop's edges (a feature corner
  // where a crease meets a rim, a chain vertex added on a rim) is put on the
  // rim edge that spans it; else it would hang inside the face next to the
  // rim, joined by its chain only, and that face is folded there whatever
  // the repair does (cut joint: every round of it).
  void splice_into_rim(Index n);

  // Splits the rim edge of the loop's forward dart d at node n (between d's ends).
  void split_rim_edge(Index d, Index n);

  // Classifies where a line ends; kInvalid when the end is loose (dangling).
  Index end_node(const SurfacePoint& sp, StopReason why);

  // ---- flat extremal sets as polylines -------------------------------------
  bool on_flat_edge(Index a, Index b) const;

  // Orders each plateau along its edges when it is a simple cycle or path;
  // other shapes are left out (their line ends become loose).
  void order_flat_sets();

  // ---- crossings -------------------------------------------------------------
  struct Crossing {
    Index node;
    double iso_param;
    bool iso_forward_is_plus;
  };

  void add_crossings();

  // ---- line ends -----------------------------------------------------------
  void add_line_ends();

  // The direction a line leaves its end node (param -1: the start; else the end).
  std::pair<Index, Vec3> line_end_direction(const FlowLine& l, bool at_start) const;

  // The direction a line leaves its point i, forwards or backwards (a closed
  // line wraps around).
  std::pair<Index, Vec3> line_direction_at(const FlowLine& l, std::size_t i, bool forward) const;

  double angle_of(Index node, Index face, const Vec3& d);

  void add_edge(Index a, double angle_a, Index b, double angle_b, bool hole_ab = false, bool hole_ba = false);

  void add_line_edges();

  // ---- boundary loops ------------------------------------------------------
  void add_boundary_edges();

  // ---- extremal plateaus ---------------------------------------------------
  void add_flat_edges();

  // ---- feature chains (paper sections 5.4 and 6.1) ---------------------------
  void index_features();

  bool on_feature(const SurfacePoint& sp) const;

  void register_feature(Index n);

  // True when edge point x lies on the mesh edge of the segment a -> b (which runs along an edge).
  bool on_segment(const SurfacePoint& a, const SurfacePoint& b, const SurfacePoint& x) const;

  // True when the segment p -> q runs along a feature edge.
  bool along_chain(const SurfacePoint& p, const SurfacePoint& q) const;

  // Every point where a line meets a chain becomes a node of the line, also
  // where it runs along the chain (those chain edges are drawn by the line
  // itself): a chain node a line passed without stopping would break the
  // embedding.
  void add_feature_nodes();

  // Direction along a chain from a node at chain parameter `param`, as an angle at the node.
  double chain_angle(Index c, Index node, double param, bool forward);

  void add_feature_edges();

  // Largest distance of the chain's vertices strictly inside the span
  // (p0, p1) from the segment x0 -> x1 (a loop's span may wrap).
  double chain_span_deviation(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1) const;

  // Splits the chain span (p0, p1) at its vertex farthest from the segment
  // x0 -> x1 while that is farther than tol, and where the span is longer than
  // the boundary gap. Parameters may exceed the chain length on a loop.
  void refine_span(Index c, double p0, const Vec3& x0, double p1, const Vec3& x1, const std::vector<double>& arc,
                   double tol, std::vector<Index>& out, int depth);

  double h_at(Index node) const { return nodes_[node].sp.interpolate(m_, h_); }

  // How much a node must stay where it is when two are merged.
  int keep_priority(Index node) const;

  // Contracts the edge of dart `dab` into its tail a: b's other darts join a's
  // rotation where the edge was, in b's order, so the embedding is kept.
  // Refused (false) when a and b share a neighbour x without a, b, x being a
  // triangle face: the two edges to x would become parallel around a region
  // with more inside, and no collapse could remove them.
  bool contract(Index dab, std::vector<std::vector<Index>>& at);

  Index representative(Index n) const;

  Index dart_between(const std::vector<std::vector<Index>>& at, Index a, Index b) const;

  void contract_near_features(ExtractStats& st);

  // ---- clean-up ----------------------------------------------------------------
  // Pieces of the graph joined to nothing else (a feature loop or a chain no
  // line crosses, an isoline ring that only crosses chains) would make faces
  // with holes. Per input component only the largest piece stays, with every
  // piece that holds a boundary loop (a hole no line reaches is a real hole).
  void drop_detached_parts(ExtractStats& st);


  std::vector<std::vector<Index>> darts_at() const;

  void check_twins(const char* where) const;

  // CCW order of darts at a node. Darts leaving in the same direction (two
  // edges along one mesh edge, before their digon is collapsed) are ordered by
  // edge id at the node with the smaller id and the other way at the other
  // end, so the digon between them is a face and not a twist.
  long tie_key(Index d) const;
  bool rotation_less(Index a, Index b) const;

  void kill_edge(Index d);

  void cleanup(ExtractStats& st);

  // A closed isoline left with two edges between the same two nodes once the
  // lines crossing it have been cleaned up (a piece stopped on both sides
  // crossed it) and its 2-gons collapsed: its two arcs are one output edge
  // used by four faces (near an extremum: two triangles on the same three
  // nodes). Such a ring is dropped, as one crossed by fewer than three lines
  // is when the graph is built (ExtractOptions::drop_thin_rings). True when
  // any was.
  bool drop_thin_rings(ExtractStats& st);

  // ---- faces -------------------------------------------------------------------
  void trace_faces(ExtractResult& r);

  // The one edge of a face that is not along a feature chain, when every node
  // of the face lies within a tenth of the spacing of it; else kInvalid (also
  // when that edge is a rim edge, which must stay).
  Index sliver_edge(const std::vector<Index>& face) const;

  // A face that visits a node twice (a ring of lines joined to the rest at one
  // node, or by one line traversed both ways) is, as a polygon, not simple.
  // Adding one chord from the middle of the inner part to the middle of the
  // outer part makes two simple polygons and keeps V - E + F.
  std::vector<std::vector<Index>> split_face(const std::vector<Index>& face, int depth = 0);

  Index twin_of(Index d) const;

  // Chord darts live after the graph's darts: id = darts_.size() + 2 * chord (+1 for Y->X).
  Index chord_dart(Index chord, bool forward) const { return Index(darts_.size()) + 2 * chord + (forward ? 0 : 1); }
  Index tail_of(Index d) const;

  void emit(const std::vector<std::vector<Index>>& faces_in, ExtractResult& r);

  const TriMesh& m_;
  const VertexData<double>& u_;
  const FaceData<Vec3>& g2_;
  const FlowNet& net_;
  const VertexData<double>& h_;
  const ExtractOptions& opt_;
  const FeatureSkeleton* feat_;
  Angles angles_;
  std::vector<Node> nodes_;
  std::vector<Dart> darts_;
  std::map<std::tuple<int, Index, std::uint64_t>, Index> shared_;
  std::vector<char> critical_;
  std::vector<Index> flat_id_, flat_index_;
  std::vector<std::vector<Index>> flat_sets_;
  std::vector<char> flat_ok_, flat_cycle_;
  std::vector<Index> loop_of_he_, index_in_loop_;
  std::vector<std::vector<std::pair<double, Index>>> loop_nodes_, flat_nodes_;
  std::vector<std::vector<std::pair<double, Index>>> grad_nodes_, iso_nodes_;
  std::map<Index, bool> iso_plus_;
  std::vector<std::pair<Index, Index>> chords_;
  std::size_t split_faces_ = 0;
  std::size_t crossings_ = 0, ends_ = 0;
  // Feature chains: per halfedge its chain, edge index and direction; per vertex its (chain, parameter) pairs.
  std::vector<Index> he_chain_, he_index_;
  std::vector<char> he_forward_, is_corner_;
  std::unordered_map<Index, std::vector<std::pair<Index, double>>> vertex_feats_;
  std::vector<std::vector<std::pair<double, Index>>> chain_nodes_;
  std::vector<Index> merged_into_;
  bool rims_built_ = false;  // the boundary loops' edges are in (add_boundary_edges)
  // Per boundary loop, the forward darts of its rim edges (splice_into_rim
  // adds the halves it makes); per boundary node, its parameter along its loop.
  std::vector<std::vector<Index>> rim_darts_;
  std::unordered_map<Index, double> loop_param_;
};

}  // namespace hquad::flow_graph_internal
