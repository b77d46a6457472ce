#include "hquad/postprocess/conforming.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "hquad/errors.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/mesh/triangulate_polygon.h"

namespace hquad {

namespace {

using Polygon = std::vector<Index>;

constexpr double kPi = 3.14159265358979323846;
// sin(60 deg): the smallest corner sine of the best triangle, so a triangle's
// shape term is 0 when equilateral and 1 when degenerate.
constexpr double kEquilateralSine = 0.86602540378443865;
// A vertex this close (times the bounding-box diagonal) to an edge it is not
// on counts as a T-junction; ten times the independent evaluator's default.
constexpr double kJunctionTolerance = 1e-5;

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

Vec3 newell_normal(const Context& c, const Index* v, std::size_t n) {
  const Vec3& p0 = c.pos[v[0]];
  Vec3 newell = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < n; ++i) newell += (c.pos[v[i]] - p0).cross(c.pos[v[i + 1]] - p0);
  return newell;
}

// `reference`, when given, replaces the input normals at the corners.
FaceShape measure_face(const Context& c, const Index* v, std::size_t n, const Vec3* reference = nullptr) {
  FaceShape s;
  const Vec3 newell = newell_normal(c, v, n);
  Vec3 ref = reference ? *reference : Vec3::Zero();
  for (std::size_t i = 0; i < n && !reference; ++i) ref += c.normal[v[i]];
  // Without an input normal (a vertex of zero-area faces only) nothing can be
  // compared, so the face is not called inverted.
  const double len = newell.norm(), ref_len = ref.norm();
  s.inverted = ref_len > 0 && !(newell.dot(ref) > 0);
  s.misaligned = ref_len > 0 && !(newell.dot(ref) > c.normal_cos * len * ref_len);
  const Vec3 unit = len > 0 ? Vec3(newell / len) : Vec3::Zero();
  s.min_sine = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = c.pos[v[i]];
    const Vec3 e1 = c.pos[v[(i + 1) % n]] - p, e2 = c.pos[v[(i + n - 1) % n]] - p;
    const double l = e1.norm() * e2.norm();
    const double sine = l > 0 ? e1.cross(e2).dot(unit) / l : 0.0;
    const double cosine = l > 0 ? std::clamp(e1.dot(e2) / l, -1.0, 1.0) : 1.0;
    s.min_sine = std::min(s.min_sine, sine);
    const double dev = (std::acos(cosine) - 0.5 * kPi) / (0.5 * kPi);
    s.angle_error += dev * dev / double(n);
    if (c.is_straight(v[i]) && cosine <= c.straight_cos) ++s.straight_corners;
  }
  if (!std::isfinite(s.min_sine)) s.min_sine = 0;
  return s;
}

// Distance between the two diagonal lines over the mean diagonal length (0 = planar).
double quad_planarity(const Context& c, const Index* v) {
  const Vec3 d1 = c.pos[v[2]] - c.pos[v[0]], d2 = c.pos[v[3]] - c.pos[v[1]];
  const Vec3 cr = d1.cross(d2);
  const double len = cr.norm(), mean = 0.5 * (d1.norm() + d2.norm());
  if (!(len > 0) || !(mean > 0)) return 0.0;
  return std::abs((c.pos[v[1]] - c.pos[v[0]]).dot(cr)) / len / mean;
}

// A candidate piece (3 or 4 corners, CCW). A quad that is misaligned with
// the input normal or degenerate (which includes a reflex or straight
// corner) is no option at all; a triangle always is, counted invalid in those
// cases, so that every polygon has some split and the caller can see whether
// it is valid.
struct Piece {
  bool allowed = false;
  Cost cost;
};

Piece evaluate_piece(const Context& c, const Index* v, std::size_t n, const Vec3* reference) {
  const ConformOptions& o = *c.options;
  const FaceShape s = measure_face(c, v, n, reference);
  const bool degenerate = !(s.min_sine > o.degenerate_sine);
  Piece p;
  p.cost.pieces = 1;
  const double penalty = o.straight_penalty * double(s.straight_corners);
  if (n == 4) {
    if (s.misaligned || degenerate) return p;
    p.allowed = true;
    // A quad keeping a straight vertex as a wide corner is nearly a triangle
    // with a T-junction on a side: poor however large its sine still is.
    p.cost.poor = s.min_sine < o.min_quad_sine || s.straight_corners > 0;
    p.cost.shape = (1 - s.min_sine) + s.angle_error + quad_planarity(c, v) + penalty;
    p.cost.worst_quad_sine = s.min_sine;
    return p;
  }
  p.allowed = true;
  p.cost.triangles = 1;
  p.cost.poor = s.straight_corners > 0;  // a T-junction on a side, unresolved
  p.cost.degenerate = degenerate;
  p.cost.misaligned = !degenerate && s.misaligned;
  p.cost.shape = std::max(0.0, 1 - s.min_sine / kEquilateralSine) + penalty;
  return p;
}

struct Split {
  bool possible = false;
  Cost cost;
  std::vector<Polygon> pieces;
};

