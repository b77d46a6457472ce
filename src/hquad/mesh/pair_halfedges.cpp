#include "hquad/mesh/pair_halfedges.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "hquad/errors.h"

namespace hquad {

namespace {

struct EdgeFace {
  Index h;       // the face's halfedge on the edge
  int dir;       // +1 where it runs lo -> hi, -1 where it runs hi -> lo
  double angle;  // of the face's third corner around the edge, in (-pi, pi]
};

// Pairs the faces of the halfedges `group` (all on the edge lo-hi) into
// sheets, as pair_halfedges documents; writes the pairs into `partner`.
void cut_edge(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris, Index lo, Index hi,
              const std::vector<Index>& group, std::vector<Index>& partner) {
  const Vec3 axis = (pos[hi] - pos[lo]).normalized();
  std::vector<EdgeFace> ring;
  ring.reserve(group.size());
  auto offset = [&](Index h) {
    const Vec3 w = pos[tris[h / 3][(h % 3 + 2) % 3]] - pos[lo];
    return Vec3(w - w.dot(axis) * axis);
  };
  // The angles are measured from the first face with a usable offset; a
  // zero-length edge or collinear faces leave all angles 0, ordered by index.
  Vec3 e1 = Vec3::Zero();
  for (Index h : group)
    if (offset(h).norm() > 0) {
      e1 = offset(h).normalized();
      break;
    }
  const Vec3 e2 = axis.cross(e1);
  for (Index h : group) {
    const Vec3 w = offset(h);
    const int dir = tris[h / 3][h % 3] == lo ? 1 : -1;
    ring.push_back({h, dir, std::atan2(w.dot(e2), w.dot(e1))});
  }
  std::sort(ring.begin(), ring.end(),
            [](const EdgeFace& a, const EdgeFace& b) { return std::tie(a.angle, a.h) < std::tie(b.angle, b.h); });
  const std::size_t n = ring.size();
  std::vector<char> alive(n, 1);
  std::size_t left = n;
  while (left >= 2) {
    // Candidate: ring[i] and the next live face counter-clockwise, ring[j].
    // A face running hi -> lo has its normal clockwise of itself, one running
    // lo -> hi counter-clockwise: ring[i] with dir -1 and ring[j] with dir +1
    // face away from the wedge between them, which is then inside one solid.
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
    partner[ring[best_i].h] = ring[best_j].h;
    partner[ring[best_j].h] = ring[best_i].h;
    alive[best_i] = alive[best_j] = 0;
    left -= 2;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) partner[ring[i].h] = kInvalid;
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
  std::vector<Index> bucket(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index h = 0; h < nh; ++h) {
      Index lo, hi;
      lo_hi(h, lo, hi);
      bucket[fill[lo]++] = h;
    }
  }
  HalfedgePairing out;
  out.partner.assign(nh, kInvalid);
  std::vector<Index> group;
  auto name = [&](Index v) { return std::to_string(v < vertex_name.size() ? vertex_name[v] : v); };
  for (Index v = 0; v < nv; ++v) {
    for (Index k = start[v]; k < start[v + 1]; ++k) {
      const Index h = bucket[k];
      Index lo, hi;
      lo_hi(h, lo, hi);
      group.clear();
      for (Index j = start[v]; j < start[v + 1]; ++j) {
        Index lo2, hi2;
        lo_hi(bucket[j], lo2, hi2);
        if (hi2 == hi) group.push_back(bucket[j]);
      }
      if (group.size() <= 2) {
        for (Index g : group)
          if (g != h) out.partner[h] = g;
        continue;
      }
      if (group.front() != h) continue;  // this edge was cut at its first halfedge
      if (!cut_non_manifold)
        throw TopologyError("non-manifold edge between vertices " + name(lo) + " and " + name(hi) +
                            " (0-based): " + std::to_string(group.size()) + " faces share it");
      cut_edge(pos, tris, lo, hi, group, out.partner);
      ++out.non_manifold_edges;
      out.cut_edges.push_back(group);
    }
  }
  return out;
}

}  // namespace hquad
