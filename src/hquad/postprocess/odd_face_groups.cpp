#include "hquad/postprocess/conforming_internal.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

namespace hquad::conforming_internal {

namespace {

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

}  // namespace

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

Cost cost_or_worst(const Split& s) {
  if (s.possible) return s.cost;
  Cost worst;
  worst.degenerate = std::size_t(1) << 40;
  return worst;
}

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

}  // namespace hquad::conforming_internal