// The best split of a polygon into quads and triangles by dynamic programming
// over its sub-polygons (i, i+1, ..., j) closed by the chord (j, i): the piece
// on that chord is a triangle (i, k, j) or a quad (i, k, l, j), and the rest
// splits recursively. O(n^4) piece evaluations; chords that are already mesh
// edges are excluded. Pieces are compared with the input normals at their
// corners, or with `reference` when given.
Split best_split(const Context& c, const EdgeSet& edges, const Polygon& poly,
                 const Vec3* reference = nullptr) {
  const std::size_t n = poly.size();
  Split out;
  if (n < 3) return out;
  auto at = [n](std::size_t i, std::size_t j) { return i * n + j; };
  std::vector<char> chord_ok(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool side = j == i + 1 || (i == 0 && j == n - 1);
      chord_ok[at(i, j)] = side || (poly[i] != poly[j] && !edges.has(poly[i], poly[j]));
    }
  struct Cell {
    bool possible = false;
    Cost cost;
    std::size_t k = 0, l = 0;  // the piece (i, k, j) or, with l > k, (i, k, l, j)
  };
  std::vector<Cell> best(n * n);
  for (std::size_t i = 0; i + 1 < n; ++i) best[at(i, i + 1)].possible = true;
  auto consider = [](Cell& cell, const Cost& cost, std::size_t k, std::size_t l) {
    if (!cell.possible || cost < cell.cost) cell = {true, cost, k, l};
  };
  for (std::size_t len = 2; len < n; ++len) {
    for (std::size_t i = 0; i + len < n; ++i) {
      const std::size_t j = i + len;
      Cell& cell = best[at(i, j)];
      if (!chord_ok[at(i, j)]) continue;
      for (std::size_t k = i + 1; k < j; ++k) {
        const Cell& a = best[at(i, k)];
        if (!a.possible) continue;
        if (best[at(k, j)].possible) {
          const Index tri[3] = {poly[i], poly[k], poly[j]};
          const Piece p = evaluate_piece(c, tri, 3, reference);
          if (p.allowed) consider(cell, p.cost + a.cost + best[at(k, j)].cost, k, k);
        }
        for (std::size_t l = k + 1; l < j; ++l) {
          const Cell& b = best[at(k, l)];
          const Cell& d = best[at(l, j)];
          if (!b.possible || !d.possible) continue;
          const Index quad[4] = {poly[i], poly[k], poly[l], poly[j]};
          const Piece p = evaluate_piece(c, quad, 4, reference);
          if (p.allowed) consider(cell, p.cost + a.cost + b.cost + d.cost, k, l);
        }
      }
    }
  }
  const Cell& root = best[at(0, n - 1)];
  if (!root.possible) return out;
  out.possible = true;
  out.cost = root.cost;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j == i + 1) continue;
    const Cell& cell = best[at(i, j)];
    if (cell.l > cell.k) {
      out.pieces.push_back({poly[i], poly[cell.k], poly[cell.l], poly[j]});
      stack.push_back({i, cell.k});
      stack.push_back({cell.k, cell.l});
      stack.push_back({cell.l, j});
    } else {
      out.pieces.push_back({poly[i], poly[cell.k], poly[j]});
      stack.push_back({i, cell.k});
      stack.push_back({cell.k, j});
    }
  }
  return out;
}

using Edge = std::pair<Index, Index>;

// Merges B into A across their shared edge (a -> b in A, b -> a in B): A
// from b round to a, then B strictly between a and b. Refused (false, A
// unchanged) unless they share exactly one edge and no other vertex, since
// a second shared vertex would repeat in the merged polygon.
bool merge_into(Polygon& A, const Polygon& B, Edge* removed) {
  std::size_t shared = 0;
  for (Index x : A) shared += std::count(B.begin(), B.end(), x) > 0;
  if (shared != 2) return false;
  const std::size_t na = A.size(), nb = B.size();
  for (std::size_t i = 0; i < na; ++i) {
    const Index a = A[i], b = A[(i + 1) % na];
    const auto jb = std::find(B.begin(), B.end(), b);
    if (jb == B.end() || B[(std::size_t(jb - B.begin()) + 1) % nb] != a) continue;
    Polygon out;
    out.reserve(na + nb - 2);
    for (std::size_t t = 0; t < na; ++t) out.push_back(A[(i + 1 + t) % na]);  // b ... a
    const std::size_t ja = (std::size_t(jb - B.begin()) + 1) % nb;
    for (std::size_t t = 1; t + 1 < nb; ++t) out.push_back(B[(ja + t) % nb]);  // strictly between a and b
    A = std::move(out);
    *removed = {a, b};
    return true;
  }
  return false;
}

// The faces of a group merged in order (each shares one edge with the union
// of the ones before), with the edges that disappear. False if a merge is refused.
bool merge_group(const std::vector<Polygon>& faces, const std::vector<Index>& group, Polygon* merged,
                 std::vector<Edge>* removed) {
  *merged = faces[group[0]];
  removed->clear();
  for (std::size_t k = 1; k < group.size(); ++k) {
    Edge e;
    if (!merge_into(*merged, faces[group[k]], &e)) return false;
    removed->push_back(e);
  }
  return true;
}

