#include "hquad/mesh/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "hquad/errors.h"
#include "hquad/mesh/union_find.h"

namespace hquad {

namespace {

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

void check_options(const FeatureOptions& o) {
  if (!(std::isfinite(o.angle_deg) && o.angle_deg >= 0.0 && o.angle_deg < 180.0))
    throw OptionError("features: angle_deg must be a finite dihedral threshold in [0, 180) degrees, got " +
                      number(o.angle_deg) + " (use e.g. 40; no edge can exceed 180)");
  if (!(std::isfinite(o.min_chain_length) && o.min_chain_length >= 0.0))
    throw OptionError(
        "features: min_chain_length must be finite and >= 0 (model units, 0 keeps every chain), got " +
        number(o.min_chain_length));
}

// ---- the angle test ----------------------------------------------------------

/// Marks both halfedges of every interior edge whose face normals differ by
/// more than angle_deg; returns the number of such edges.
std::size_t tag_edges(const TriMesh& m, double angle_deg, std::vector<char>& on) {
  const double theta = angle_deg * M_PI / 180.0;
  const double cos_t = std::cos(theta), sin_t = std::sin(theta);
  std::size_t tagged = 0;
  on.assign(m.num_halfedges(), 0);
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    const Index t = m.twin(h);
    if (t == kInvalid || t < h) continue;
    const Vec3 a = m.face_normal(TriMesh::face_of(h)), b = m.face_normal(TriMesh::face_of(t));
    // A zero-area face has no normal (face_normal is zero); it must not invent a crease.
    if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) continue;
    // With phi = angle(a, b) = atan2(s, c) and theta both in [0, pi]:
    // phi > theta <=> sin(phi - theta) > 0, except phi = pi, theta = 0 where the sine is 0.
    // This avoids acos, whose resolution is poor near 0 and 180 degrees.
    const double s = a.cross(b).norm(), c = a.dot(b);
    const bool feature = s * cos_t - c * sin_t > 0.0 || (s == 0.0 && c < 0.0);
    if (!feature) continue;
    on[h] = on[t] = 1;
    ++tagged;
  }
  return tagged;
}

/// Feature degree per vertex: marked interior edges plus boundary edges.
std::vector<Index> feature_degree(const TriMesh& m, const std::vector<char>& on) {
  std::vector<Index> degree(m.num_vertices(), 0);
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    const Index t = m.twin(h);
    // A boundary edge has one halfedge; an interior one is counted at its smaller halfedge.
    if (t == kInvalid || (on[h] && h < t)) {
      ++degree[m.from(h)];
      ++degree[m.to(h)];
    }
  }
  return degree;
}

// ---- chain tracing -------------------------------------------------------------

// Values in the per-halfedge marks while tracing. The visited bit lives in
// the output array itself: a second halfedge-sized array would cost more
// (page faults on a 2M-face mesh) than the whole trace.
constexpr char kMarked = 1, kVisited = 2;

/// Chains as traced, with the canonical halfedge of each of their edges.
struct TracedChains {
  std::vector<FeatureChain> chains;
  std::vector<Index> edges;             ///< chain by chain
  std::vector<Index> first_edge = {0};  ///< chain i: edges[first_edge[i] .. first_edge[i + 1])
  /// Vertices that end chains (degree != 2 and a marked edge), ascending.
  std::vector<Index> ends;
};

class ChainTracer {
 public:
  /// `on` holds kMarked at both halfedges of each feature edge; it is the same
  /// again when trace() returns.
  ChainTracer(const TriMesh& m, std::vector<char>& on, const std::vector<Index>& degree)
      : m_(m), on_(on), degree_(degree) {}

