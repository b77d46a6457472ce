#pragma once
// Internal to the conforming post-process, not a public header: what its
// steps share. One step per file:
//   split_polygon.cpp      the best split of one polygon into quads and
//                          triangles (dynamic programming over its chords)
//   odd_face_groups.cpp    odd faces merged into even groups
//   t_junction_strips.cpp  stopped lines carried across quads (strips)
//   conforming.cpp         make_conforming: strips, groups, then every split
//   join_t_junctions.cpp   the strips alone, kept where their faces split well
//   triangulate_faces.cpp  all triangles
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hquad/postprocess/conforming.h"

namespace hquad::conforming_internal {

using Polygon = std::vector<Index>;

constexpr double kPi = 3.14159265358979323846;

// Undirected edges of the mesh being built. A new diagonal must not be an
// edge already: it would be shared by four faces (or two in one direction).
class EdgeSet {
 public:
  explicit EdgeSet(const PolyMesh& m) {
    set_.reserve(2 * m.face_vertices.size());
    for (std::size_t f = 0; f < m.num_faces(); ++f) insert_face(m.face(f), m.face_size(f));
  }
  explicit EdgeSet(const std::vector<std::vector<Index>>& faces) {
    for (const auto& f : faces) insert_face(f.data(), f.size());
  }
  bool has(Index a, Index b) const { return set_.count(key(a, b)) > 0; }
  void insert(Index a, Index b) { set_.insert(key(a, b)); }
  void erase(Index a, Index b) { set_.erase(key(a, b)); }
  void insert_face(const Index* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) insert(v[i], v[(i + 1) % n]);
  }

 private:
  static std::uint64_t key(Index a, Index b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
  }
  std::unordered_set<std::uint64_t> set_;
};

// Cost of a set of pieces, compared lexicographically: invalid pieces
// (degenerate, then misaligned triangles, used only when nothing else
// exists), then poor pieces (skewed quads, and pieces keeping a straight vertex
// as a wide corner), then triangles (quads are preferred), then shape.
struct Cost {
  std::size_t degenerate = 0, misaligned = 0, poor = 0, triangles = 0, pieces = 0;
  double shape = 0;
  double worst_quad_sine = 1;  // smallest corner sine of any quad (not compared)
  std::size_t invalid() const { return degenerate + misaligned; }
  Cost& operator+=(const Cost& o) {
    degenerate += o.degenerate;
    misaligned += o.misaligned;
    poor += o.poor;
    triangles += o.triangles;
    pieces += o.pieces;
    shape += o.shape;
    worst_quad_sine = std::min(worst_quad_sine, o.worst_quad_sine);
    return *this;
  }
  friend Cost operator+(Cost a, const Cost& b) { return a += b; }
  auto counts() const { return std::make_tuple(degenerate, misaligned, poor, triangles); }
  bool counts_less(const Cost& o) const { return counts() < o.counts(); }
  bool operator<(const Cost& o) const {
    if (counts() != o.counts()) return counts_less(o);
    return shape < o.shape;
  }
};

// What the split needs to know about the vertices.
struct Context {
  std::vector<Vec3> pos;       // recentred positions of the surface points (no lost digits)
  std::vector<Vec3> normal;    // unit input normal at each vertex (zero if undefined)
  std::vector<char> straight;  // 1 at straight vertices (ends of stopped lines), #V
  const ConformOptions* options = nullptr;
  double straight_cos = -1;  // cos(straight_angle_deg)
  double normal_cos = 0;     // cos(max_normal_angle_deg)
  bool is_straight(Index v) const { return straight[v] != 0; }
};