// The best split of a group merged into one polygon (its inner edges are not
// edges any more while it is computed).
Split split_group(const Context& c, EdgeSet& edges, const std::vector<Polygon>& faces,
                  const std::vector<Index>& group) {
  Polygon merged;
  std::vector<Edge> removed;
  if (!merge_group(faces, group, &merged, &removed) || merged.size() > c.options->max_polygon_size) return {};
  for (const Edge& e : removed) edges.erase(e.first, e.second);
  Split s = best_split(c, edges, merged);
  for (const Edge& e : removed) edges.insert(e.first, e.second);
  return s;
}

// A split that cannot happen counts as worse than any possible one.
Cost cost_or_worst(const Split& s) {
  if (s.possible) return s.cost;
  Cost worst;
  worst.degenerate = std::size_t(1) << 40;
  return worst;
}

// Faces sharing an edge with each face (manifold edges only), except across
// edges where the two faces' normals differ by more than the feature angle:
// such an edge follows a sharp feature and must stay.
std::vector<std::vector<Index>> face_neighbours(const Context& c, const std::vector<Polygon>& faces) {
  struct Side {
    Index lo, hi, face;
  };
  std::vector<Side> sides;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Polygon& p = faces[f];
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Index a = p[i], b = p[(i + 1) % p.size()];
      sides.push_back({std::min(a, b), std::max(a, b), Index(f)});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  std::vector<Vec3> normal(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    normal[f] = newell_normal(c, faces[f].data(), faces[f].size());
  const double feature_cos = std::cos(c.options->feature_angle_deg * kPi / 180.0);
  auto smooth = [&](Index f, Index g) {
    return normal[f].dot(normal[g]) >= feature_cos * normal[f].norm() * normal[g].norm();
  };
  std::vector<std::vector<Index>> out(faces.size());
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi) ++j;
    if (j - i == 2 && sides[i].face != sides[i + 1].face && smooth(sides[i].face, sides[i + 1].face)) {
      out[sides[i].face].push_back(sides[i + 1].face);
      out[sides[i + 1].face].push_back(sides[i].face);
    }
    i = j;
  }
  return out;
}

// A group worth merging: what it saves over its faces split alone.
struct Candidate {
  std::vector<Index> faces;                 // in merge order: a bad face, bridge faces, a bad face
  std::tuple<long, long, long, long> gain;  // degenerate, misaligned, poor, triangles saved
  double mean_shape = 0;                    // mean shape cost of the merged pieces
};

// Candidate groups from `f`: paths f, m_1, ..., m_k, g through at most
// max_bridge_faces good faces to another bad face g > f (breadth first, so
// each g is reached by one shortest path).
void candidates_from(Index f, const Context& c, EdgeSet& edges, const std::vector<Polygon>& faces,
                     const std::vector<std::vector<Index>>& nb, const std::vector<Split>& alone,
                     const std::vector<char>& bad, std::vector<Index>& parent, std::vector<Candidate>& out) {
  const std::size_t max_depth = c.options->max_bridge_faces + 1;
  // A face with no valid split of its own may also merge with a good neighbour.
  const bool broken = cost_or_worst(alone[f]).invalid() > 0;
  std::vector<Index> visited{f}, frontier{f};
  parent[f] = f;
  for (std::size_t depth = 1; depth <= max_depth && !frontier.empty(); ++depth) {
    std::vector<Index> next;
    for (Index x : frontier)
      for (Index y : nb[x]) {
        if (parent[y] != kInvalid) continue;
        parent[y] = x;
        visited.push_back(y);
        if (!bad[y]) next.push_back(y);  // a bridge face: go on through it
        if (!bad[y] && !(broken && depth == 1)) continue;
        if (bad[y] && y < f) continue;  // the same group is found from y
        Candidate cand;
        for (Index z = y; z != f; z = parent[z]) cand.faces.push_back(z);
        cand.faces.push_back(f);
        std::reverse(cand.faces.begin(), cand.faces.end());
        const Split merged = split_group(c, edges, faces, cand.faces);
        if (!merged.possible || merged.cost.invalid() > 0) continue;
        if (merged.cost.worst_quad_sine < c.options->group_min_sine) continue;
        Cost separate;
        for (Index z : cand.faces) separate += cost_or_worst(alone[z]);
        if (!merged.cost.counts_less(separate)) continue;
        const Cost& m = merged.cost;
        cand.gain = {long(separate.degenerate) - long(m.degenerate),
                     long(separate.misaligned) - long(m.misaligned), long(separate.poor) - long(m.poor),
                     long(separate.triangles) - long(m.triangles)};
        cand.mean_shape = m.shape / double(std::max<std::size_t>(1, m.pieces));
        out.push_back(std::move(cand));
      }
    frontier = std::move(next);
  }
  for (Index x : visited) parent[x] = kInvalid;
}

