#include "hquad/extract/flow_graph_internal.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hquad/errors.h"
#include "hquad/mesh/union_find.h"

namespace hquad::flow_graph_internal {

void GraphBuilder::drop_detached_parts(ExtractStats& st) {
  std::vector<Index> parent(nodes_.size());
  for (Index n = 0; n < nodes_.size(); ++n) parent[n] = n;
  auto find = [&](Index x) { return find_root(parent, x); };
  for (const Dart& d : darts_)
    if (d.alive) parent[find(d.tail)] = find(darts_[d.twin].tail);
  std::vector<std::size_t> size(nodes_.size(), 0);
  std::vector<char> boundary(nodes_.size(), 0);
  std::vector<Index> comp(nodes_.size(), kInvalid);
  for (const Dart& d : darts_) {
    if (!d.alive) continue;
    const Index r = find(d.tail);
    ++size[r];
    if (nodes_[d.tail].kind == NodeKind::Boundary) boundary[r] = 1;
  }
  std::map<Index, Index> largest;  // input component -> root of its largest piece
  for (const Dart& d : darts_) {
    if (!d.alive) continue;
    const Index r = find(d.tail);
    const Index c = hquad::component_of(m_, nodes_[d.tail].sp);
    comp[r] = c;
    auto it = largest.find(c);
    if (it == largest.end() || size[r] > size[it->second] || (size[r] == size[it->second] && r < it->second))
      largest[c] = r;
  }
  for (Index d = 0; d < darts_.size(); ++d) {
    if (!darts_[d].alive) continue;
    const Index r = find(darts_[d].tail);
    if (boundary[r] || largest[comp[r]] == r) continue;
    darts_[d].alive = false;
    ++st.removed_dangling;
  }
}

void GraphBuilder::check_twins(const char* where) const {
  for (Index d = 0; d < darts_.size(); ++d) {
    if (!darts_[d].alive) continue;
    const Index t = darts_[d].twin;
    HQUAD_ASSERT(t < darts_.size() && darts_[t].alive && darts_[t].twin == d && t != d,
                 std::string("graph darts lost their twins after ") + where);
  }
}

void GraphBuilder::kill_edge(Index d) {
  darts_[d].alive = false;
  darts_[darts_[d].twin].alive = false;
}

void GraphBuilder::cleanup(ExtractStats& st) {
  bool changed = true;
  while (changed) {
    changed = false;
    auto at = darts_at();
    for (Index n = 0; n < nodes_.size(); ++n) {
      if (!nodes_[n].alive) continue;
      // Earlier steps of this sweep may have killed darts listed here.
      at[n].erase(std::remove_if(at[n].begin(), at[n].end(), [&](Index d) { return !darts_[d].alive; }),
                  at[n].end());
      const std::size_t deg = at[n].size();
      // Boundary, plateau and extremum nodes stay (an extremum with one line is
      // the centre of its fan); a saddle left with one line is a spike: remove it.
      const bool pinned = nodes_[n].kind != NodeKind::Crossing &&
                          !(nodes_[n].kind == NodeKind::Critical && !nodes_[n].fan_center);
      // A feature node left at the loose end of a chain (towards a dart) is
      // a spike like any other; corners stay.
      const bool loose_feature = nodes_[n].kind == NodeKind::Feature && !nodes_[n].corner;
      if (deg == 0) {
        nodes_[n].alive = false;
        continue;
      }
      if (deg == 1 && (!pinned || loose_feature)) {
        kill_edge(at[n][0]);
        nodes_[n].alive = false;
        ++st.removed_dangling;
        changed = true;
        continue;
      }
      if (deg == 2 && !pinned) {
        // A crossing on which only one line remains: not a corner, merge its two edges.
        const Index x = at[n][0], y = at[n][1];
        const double ax = darts_[x].angle, ay = darts_[y].angle;
        if (std::abs(std::abs(ax - ay) - 2.0) > 1e-9) continue;  // an L corner of two line ends: keep
        const Index ox = darts_[x].twin, oy = darts_[y].twin;
        if (ox == y) continue;
        darts_[ox].twin = oy;
        darts_[oy].twin = ox;
        darts_[x].alive = darts_[y].alive = false;
        nodes_[n].alive = false;
        ++st.merged_degree2;
        changed = true;
      }
    }
  }
}

bool GraphBuilder::drop_thin_rings(ExtractStats& st) {
  // The end nodes of each ring's edges. A collapsed 2-gon may leave a ring
  // dart twinned with another line's: an edge that still runs along the ring.
  std::map<Index, std::vector<std::pair<Index, Index>>> edges_on;
  for (Index d = 0; d < darts_.size(); ++d) {
    const Dart& x = darts_[d];
    if (!x.alive || x.ring == kInvalid) continue;
    if (darts_[x.twin].ring == x.ring && x.twin < d) continue;  // listed at its twin
    const Index a = x.tail, b = darts_[x.twin].tail;
    edges_on[x.ring].push_back({std::min(a, b), std::max(a, b)});
  }
  bool dropped = false;
  for (const auto& [ring, edges] : edges_on) {
    // Three edges or more bound proper polygons on both sides, and so does
    // one edge (what a 2-gon between the two arcs, nothing inside, was
    // collapsed to) or two that 2-gon collapses with other lines have bent
    // away to other nodes.
    if (edges.size() != 2 || edges[0] != edges[1] || edges[0].first == edges[0].second) continue;
    for (Index d = 0; d < darts_.size(); ++d)
      if (darts_[d].alive && darts_[d].ring == ring) kill_edge(d);
    ++st.removed_rings;
    dropped = true;
  }
  return dropped;
}

}  // namespace hquad::flow_graph_internal