// Shape of one face (any size) against its own vector-area normal, as the
// independent evaluator measures it, and its orientation against the input.
struct FaceShape {
  bool inverted = false;    // Newell normal . input normal <= 0
  bool misaligned = false;  // Newell normal farther than max_normal_angle_deg from the input normal
  double min_sine = 0;      // smallest corner sine = scaled Jacobian (<= 0: reflex, folded, degenerate)
  double angle_error = 0;   // mean ((angle - 90 deg) / 90 deg)^2 over the corners
  std::size_t straight_corners = 0;  // corners at straight vertices with angle >= straight_angle_deg
};

struct Split {
  bool possible = false;
  Cost cost;
  std::vector<Polygon> pieces;
};

using Edge = std::pair<Index, Index>;

// ---- polygon splitting (split_polygon.cpp) ----------------------------------

// The Newell (vector-area) normal of the face v[0..n).
Vec3 newell_normal(const Context& c, const Index* v, std::size_t n);

// `reference`, when given, replaces the input normals at the corners.
FaceShape measure_face(const Context& c, const Index* v, std::size_t n, const Vec3* reference = nullptr);

// The best split of a polygon into quads and triangles by dynamic programming
// over its sub-polygons (i, i+1, ..., j) closed by the chord (j, i): the piece
// on that chord is a triangle (i, k, j) or a quad (i, k, l, j), and the rest
// splits recursively. O(n^4) piece evaluations; chords that are already mesh
// edges are excluded. Pieces are compared with the input normals at their
// corners, or with `reference` when given.
Split best_split(const Context& c, const EdgeSet& edges, const Polygon& poly,
                 const Vec3* reference = nullptr);

// ---- odd-face groups (odd_face_groups.cpp) ------------------------------------

// The faces of a group merged in order (each shares one edge with the union
// of the ones before), with the edges that disappear. False if a merge is refused.
bool merge_group(const std::vector<Polygon>& faces, const std::vector<Index>& group, Polygon* merged,
                 std::vector<Edge>* removed);

// The best split of a group merged into one polygon (its inner edges are not
// edges any more while it is computed).
Split split_group(const Context& c, EdgeSet& edges, const std::vector<Polygon>& faces,
                  const std::vector<Index>& group);

// A split that cannot happen counts as worse than any possible one.
Cost cost_or_worst(const Split& s);

// Greedy grouping: each "bad" face (one whose own split has a triangle, a
// poor quad or an invalid piece; odd faces always) is merged with another
// bad face, next to it or across up to max_bridge_faces good faces, when the
// merged polygon splits into fewer such pieces. Best gain first; at equal
// gain fewer faces, then the best-shaped merged pieces. O(F log F) for a
// bounded bridge length. Returns the group of each face (kInvalid if none).
std::vector<std::vector<Index>> group_faces(const Context& c, EdgeSet& edges,
                                            const std::vector<Polygon>& faces, std::vector<Index>& group_of);

// ---- strips (t_junction_strips.cpp) -------------------------------------------

// A strip as made: its faces and the ends of the stopped lines it joins.
struct MadeStrip {
  std::vector<Index> faces;
  std::vector<Index> ends;
};

// Pentagons are joined by the shortest strips, greedily, each face in at
// most one strip; every crossed edge gets a new vertex on the surface near
// its midpoint. Strips go first: halving the quads of a strip keeps their
// shape better than the skewed quads of a merged group. Returns the number
// of strips.
std::size_t make_strips(const TriMesh& input, Context& c, std::vector<Polygon>& faces, ConformResult& r,
                        std::vector<MadeStrip>* made_out = nullptr);

// ---- set-up and statistics (conforming.cpp) -----------------------------------

// Counts the output faces by size and their defects into r.stats.
void count_output(const Context& c, ConformResult& r);

// Throws InputError or OptionError unless the inputs and options fit together.
void check_inputs(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                  const std::vector<char>& straight, const ConformOptions& o);

// Positions, normals and straight flags of the vertices, and the options.
Context make_context(const TriMesh& input, const std::vector<SurfacePoint>& vertex_points,
                     const std::vector<char>& straight_vertices, const ConformOptions& options);

}  // namespace hquad::conforming_internal