// Greedy grouping: each "bad" face (one whose own split has a triangle, a
// poor quad or an invalid piece; odd faces always) is merged with another
// bad face, next to it or across up to max_bridge_faces good faces, when the
// merged polygon splits into fewer such pieces. Best gain first; at equal
// gain fewer faces, then the best-shaped merged pieces. O(F log F) for a
// bounded bridge length. Returns the group of each face (kInvalid if none).
std::vector<std::vector<Index>> group_faces(const Context& c, EdgeSet& edges,
                                            const std::vector<Polygon>& faces, std::vector<Index>& group_of) {
  const std::size_t nf = faces.size();
  std::vector<Split> alone(nf);
  std::vector<char> bad(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (faces[f].size() <= c.options->max_polygon_size) alone[f] = best_split(c, edges, faces[f]);
    const Cost k = cost_or_worst(alone[f]);
    bad[f] = k.invalid() + k.poor + k.triangles > 0;
  }
  const std::vector<std::vector<Index>> nb = face_neighbours(c, faces);
  std::vector<Candidate> cands;
  std::vector<Index> parent(nf, kInvalid);
  for (std::size_t f = 0; f < nf; ++f)
    if (bad[f]) candidates_from(Index(f), c, edges, faces, nb, alone, bad, parent, cands);
  std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
    if (x.gain != y.gain) return x.gain > y.gain;
    if (x.faces.size() != y.faces.size()) return x.faces.size() < y.faces.size();
    if (x.mean_shape != y.mean_shape) return x.mean_shape < y.mean_shape;
    return x.faces < y.faces;
  });
  std::vector<std::vector<Index>> groups;
  group_of.assign(nf, kInvalid);
  for (const Candidate& cand : cands) {
    if (std::any_of(cand.faces.begin(), cand.faces.end(), [&](Index z) { return group_of[z] != kInvalid; }))
      continue;
    for (Index z : cand.faces) group_of[z] = Index(groups.size());
    groups.push_back(cand.faces);
  }
  return groups;
}

// ---- Strips: a T-junction carried across quads to a partner ---------------
//
// A pentagon is a quad with a T-junction s on one side; no split of it alone
// avoids a triangle. Continuing the stopped line from s across the pentagon,
// straight through the quads beyond (in at one side, out at the opposite
// one) to another such pentagon entered opposite its own T-junction, and
// putting a new vertex where it crosses each edge, makes every face of the
// strip even: each pentagon becomes a hexagon that splits into two quads at
// s, each quad a hexagon that splits into two halves (Alliez et al. 2003).

// The corner of a pentagon with a straight angle (its widest, at least
// straight_angle_deg), or -1.
int straight_corner(const Context& c, const Polygon& p) {
  if (p.size() != 5) return -1;
  int best = -1;
  double best_cos = c.straight_cos;
  for (std::size_t i = 0; i < 5; ++i) {
    const Vec3& q = c.pos[p[i]];
    const Vec3 e1 = c.pos[p[(i + 1) % 5]] - q, e2 = c.pos[p[(i + 4) % 5]] - q;
    const double l = e1.norm() * e2.norm();
    if (!(l > 0)) return -1;
    const double cosine = e1.dot(e2) / l;
    if (cosine <= best_cos) {
      best_cos = cosine;
      best = int(i);
    }
  }
  return best;
}

// Face and corner of every directed side a -> b.
class SideMap {
 public:
  explicit SideMap(const std::vector<Polygon>& faces) {
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::size_t i = 0; i < faces[f].size(); ++i)
        map_[key(faces[f][i], faces[f][(i + 1) % faces[f].size()])] = {Index(f), Index(i)};
  }
  /// (face, corner) of the side a -> b, or (kInvalid, kInvalid).
  std::pair<Index, Index> find(Index a, Index b) const {
    const auto it = map_.find(key(a, b));
    return it == map_.end() ? std::make_pair(kInvalid, kInvalid) : it->second;
  }

 private:
  static std::uint64_t key(Index a, Index b) { return (std::uint64_t(a) << 32) | std::uint64_t(b); }
  std::unordered_map<std::uint64_t, std::pair<Index, Index>> map_;
};

struct Strip {
  std::vector<Index> faces;   // pentagon, quads, and a pentagon unless it ends on the boundary
  std::vector<Edge> crossed;  // crossed[k] runs a -> b in faces[k], between faces[k] and faces[k+1] (if any)
};

