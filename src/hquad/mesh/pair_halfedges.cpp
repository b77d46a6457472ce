#include "hquad/mesh/pair_halfedges.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>

#include "hquad/errors.h"
#include "hquad/mesh/union_find.h"

namespace hquad {

namespace {

struct EdgeFace {
  Index h;        // the face's halfedge on the edge
  int dir;        // +1 where it runs lo -> hi, -1 where it runs hi -> lo
  double angle;   // of the face's third corner around the edge, in (-pi, pi]
  double region;  // faces of its sheet (reached across manifold edges only)
};

// What a choice of pairs costs, compared in this order: the faces of the
// sheets left with a boundary at the edge (so a pocket or fin loses its
// face, not the large surface it is glued to); the faces lying inside the
// wedge a pair encloses (its two faces turn their backs to it), which is
// empty for a solid; how far the pairs are from flat continuations.
using Cost = std::array<double, 3>;

Cost operator+(const Cost& a, const Cost& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

// Above this many faces on one edge the exact choice (cubic in the count) is
// replaced by pairing neighbours greedily; real meshes have 3 or 4.
constexpr std::size_t kExactLimit = 64;

// The cheapest set of non-crossing pairs of faces in `ring` (sorted by
// angle) that run the edge in opposite directions; chords on the circle of
// directions cross exactly when they cross on the sorted line, so an
// interval recursion over the line finds it. Writes `mate` (n: unpaired).
void pair_exactly(const std::vector<EdgeFace>& ring, std::vector<std::size_t>& mate) {
  const std::size_t n = ring.size();
  auto pair_cost = [&](std::size_t i, std::size_t k) {
    // ring[i] running hi -> lo has its normal clockwise of it, ring[k]
    // running lo -> hi counter-clockwise: both face away from the arc from
    // i to k, which they then enclose; otherwise they enclose the other arc.
    const double inside = ring[i].dir < 0 ? double(k - i - 1) : double(n - (k - i + 1));
    return Cost{0.0, inside, std::abs(ring[k].angle - ring[i].angle - M_PI)};
  };
  // best[l][r + 1]: the cheapest choice within ring[l..r]; how[..]: l's mate or n.
  std::vector<std::vector<Cost>> best(n + 1, std::vector<Cost>(n + 1, Cost{0, 0, 0}));
  std::vector<std::vector<std::size_t>> how(n + 1, std::vector<std::size_t>(n + 1, n));
  for (std::size_t len = 1; len <= n; ++len)
    for (std::size_t l = 0; l + len <= n; ++l) {
      const std::size_t r = l + len;  // exclusive
      Cost c = Cost{ring[l].region, 0, 0} + best[l + 1][r];
      std::size_t choice = n;
      for (std::size_t k = l + 1; k < r; ++k) {
        if (ring[k].dir == ring[l].dir) continue;
        const Cost d = pair_cost(l, k) + best[l + 1][k] + best[k + 1][r];
        if (d < c) {
          c = d;
          choice = k;
        }
      }
      best[l][r] = c;
      how[l][r] = choice;
    }
  mate.assign(n, n);
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n}};
  while (!todo.empty()) {
    const auto [l, r] = todo.back();
    todo.pop_back();
    if (l >= r) continue;
    const std::size_t k = how[l][r];
    if (k == n) {
      todo.push_back({l + 1, r});
      continue;
    }
    mate[l] = k;
    mate[k] = l;
    todo.push_back({l + 1, k});
    todo.push_back({k + 1, r});
  }
}

// Pairs neighbours around the edge one at a time, the one enclosing an
// empty wedge first, then the flattest (for edges with very many faces).
void pair_greedily(const std::vector<EdgeFace>& ring, std::vector<std::size_t>& mate) {
  const std::size_t n = ring.size();
  mate.assign(n, n);
  std::vector<char> alive(n, 1);
  std::size_t left = n;
  while (left >= 2) {
    std::size_t best_i = n, best_j = n;
    std::tuple<int, double, std::size_t> best_key{2, 0.0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      std::size_t j = (i + 1) % n;
      while (!alive[j]) j = (j + 1) % n;
      if (ring[i].dir == ring[j].dir) continue;
      double wedge = ring[j].angle - ring[i].angle;
      if (j <= i) wedge += 2 * M_PI;
      const bool inside = ring[i].dir < 0 && ring[j].dir > 0;
      const std::tuple<int, double, std::size_t> key{inside ? 0 : 1, std::abs(wedge - M_PI), i};
      if (key < best_key) {
        best_key = key;
        best_i = i;
        best_j = j;
      }
    }
    if (best_i == n) break;  // every neighbour pair runs the edge the same way
    mate[best_i] = best_j;
    mate[best_j] = best_i;
    alive[best_i] = alive[best_j] = 0;
    left -= 2;
  }
}

// Pairs the faces of the halfedges `group` (all on the edge lo-hi) into
// sheets, as pair_halfedges documents; writes the pairs into `partner`.
// `region[t]` is the number of faces of triangle t's sheet.
void cut_edge(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris, Index lo, Index hi,
              const std::vector<Index>& group, const std::vector<double>& region, std::vector<Index>& partner) {
  const Vec3 axis = (pos[hi] - pos[lo]).normalized();
  auto offset = [&](Index h) {
    const Vec3 w = pos[tris[h / 3][(h % 3 + 2) % 3]] - pos[lo];
    return Vec3(w - w.dot(axis) * axis);
  };
  // Angles are measured from the first face with a usable offset; a
  // zero-length edge or collinear faces leave all angles 0, ordered by index.
  Vec3 e1 = Vec3::Zero();
  for (Index h : group)
    if (offset(h).norm() > 0) {
      e1 = offset(h).normalized();
      break;
    }
  const Vec3 e2 = axis.cross(e1);
  std::vector<EdgeFace> ring;
  ring.reserve(group.size());
  for (Index h : group) {
    const Vec3 w = offset(h);
    const int dir = tris[h / 3][h % 3] == lo ? 1 : -1;
    ring.push_back({h, dir, std::atan2(w.dot(e2), w.dot(e1)), region[h / 3]});
  }
  std::sort(ring.begin(), ring.end(),
            [](const EdgeFace& a, const EdgeFace& b) { return std::tie(a.angle, a.h) < std::tie(b.angle, b.h); });
  std::vector<std::size_t> mate;
  if (ring.size() <= kExactLimit)
    pair_exactly(ring, mate);
  else
    pair_greedily(ring, mate);
  for (std::size_t i = 0; i < ring.size(); ++i) partner[ring[i].h] = mate[i] < ring.size() ? ring[mate[i]].h : kInvalid;
}

}  // namespace