  /// Open chains from every corner and dart in vertex order, then the loops
  /// (each starting at its smallest vertex, since vertices are scanned in order).
  TracedChains trace() {
    TracedChains t;
    for (int pass = 0; pass < 2; ++pass) {
      const bool loops = pass == 1;
      for (Index v = 0; v < m_.num_vertices(); ++v) {
        // Most vertices have no marked edge: skip them without walking their fan.
        if ((degree_[v] == 2) != loops || degree_[v] <= (m_.is_boundary_vertex(v) ? 2u : 0u)) continue;
        if (!loops) t.ends.push_back(v);
        m_.for_each_outgoing(v, [&](Index h) {
          if (on_[h] == kMarked) walk(h, t);
        });
      }
    }
    for (Index h : t.edges) on_[h] = on_[m_.twin(h)] = kMarked;
    return t;
  }

 private:
  /// Follows marked edges from(h0) -> ... until a vertex of degree != 2 or back to the start.
  void walk(Index h0, TracedChains& t) {
    FeatureChain c;
    const Index start = m_.from(h0);
    c.vertices.push_back(start);
    for (Index h = h0;;) {
      HQUAD_ASSERT(on_[h] == kMarked, "feature chain walk revisits an edge");
      on_[h] = on_[m_.twin(h)] = kMarked | kVisited;
      t.edges.push_back(m_.canonical(h));
      const Index w = m_.to(h);
      c.length += (m_.position(w) - m_.position(m_.from(h))).norm();
      const bool stop = degree_[w] != 2;
      if (w == start && !stop) {
        c.closed = true;  // a loop through degree-2 vertices only; the start is not repeated
        break;
      }
      // A chain leaving a corner and returning to it repeats that corner at both ends.
      c.vertices.push_back(w);
      if (stop) break;
      h = other_marked(w, m_.twin(h));
    }
    t.chains.push_back(std::move(c));
    t.first_edge.push_back(Index(t.edges.size()));
  }

  /// The marked outgoing halfedge of degree-2 vertex w other than `arrived`.
  /// Degree 2 means two marked interior edges: a boundary vertex has two
  /// boundary edges, so it reaches degree 3 with its first marked edge.
  Index other_marked(Index w, Index arrived) const {
    Index next = kInvalid;
    m_.for_each_outgoing(w, [&](Index g) {
      if (on_[g] && g != arrived) next = g;
    });
    HQUAD_ASSERT(next != kInvalid, "degree-2 feature vertex without a second feature edge");
    return next;
  }

  const TriMesh& m_;
  std::vector<char>& on_;
  const std::vector<Index>& degree_;
};

// ---- dropping short chains -------------------------------------------------------

/// Decides which chains are noise on a graph whose nodes are the chain ends
/// and whose arcs are the chains. It works in rounds, so the result does not
/// depend on the order of the chains: each round drops every chain that is
/// noise at that point, which lowers the degree at its ends; then a
/// non-boundary end left with two chain ends joins them into one chain
/// (union-find, lengths add up), and one left with a single chain end makes
/// that chain a dart chain, which may be short in turn. Only joined chains
/// and new dart chains are looked at again, so all rounds together cost
/// O(chains * (log + alpha)) in memory proportional to the chains, instead
/// of retracing the mesh per round.
class ChainPruner {
 public:
  ChainPruner(const TriMesh& m, const TracedChains& t, const std::vector<Index>& degree, double min_length)
      : min_length_(min_length), nodes_(t.ends) {
    const std::vector<FeatureChain>& chains = t.chains;
    const Index n = Index(chains.size());
    const Index nn = Index(nodes_.size());
    degree_.resize(nn);
    boundary_.resize(nn);
    for (Index k = 0; k < nn; ++k) {
      degree_[k] = degree[nodes_[k]];
      boundary_[k] = m.is_boundary_vertex(nodes_[k]);
    }

    parent_.resize(n);
    length_.resize(n);
    ends_.resize(n);
    closed_.resize(n);
    alive_.assign(n, 1);
    looked_.assign(n, kInvalid);
    touched_.assign(nn, kInvalid);
    first_end_.assign(nn + 1, 0);
    for (Index i = 0; i < n; ++i) {
      const FeatureChain& c = chains[i];
      parent_[i] = i;
      length_[i] = c.length;
      closed_[i] = c.closed;
      if (c.closed) continue;
      ends_[i] = {node(c.vertices.front()), node(c.vertices.back())};
      ++first_end_[ends_[i][0] + 1];
      ++first_end_[ends_[i][1] + 1];
    }
    // Chain ends bucketed by node (CSR); a chain with both ends at one node is there twice.
    for (Index k = 0; k < nn; ++k) first_end_[k + 1] += first_end_[k];
    end_chain_.resize(first_end_[nn]);
    std::vector<Index> fill(first_end_.begin(), first_end_.end() - 1);
    for (Index i = 0; i < n; ++i)
      if (!closed_[i])
        for (Index k : ends_[i]) end_chain_[fill[k]++] = i;
  }