// The strip from pentagon f, if it reaches a partner (or the boundary)
// within max_strip_quads free quads.
bool walk_strip(const Context& c, const std::vector<Polygon>& faces, const SideMap& sides,
                const std::vector<int>& corner, const std::vector<char>& busy,
                const std::vector<Vec3>& normal, Index f, Strip* out) {
  const double feature_cos = std::cos(c.options->feature_angle_deg * kPi / 180.0);
  out->faces.assign(1, f);
  out->crossed.clear();
  Index face = f;
  std::size_t side = (std::size_t(corner[f]) + 2) % 5;  // the side across from the T-junction
  for (std::size_t step = 0; step <= c.options->max_strip_quads; ++step) {
    const Polygon& p = faces[face];
    const Index a = p[side], b = p[(side + 1) % p.size()];
    const auto [next, j] = sides.find(b, a);
    out->crossed.push_back({a, b});
    if (next == kInvalid) return true;  // a boundary edge: the line ends there
    if (busy[next] || std::find(out->faces.begin(), out->faces.end(), next) != out->faces.end()) return false;
    // A new vertex on an edge along a sharp feature would pull it off the crease.
    if (normal[face].dot(normal[next]) < feature_cos * normal[face].norm() * normal[next].norm())
      return false;
    out->faces.push_back(next);
    const std::size_t n = faces[next].size();
    if (n == 5) return corner[next] >= 0 && (std::size_t(corner[next]) + 2) % 5 == j && next != f;
    if (n != 4) return false;
    face = next;
    side = (j + 2) % 4;
  }
  return false;
}

// A point of the input surface nearest to p, found by a walk over the input
// faces around the surface points a and b (p is their chord's midpoint, so
// the point sought is within reach of both): no global search.
class LocalClosest {
 public:
  explicit LocalClosest(const TriMesh& m) : m_(m), stamp_(m.num_faces(), 0) {}

  SurfacePoint near(const SurfacePoint& a, const SurfacePoint& b, const Vec3& p) {
    ++round_;
    const double reach = 1.5 * std::max((a.position(m_) - p).norm(), (b.position(m_) - p).norm());
    std::vector<Index> queue;
    for (const SurfacePoint* s : {&a, &b}) seed(*s, queue);
    double best = std::numeric_limits<double>::infinity();
    Index best_face = kInvalid;
    Vec3 best_bary = Vec3::Zero();
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const Index f = queue[k];
      const Triangle& t = m_.triangle(f);
      const Vec3 bc = closest_point_on_triangle(p, m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
      const double d =
          (bc[0] * m_.position(t[0]) + bc[1] * m_.position(t[1]) + bc[2] * m_.position(t[2]) - p).norm();
      if (d < best) {
        best = d;
        best_face = f;
        best_bary = bc;
      }
      if (d > reach) continue;  // too far to lead anywhere closer
      for (Index i = 0; i < 3; ++i) {
        const Index h = m_.twin(3 * f + i);
        if (h != kInvalid) visit(TriMesh::face_of(h), queue);
      }
    }
    return SurfacePoint::in_face(best_face, best_bary);
  }

 private:
  void visit(Index f, std::vector<Index>& queue) {
    if (stamp_[f] == round_) return;
    stamp_[f] = round_;
    queue.push_back(f);
  }
  void seed(const SurfacePoint& s, std::vector<Index>& queue) {
    switch (s.kind) {
      case SurfacePoint::Kind::Vertex:
        m_.for_each_outgoing(s.element, [&](Index h) { visit(TriMesh::face_of(h), queue); });
        break;
      case SurfacePoint::Kind::Edge:
        visit(TriMesh::face_of(s.element), queue);
        if (m_.twin(s.element) != kInvalid) visit(TriMesh::face_of(m_.twin(s.element)), queue);
        break;
      case SurfacePoint::Kind::Face:
        visit(s.element, queue);
        break;
    }
  }
  const TriMesh& m_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t round_ = 0;
};

// Pentagons are joined by the shortest strips, greedily, each face in at
// most one strip; every crossed edge gets a new vertex on the surface near
// its midpoint. Strips go first: halving the quads of a strip keeps their
// shape better than the skewed quads of a merged group. Returns the number
// of strips.
// A strip as made: its faces and the ends of the stopped lines it joins.
struct MadeStrip {
  std::vector<Index> faces;
  std::vector<Index> ends;
};