HalfedgePairing pair_halfedges(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris,
                               bool cut_non_manifold, const std::vector<Index>& vertex_name) {
  const Index nv = Index(pos.size());
  const Index nh = Index(3 * tris.size());
  auto lo_hi = [&](Index h, Index& lo, Index& hi) {
    const Index a = tris[h / 3][h % 3], b = tris[h / 3][(h % 3 + 1) % 3];
    lo = std::min(a, b);
    hi = std::max(a, b);
  };
  std::vector<Index> start(nv + 1, 0);
  for (Index h = 0; h < nh; ++h) {
    Index lo, hi;
    lo_hi(h, lo, hi);
    ++start[lo + 1];
  }
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  // Per bucket entry also its far end, so the scans below compare one array
  // instead of looking each halfedge's triangle up again.
  std::vector<Index> bucket(nh), bucket_hi(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index h = 0; h < nh; ++h) {
      Index lo, hi;
      lo_hi(h, lo, hi);
      bucket_hi[fill[lo]] = hi;
      bucket[fill[lo]++] = h;
    }
  }
  HalfedgePairing out;
  out.partner.assign(nh, kInvalid);
  std::vector<Index> group;
  auto name = [&](Index v) { return std::to_string(v < vertex_name.size() ? vertex_name[v] : v); };
  for (Index v = 0; v < nv; ++v) {
    for (Index k = start[v]; k < start[v + 1]; ++k) {
      const Index h = bucket[k], lo = v, hi = bucket_hi[k];
      group.clear();
      for (Index j = start[v]; j < start[v + 1]; ++j)
        if (bucket_hi[j] == hi) group.push_back(bucket[j]);
      if (group.size() <= 2) {
        for (Index g : group)
          if (g != h) out.partner[h] = g;
        continue;
      }
      if (group.front() != h) continue;  // this edge is listed at its first halfedge
      if (!cut_non_manifold)
        throw TopologyError("non-manifold edge between vertices " + name(lo) + " and " + name(hi) +
                            " (0-based): " + std::to_string(group.size()) + " faces share it");
      ++out.non_manifold_edges;
      out.cut_edges.push_back(group);
    }
  }
  if (out.cut_edges.empty()) return out;
  // The sheets the manifold edges alone hold together, by face count.
  std::vector<Index> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (Index h = 0; h < nh; ++h)
    if (out.partner[h] != kInvalid) unite(parent, h / 3, out.partner[h] / 3);
  std::vector<double> size(tris.size(), 0.0), region(tris.size());
  for (Index t = 0; t < tris.size(); ++t) size[find_root(parent, t)] += 1;
  for (Index t = 0; t < tris.size(); ++t) region[t] = size[find_root(parent, t)];
  for (const std::vector<Index>& g : out.cut_edges) {
    Index lo, hi;
    lo_hi(g.front(), lo, hi);
    cut_edge(pos, tris, lo, hi, g, region, out.partner);
  }
  return out;
}

}  // namespace hquad