  /// Runs to the fixed point; afterwards kept(i) tells whether initial chain i survives.
  void run() {
    std::vector<Index> candidates(parent_.size()), noise, touched;
    for (Index i = 0; i < candidates.size(); ++i) candidates[i] = i;
    for (Index round = 0; !candidates.empty(); ++round) {
      // Decide the whole round before dropping anything. Joins may have made
      // several candidates one chain: look at each chain once.
      noise.clear();
      for (Index c : candidates) {
        const Index r = find(c);
        if (looked_[r] == round) continue;
        looked_[r] = round;
        if (alive_[r] && is_noise(r)) noise.push_back(r);
      }
      touched.clear();
      for (Index r : noise) drop(r, round, touched);
      candidates.clear();
      for (Index k : touched) settle(k, candidates);
    }
  }

  bool kept(Index chain) { return alive_[find(chain)] != 0; }

 private:
  Index node(Index v) const {
    return Index(std::lower_bound(nodes_.begin(), nodes_.end(), v) - nodes_.begin());
  }

  Index find(Index i) { return find_root(parent_, i); }

  bool is_dart(Index k) const { return degree_[k] == 1; }

  bool is_noise(Index r) const {
    return length_[r] < min_length_ && (closed_[r] || is_dart(ends_[r][0]) || is_dart(ends_[r][1]));
  }

  /// Drops chain r; its end nodes go to `touched` once per round, since a node
  /// settled twice would take the chain it just joined for one with both ends there.
  void drop(Index r, Index round, std::vector<Index>& touched) {
    alive_[r] = 0;
    if (closed_[r]) return;
    for (Index k : ends_[r]) {
      --degree_[k];  // twice for a chain with both ends at k: it takes two edges there
      if (touched_[k] != round) touched.push_back(k);
      touched_[k] = round;
    }
  }

  /// Re-examines node k after its degree went down.
  void settle(Index k, std::vector<Index>& candidates) {
    // A boundary vertex keeps its two boundary edges: it stays a corner while
    // a chain meets it and never joins two chains.
    if (boundary_[k] || degree_[k] > 2) return;
    std::array<Index, 2> r{kInvalid, kInvalid};
    Index n = 0;
    for (Index e = first_end_[k]; e < first_end_[k + 1]; ++e) {
      const Index c = find(end_chain_[e]);
      if (!alive_[c]) continue;
      HQUAD_ASSERT(n < 2, "feature vertex has more chain ends than its degree");
      r[n++] = c;  // a chain with both ends at k appears twice
    }
    HQUAD_ASSERT(n == degree_[k], "feature vertex degree does not match its chain ends");
    if (n == 1) candidates.push_back(r[0]);  // now a dart chain
    if (n == 2) candidates.push_back(join(r[0], r[1], k));
  }