std::size_t make_strips(const TriMesh& input, Context& c, std::vector<Polygon>& faces, ConformResult& r,
                        std::vector<MadeStrip>* made_out = nullptr) {
  const std::size_t nf = faces.size();
  std::vector<int> corner(nf, -1);
  std::vector<char> busy(nf, 0);
  std::vector<Vec3> normal(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    corner[f] = straight_corner(c, faces[f]);
    normal[f] = newell_normal(c, faces[f].data(), faces[f].size());
  }
  const SideMap sides(faces);
  std::vector<Strip> strips;
  for (std::size_t f = 0; f < nf; ++f) {
    Strip s;
    // Each strip between two pentagons is found from both; keep one.
    if (corner[f] >= 0 && !busy[f] && walk_strip(c, faces, sides, corner, busy, normal, Index(f), &s) &&
        (s.faces.size() == s.crossed.size() || s.faces.back() > f))
      strips.push_back(std::move(s));
  }
  std::stable_sort(strips.begin(), strips.end(),
                   [](const Strip& x, const Strip& y) { return x.faces.size() < y.faces.size(); });
  // Faces around each vertex, for the check that a new vertex lies on no other edge.
  std::vector<std::vector<Index>> around(c.pos.size());
  for (std::size_t f = 0; f < nf; ++f)
    for (Index v : faces[f]) around[v].push_back(Index(f));
  const double tol = kJunctionTolerance * input.bbox_diagonal();
  auto clear_of_edges = [&](const Vec3& w, Index a, Index b) {
    for (Index v : {a, b})
      for (Index f : around[v]) {
        const Polygon& p = faces[f];
        for (std::size_t i = 0; i < p.size(); ++i) {
          const Vec3 &x = c.pos[p[i]], &y = c.pos[p[(i + 1) % p.size()]];
          const double t = std::clamp((w - x).dot(y - x) / std::max((y - x).squaredNorm(), 1e-300), 0.0, 1.0);
          const bool on_ab =
              (p[i] == a && p[(i + 1) % p.size()] == b) || (p[i] == b && p[(i + 1) % p.size()] == a);
          if (!on_ab && (x + t * (y - x) - w).norm() <= tol) return false;
        }
      }
    return true;
  };
  LocalClosest closest(input);
  std::size_t made = 0;
  for (const Strip& s : strips) {
    if (std::any_of(s.faces.begin(), s.faces.end(), [&](Index f) { return busy[f] != 0; })) continue;
    std::vector<SurfacePoint> points;
    bool clear = true;
    for (const auto& [a, b] : s.crossed) {
      points.push_back(closest.near(r.vertex_points[a], r.vertex_points[b], 0.5 * (c.pos[a] + c.pos[b])));
      // Near-collinear neighbours (slivers in the input) could put it on
      // another edge: a T-junction, the very thing being removed.
      clear = clear && clear_of_edges(points.back().position(input), a, b);
    }
    if (!clear) continue;
    for (Index f : s.faces) busy[f] = 1;
    if (made_out) {
      MadeStrip ms;
      ms.faces = s.faces;
      for (Index f : {s.faces.front(), s.faces.back()})
        if (corner[f] >= 0) ms.ends.push_back(faces[f][std::size_t(corner[f])]);
      made_out->push_back(std::move(ms));
    }
    ++made;
    r.stats.boundary_strips += s.faces.size() == s.crossed.size();
    for (std::size_t k = 0; k < s.crossed.size(); ++k) {
      const auto [a, b] = s.crossed[k];
      const Index w = Index(c.pos.size());
      const SurfacePoint& sp = points[k];
      c.pos.push_back(sp.position(input));
      c.normal.push_back(surface_normal(input, sp));
      c.straight.push_back(0);
      r.vertex_points.push_back(sp);
      r.mesh.positions.push_back(c.pos.back() + input.origin());
      // w goes between a and b in both faces of the edge (one on the boundary).
      for (const auto& [k_face, from] : {std::make_pair(k, a), std::make_pair(k + 1, b)}) {
        if (k_face >= s.faces.size()) continue;
        Polygon& p = faces[s.faces[k_face]];
        p.insert(std::find(p.begin(), p.end(), from) + 1, w);
      }
    }
  }
  return made;
}

// Builds the output face by face, recomputing each split against the edges
// made so far so no diagonal is created twice.
class Builder {
 public:
  Builder(const Context& c, EdgeSet& edges, ConformResult& r) : c_(c), edges_(edges), r_(r) {}

  void single(const Polygon& p) {
    const ConformOptions& o = *c_.options;
    if (p.size() > o.max_polygon_size) {
      ++r_.stats.ear_clipped;
      ++r_.stats.split_polygons;
      for (const Triangle& t : triangulate_polygon(c_.pos, p.data(), p.size())) emit({t[0], t[1], t[2]});
      return;
    }
    Split s = best_split(c_, edges_, p);
    if (s.possible && s.cost.invalid() > 0 && p.size() > 4) {
      // The input normals at the corners disagree so much (a polygon wrapped
      // around a thin part) that no split agrees with them: split it so the
      // pieces agree with the polygon itself, which is no worse than it was;
      // failing that, take the split with the fewest misaligned triangles,
      // since a polygon of more than four sides is no output at all.
      const Vec3 own = newell_normal(c_, p.data(), p.size());
      Split t = best_split(c_, edges_, p, &own);
      if (t.possible && t.cost.invalid() == 0) {
        ++r_.stats.fallback_splits;
        r_.stats.fallback_faces += t.pieces.size();
        emit_split(p, t);
        return;
      }
      // Every split has a degenerate piece when the polygon itself has
      // coincident or collinear corners; the fewest such pieces carry that
      // defect on, unless the caller wants to see the polygon instead.
      if (s.cost.degenerate == 0 || !c_.options->keep_unsplittable) {
        ++r_.stats.forced_splits;
        r_.stats.fallback_faces += s.pieces.size();
        emit_split(p, s);
        return;
      }
    }
    if (!s.possible || s.cost.invalid() > 0) {
      // Every way to split it is invalid (a quad or triangle is kept as it
      // is; a larger polygon only with keep_unsplittable, or when every chord
      // is an edge already): keep it and let the caller see it.
      if (p.size() > 4) ++r_.stats.unsplit_polygons;
      emit(p);
      return;
    }
    emit_split(p, s);
  }

