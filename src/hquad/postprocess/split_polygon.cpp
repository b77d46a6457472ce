#include "hquad/postprocess/conforming_internal.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace hquad::conforming_internal {

namespace {

// sin(60 deg): the smallest corner sine of the best triangle, so a triangle's
// shape term is 0 when equilateral and 1 when degenerate.
constexpr double kEquilateralSine = 0.86602540378443865;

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

}  // namespace

Vec3 newell_normal(const Context& c, const Index* v, std::size_t n) {
  const Vec3& p0 = c.pos[v[0]];
  Vec3 newell = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < n; ++i) newell += (c.pos[v[i]] - p0).cross(c.pos[v[i + 1]] - p0);
  return newell;
}

FaceShape measure_face(const Context& c, const Index* v, std::size_t n, const Vec3* reference) {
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

Split best_split(const Context& c, const EdgeSet& edges, const Polygon& poly,
                 const Vec3* reference) {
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

}  // namespace hquad::conforming_internal
