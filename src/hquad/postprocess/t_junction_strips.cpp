#include "hquad/postprocess/conforming_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hquad/postprocess/local_closest.h"

namespace hquad::conforming_internal {

namespace {

// A vertex this close (times the bounding-box diagonal) to an edge it is not
// on counts as a T-junction; ten times the independent evaluator's default.
constexpr double kJunctionTolerance = 1e-5;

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

}  // namespace

std::size_t make_strips(const TriMesh& input, Context& c, std::vector<Polygon>& faces, ConformResult& r,
                        std::vector<MadeStrip>* made_out) {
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

}  // namespace hquad::conforming_internal