  // Tries the merged group; falls back to its faces one by one when, against
  // the edges as they are now, the merge no longer pays.
  void group(const std::vector<Polygon>& faces, const std::vector<Index>& g) {
    const Split merged = split_group(c_, edges_, faces, g);
    Cost separate;
    for (Index f : g) separate += cost_or_worst(best_split(c_, edges_, faces[f]));
    if (!merged.possible || merged.cost.invalid() > 0 || !merged.cost.counts_less(separate)) {
      ++r_.stats.ungrouped;
      for (Index f : g) single(faces[f]);
      return;
    }
    Polygon unused;
    std::vector<Edge> removed;
    merge_group(faces, g, &unused, &removed);
    for (const Edge& e : removed) edges_.erase(e.first, e.second);
    ++r_.stats.merged_groups;
    r_.stats.merged_faces += g.size();
    ++r_.stats.split_polygons;
    for (const Polygon& q : merged.pieces) emit(q);
  }

 private:
  void emit_split(const Polygon& p, const Split& s) {
    if (s.pieces.size() > 1) {
      ++r_.stats.split_polygons;
      if (p.size() == 4) ++r_.stats.split_quads;
    }
    for (const Polygon& q : s.pieces) emit(q);
  }

  void emit(const Polygon& p) {
    r_.mesh.add_face(p);
    edges_.insert_face(p.data(), p.size());
  }
  const Context& c_;
  EdgeSet& edges_;
  ConformResult& r_;
};

void count_output(const Context& c, ConformResult& r) {
  const ConformOptions& o = *c.options;
  ConformStats& st = r.stats;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index n = r.mesh.face_size(f);
    const FaceShape s = measure_face(c, r.mesh.face(f), n);
    if (n == 3)
      ++st.triangles_out;
    else if (n == 4)
      ++st.quads_out;
    else
      ++st.other_out;
    if (n == 4 && s.min_sine < o.min_quad_sine) ++st.poor_quads_out;
    st.inverted_out += s.inverted;
    // Only triangles and quads: a kept polygon's straight corners are not degeneracy.
    st.degenerate_out += n <= 4 && !(s.min_sine > o.degenerate_sine);
    st.straight_corners_out += s.straight_corners;
  }
}

void check_inputs(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& points,
                  const std::vector<char>& straight, const ConformOptions& o) {
  mesh.validate();
  if (points.size() != mesh.num_vertices())
    throw InputError("make_conforming: " + std::to_string(points.size()) + " surface points for " +
                     std::to_string(mesh.num_vertices()) + " vertices");
  if (!straight.empty() && straight.size() != mesh.num_vertices())
    throw InputError("make_conforming: " + std::to_string(straight.size()) + " straight-vertex flags for " +
                     std::to_string(mesh.num_vertices()) + " vertices");
  if (!(o.min_quad_sine >= 0 && o.min_quad_sine < 1) || !(o.degenerate_sine >= 0 && o.degenerate_sine < 1) ||
      !(o.straight_angle_deg > 0 && o.straight_angle_deg <= 180) || !(o.straight_penalty >= 0) ||
      !(o.max_normal_angle_deg > 0 && o.max_normal_angle_deg <= 90) ||
      !(o.group_min_sine >= 0 && o.group_min_sine < 1) ||
      !(o.feature_angle_deg > 0 && o.feature_angle_deg <= 180) || o.max_bridge_faces > 8 ||
      o.max_polygon_size < 4)
    throw OptionError("make_conforming: options out of range");
  for (const SurfacePoint& p : points) p.validate(input);
}


// Positions, normals and straight flags of the vertices, and the options.
Context make_context(const TriMesh& input, const std::vector<SurfacePoint>& vertex_points,
                     const std::vector<char>& straight_vertices, const ConformOptions& options) {
  Context c;
  c.options = &options;
  c.straight = straight_vertices.empty() ? std::vector<char>(vertex_points.size(), 0) : straight_vertices;
  c.straight_cos = std::cos(options.straight_angle_deg * kPi / 180.0);
  c.normal_cos = std::cos(options.max_normal_angle_deg * kPi / 180.0);
  c.pos.reserve(vertex_points.size());
  c.normal.reserve(vertex_points.size());
  for (const SurfacePoint& p : vertex_points) {
    c.pos.push_back(p.position(input));
    c.normal.push_back(surface_normal(input, p));
  }
  return c;
}

}  // namespace

ConformResult make_conforming(const TriMesh& input, const PolyMesh& mesh,
                              const std::vector<SurfacePoint>& vertex_points,
                              const std::vector<char>& straight_vertices, const ConformOptions& options) {
  check_inputs(input, mesh, vertex_points, straight_vertices, options);
  Context c = make_context(input, vertex_points, straight_vertices, options);

  const std::size_t nf = mesh.num_faces();
  std::vector<Polygon> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));

  ConformResult r;
  r.mesh.positions = mesh.positions;
  r.vertex_points = vertex_points;
  if (options.strips) {
    const std::size_t before = c.pos.size();
    r.stats.strips = make_strips(input, c, faces, r);
    r.stats.added_vertices = c.pos.size() - before;
  }
  std::vector<Index> group_of(nf, kInvalid);
  std::vector<std::vector<Index>> groups;
  if (options.pair_faces) {
    EdgeSet edges(faces);
    groups = group_faces(c, edges, faces, group_of);
  }
  EdgeSet edges(faces);
  Builder build(c, edges, r);
  // Each group is built where its first face was, so output order follows input order.
  std::vector<char> done(groups.size(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index g = group_of[f];
    if (g == kInvalid) {
      build.single(faces[f]);
    } else if (!done[g]) {
      done[g] = 1;
      build.group(faces, groups[g]);
    }
  }
  count_output(c, r);
  return r;
}