  /// Makes one chain of the two that end at node k (or closes a chain with
  /// both ends at k) and returns it.
  Index join(Index a, Index b, Index k) {
    if (a == b) {
      closed_[a] = 1;
      return a;
    }
    const Index ea = ends_[a][0] == k ? ends_[a][1] : ends_[a][0];
    const Index eb = ends_[b][0] == k ? ends_[b][1] : ends_[b][0];
    parent_[b] = a;
    length_[a] += length_[b];
    ends_[a] = {ea, eb};
    return a;
  }

  const double min_length_;
  std::vector<Index> nodes_;    ///< the vertices that end a chain, sorted
  std::vector<Index> degree_;   ///< per node, kept feature edges plus boundary edges
  std::vector<char> boundary_;  ///< per node
  std::vector<Index> parent_;   ///< per chain, union-find of joined chains
  std::vector<double> length_;
  std::vector<std::array<Index, 2>> ends_;  ///< end nodes of open chains
  std::vector<char> closed_, alive_;
  std::vector<Index> looked_;                 ///< per chain, the last round it was examined
  std::vector<Index> touched_;                ///< per node, the last round a dropped chain ended there
  std::vector<Index> first_end_, end_chain_;  ///< chains ending at node k: end_chain_[first_end_[k] ..]
};

/// Unmarks the edges of chains the pruner dropped; returns how many edges that is.
std::size_t drop_short_chains(const TriMesh& m, const TracedChains& t, const std::vector<Index>& degree,
                              double min_length, std::vector<char>& on) {
  ChainPruner pruner(m, t, degree, min_length);
  pruner.run();
  std::size_t dropped = 0;
  for (Index i = 0; i < t.chains.size(); ++i) {
    if (pruner.kept(i)) continue;
    for (Index e = t.first_edge[i]; e < t.first_edge[i + 1]; ++e) on[t.edges[e]] = on[m.twin(t.edges[e])] = 0;
    dropped += t.first_edge[i + 1] - t.first_edge[i];
  }
  return dropped;
}

// ---- output ----------------------------------------------------------------------

std::vector<Index> chain_corners(const TracedChains& t, const std::vector<Index>& degree) {
  // Every vertex with a chain and degree >= 3 ends a chain, so the chain ends
  // are the only candidates; a boundary vertex without a chain is not one.
  std::vector<Index> corners;
  for (Index v : t.ends)
    if (degree[v] >= 3) corners.push_back(v);
  return corners;
}

std::vector<Index> vertex_chains(Index num_vertices, const std::vector<FeatureChain>& chains) {
  std::vector<Index> vc(num_vertices, kInvalid);
  for (Index i = 0; i < chains.size(); ++i)
    for (Index v : chains[i].vertices)
      if (vc[v] == kInvalid) vc[v] = i;  // at a corner, the first chain in output order
  return vc;
}

}  // namespace

FeatureSkeleton detect_features(const TriMesh& mesh, const FeatureOptions& options) {
  check_options(options);
  FeatureSkeleton s;
  s.tagged_edges = tag_edges(mesh, options.angle_deg, s.feature_halfedge);

  std::vector<Index> degree = feature_degree(mesh, s.feature_halfedge);
  TracedChains traced = ChainTracer(mesh, s.feature_halfedge, degree).trace();
  // With a zero threshold no chain is shorter.
  if (options.min_chain_length > 0.0) {
    s.dropped_edges = drop_short_chains(mesh, traced, degree, options.min_chain_length, s.feature_halfedge);
    if (s.dropped_edges > 0) {
      // Retracing the kept edges splits and joins chains exactly where the
      // kept degrees say, and orders them as if the dropped edges never were.
      degree = feature_degree(mesh, s.feature_halfedge);
      traced = ChainTracer(mesh, s.feature_halfedge, degree).trace();
    }
  }
  s.corners = chain_corners(traced, degree);
  s.chains = std::move(traced.chains);
  s.vertex_chain = vertex_chains(mesh.num_vertices(), s.chains);
  return s;
}

}  // namespace hquad