ConformResult join_t_junctions(const TriMesh& input, const PolyMesh& mesh, const std::vector<SurfacePoint>& vertex_points,
                               const std::vector<char>& straight_vertices, const ConformOptions& options,
                               std::vector<char>* straight_out) {
  check_inputs(input, mesh, vertex_points, straight_vertices, options);
  Context c = make_context(input, vertex_points, straight_vertices, options);
  const std::size_t nf = mesh.num_faces();
  std::vector<Polygon> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) faces[f].assign(mesh.face(f), mesh.face(f) + mesh.face_size(f));
  const std::vector<Polygon> original = faces;
  ConformResult all;
  all.mesh.positions = mesh.positions;
  all.vertex_points = vertex_points;
  std::vector<MadeStrip> strips;
  make_strips(input, c, faces, all, &strips);
  // A strip is kept only if every face of it splits into good quads along
  // the carried-on line; otherwise its faces stay as they were.
  EdgeSet edges(faces);
  std::vector<std::vector<Polygon>> pieces(nf);
  std::vector<char> straight = c.straight;
  std::size_t kept = 0;
  for (const MadeStrip& st : strips) {
    std::vector<Split> splits;
    bool good = true;
    for (Index f : st.faces) {
      splits.push_back(best_split(c, edges, faces[f]));
      const Split& sp = splits.back();
      good = good && sp.possible && sp.cost.invalid() == 0 && sp.cost.triangles == 0 && sp.cost.poor == 0;
    }
    if (!good) continue;
    ++kept;
    for (std::size_t k = 0; k < st.faces.size(); ++k) {
      pieces[st.faces[k]] = splits[k].pieces;
      for (const Polygon& q : splits[k].pieces) edges.insert_face(q.data(), q.size());
    }
    for (Index v : st.ends) straight[v] = 0;
  }
  // The output, without the vertices of strips given up.
  ConformResult r;
  std::vector<Index> id(c.pos.size(), kInvalid);
  std::vector<char> straight_kept;
  auto use = [&](Index v) {
    if (id[v] == kInvalid) {
      id[v] = Index(r.mesh.positions.size());
      r.mesh.positions.push_back(all.mesh.positions[v]);
      r.vertex_points.push_back(all.vertex_points[v]);
      straight_kept.push_back(straight[v]);
    }
    return id[v];
  };
  for (Index v = 0; v < vertex_points.size(); ++v) use(v);  // the input's vertices keep their indices
  for (std::size_t f = 0; f < nf; ++f) {
    const std::vector<Polygon> own = {original[f]};
    for (const Polygon& q : pieces[f].empty() ? own : pieces[f]) {
      Polygon out;
      for (Index v : q) out.push_back(use(v));
      r.mesh.add_face(out);
    }
    if (!pieces[f].empty() && pieces[f].size() > 1) ++r.stats.split_polygons;
  }
  r.stats.strips = kept;
  r.stats.added_vertices = r.mesh.positions.size() - vertex_points.size();
  count_output(make_context(input, r.vertex_points, straight_kept, options), r);
  if (straight_out) *straight_out = straight_kept;
  return r;
}

PolyMesh triangulate_faces(const PolyMesh& mesh) {
  mesh.validate();
  PolyMesh out;
  out.positions = mesh.positions;
  EdgeSet edges(mesh);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* v = mesh.face(f);
    if (n == 3) {
      out.add_face(v, 3);
    } else if (n == 4) {
      const std::vector<Vec3>& p = mesh.positions;
      bool use02 = (p[v[2]] - p[v[0]]).squaredNorm() <= (p[v[3]] - p[v[1]]).squaredNorm();
      // An existing edge as diagonal would be shared by four faces.
      if (use02 && edges.has(v[0], v[2]) && !edges.has(v[1], v[3]))
        use02 = false;
      else if (!use02 && edges.has(v[1], v[3]) && !edges.has(v[0], v[2]))
        use02 = true;
      if (use02) {
        out.add_face({v[0], v[1], v[2]});
        out.add_face({v[0], v[2], v[3]});
        edges.insert(v[0], v[2]);
      } else {
        out.add_face({v[1], v[2], v[3]});
        out.add_face({v[1], v[3], v[0]});
        edges.insert(v[1], v[3]);
      }
    } else {
      for (const Triangle& t : triangulate_polygon(mesh.positions, v, n)) {
        out.add_face({t[0], t[1], t[2]});
        edges.insert_face(t.data(), 3);
      }
    }
  }
  return out;
}

}  // namespace hquad
