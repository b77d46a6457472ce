#include "hquad/extract/flow_graph_internal.h"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "hquad/errors.h"

namespace hquad::flow_graph_internal {

void GraphBuilder::trace_faces(ExtractResult& r) {
  std::vector<std::vector<Index>> faces;
  for (int pass = 0; pass < 64; ++pass) {
    // Collapsing small faces can leave dangling or pass-through nodes behind.
    if (pass > 0) cleanup(r.stats);
    auto at = darts_at();
    std::vector<Index> pos(darts_.size(), kInvalid);
    for (auto& list : at) {
      std::sort(list.begin(), list.end(), [&](Index a, Index b) { return rotation_less(a, b); });
      for (Index i = 0; i < list.size(); ++i) pos[list[i]] = i;
    }
    auto next = [&](Index d) {
      const Index t = darts_[d].twin;
      const auto& rot = at[darts_[t].tail];
      return rot[(pos[t] + rot.size() - 1) % rot.size()];
    };
    faces.clear();
    std::vector<std::vector<Index>> small;
    std::vector<Index> slivers;
    std::vector<char> used(darts_.size(), 0);
    for (Index d0 = 0; d0 < darts_.size(); ++d0) {
      if (!darts_[d0].alive || used[d0]) continue;
      std::vector<Index> face;
      Index d = d0;
      bool hole = true;
      while (!used[d]) {
        used[d] = 1;
        face.push_back(d);
        hole = hole && darts_[d].hole;
        d = next(d);
      }
      HQUAD_ASSERT(d == d0, "face walk entered another face");
      if (hole) continue;
      if (face.size() <= 2) small.push_back(std::move(face));
      else if (feat_ && sliver_edge(face) != kInvalid) slivers.push_back(sliver_edge(face));
      else faces.push_back(std::move(face));
    }
    check_twins("face repair");
    // Rings are judged once the small faces are gone: a ring whose two arcs
    // are the two sides of a 2-gon is collapsed to one edge above and stays.
    if (small.empty() && slivers.empty()) {
      if (opt_.drop_thin_rings && drop_thin_rings(r.stats)) continue;
      break;
    }
    // A face that is a chain and one other edge lying along it (a line bent
    // onto the chain by a contraction) has no area: drop that edge, so the
    // face beyond it takes the chain as its side.
    for (Index d : slivers) {
      if (!darts_[d].alive) continue;
      kill_edge(d);
      ++r.stats.removed_digons;
    }
    // 1-gons and 2-gons are collapsed so their neighbours share one edge;
    // a repair touching a dart another repair changed waits for the next pass.
    std::vector<char> touched(darts_.size(), 0);
    for (const auto& face : small) {
      bool clash = false;
      for (Index d : face) clash = clash || touched[d] || touched[darts_[d].twin] || !darts_[d].alive;
      if (clash) continue;
      for (Index d : face) touched[d] = touched[darts_[d].twin] = 1;
      if (face.size() == 1) {
        kill_edge(face[0]);
      } else {
        const Index o1 = darts_[face[0]].twin, o2 = darts_[face[1]].twin;
        if (o1 == face[1]) {
          kill_edge(face[0]);
        } else {
          darts_[o1].twin = o2;
          darts_[o2].twin = o1;
          darts_[o1].hole = darts_[o1].hole || darts_[face[1]].hole;
          darts_[o1].chain = darts_[o2].chain = darts_[o1].chain || darts_[o2].chain;
          darts_[o2].hole = darts_[o2].hole || darts_[face[0]].hole;
          darts_[face[0]].alive = darts_[face[1]].alive = false;
        }
      }
      ++r.stats.removed_digons;
    }
  }
  emit(faces, r);
}

Index GraphBuilder::sliver_edge(const std::vector<Index>& face) const {
  Index odd = kInvalid;
  for (Index d : face) {
    if (darts_[d].chain) continue;
    if (odd != kInvalid) return kInvalid;
    odd = d;
  }
  // A rim edge is never the one dropped, from either side: it is the
  // surface's boundary, and dropping it opens the hole into the face beside
  // it (a chain ending on the rim at both ends of one rim edge, after
  // splice_into_rim, made such a face; the octopus about y lost a seam loop).
  if (odd == kInvalid || darts_[odd].hole || darts_[darts_[odd].twin].hole) return kInvalid;
  const Index tw = darts_[odd].twin;
  if (std::find(face.begin(), face.end(), tw) != face.end()) return kInvalid;  // a bridge
  const Index na = darts_[odd].tail, nb = darts_[tw].tail;
  const Vec3 a = nodes_[na].sp.position(m_), b = nodes_[nb].sp.position(m_);
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double limit = 0.1 * std::min(h_at(na), h_at(nb));
  for (Index d : face) {
    const Vec3 p = nodes_[darts_[d].tail].sp.position(m_);
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * ab - p).norm() > limit) return kInvalid;
  }
  return odd;
}

std::vector<std::vector<Index>> GraphBuilder::split_face(const std::vector<Index>& face, int depth) {
  const std::size_t n = face.size();
  if (depth < 16 && n >= 4) {
    std::map<Index, std::size_t> first;
    for (std::size_t k = 0; k < n; ++k) {
      const Index node = tail_of(face[k]);
      auto it = first.find(node);
      if (it == first.end()) {
        first.emplace(node, k);
        continue;
      }
      const std::size_t i = it->second;  // darts i .. k-1: the inner part, back to the node
      const std::size_t inner = k - i, outer = n - inner;
      if (inner < 2 || outer < 2) continue;
      const std::size_t x = i + inner / 2;         // dart leaving the middle of the inner part
      const std::size_t y = (k + outer / 2) % n;   // dart leaving the middle of the outer part
      if (tail_of(face[x]) == tail_of(face[y])) continue;
      chords_.push_back({tail_of(face[x]), tail_of(face[y])});
      const Index chord = Index(chords_.size() - 1);
      std::vector<Index> f1, f2;
      for (std::size_t j = i; j != x; j = (j + 1) % n) f1.push_back(face[j]);
      f1.push_back(chord_dart(chord, true));  // X -> Y
      for (std::size_t j = y; j != i; j = (j + 1) % n) f1.push_back(face[j]);
      for (std::size_t j = x; j != y; j = (j + 1) % n) f2.push_back(face[j]);
      f2.push_back(chord_dart(chord, false));  // Y -> X
      ++split_faces_;
      std::vector<std::vector<Index>> out;
      for (auto* f : {&f1, &f2})
        for (auto& g : split_face(*f, depth + 1)) out.push_back(std::move(g));
      return out;
    }
  }
  return {face};
}

Index GraphBuilder::twin_of(Index d) const {
  if (d < darts_.size()) return darts_[d].twin;
  const Index rel = d - Index(darts_.size());
  return Index(darts_.size()) + (rel ^ 1u);
}

Index GraphBuilder::tail_of(Index d) const {
  if (d < darts_.size()) return darts_[d].tail;
  const Index c = (d - Index(darts_.size())) / 2;
  return (d - Index(darts_.size())) % 2 == 0 ? chords_[c].first : chords_[c].second;
}

void GraphBuilder::emit(const std::vector<std::vector<Index>>& faces_in, ExtractResult& r) {
  std::vector<std::vector<Index>> faces;
  for (const auto& f : faces_in)
    for (auto& g : split_face(f)) faces.push_back(std::move(g));
  std::vector<Index> out_id(nodes_.size(), kInvalid);
  auto vid = [&](Index n) {
    if (out_id[n] == kInvalid) {
      out_id[n] = Index(r.mesh.positions.size());
      r.mesh.positions.push_back(nodes_[n].sp.position(m_) + m_.origin());
      r.vertex_points.push_back(nodes_[n].sp);
    }
    return out_id[n];
  };
  auto at = darts_at();
  std::vector<Index> poly;
  for (const auto& face : faces) {
    poly.clear();
    for (Index d : face) poly.push_back(tail_of(d));
    // Fan around a point extremum that the face touches once (paper section 6.2).
    std::size_t centre = poly.size();
    int centres = 0;
    for (std::size_t i = 0; i < poly.size(); ++i)
      if (nodes_[poly[i]].fan_center) {
        centre = i;
        ++centres;
      }
    if (centres == 1 && poly.size() > 3) {
      std::rotate(poly.begin(), poly.begin() + long(centre), poly.end());
      // A fan triangle must face the way the surface does at the extremum;
      // where the ring is not star-shaped from it, keep the polygon whole.
      const SurfacePoint& c = nodes_[poly[0]].sp;
      Vec3 n = Vec3::Zero();
      if (c.kind == SurfacePoint::Kind::Vertex)
        m_.for_each_outgoing(c.element, [&](Index h) { n += m_.face_vector_area(TriMesh::face_of(h)); });
      const Vec3 pc = c.position(m_);
      bool star = n.squaredNorm() > 0;
      for (std::size_t i = 1; i + 1 < poly.size() && star; ++i)
        star = (nodes_[poly[i]].sp.position(m_) - pc).cross(nodes_[poly[i + 1]].sp.position(m_) - pc).dot(n) > 0;
      if (star) {
        for (std::size_t i = 1; i + 1 < poly.size(); ++i)
          r.mesh.add_face({vid(poly[0]), vid(poly[i]), vid(poly[i + 1])});
        ++r.stats.fans;
        continue;
      }
    }
    std::vector<Index> ids;
    for (Index n : poly) ids.push_back(vid(n));
    r.mesh.add_face(ids);
  }
  r.straight_vertices.assign(r.mesh.positions.size(), 0);
  for (Index n = 0; n < nodes_.size(); ++n) {
    // A T-junction: a crossing one line passes and one ends at, or a point of a
    // boundary or plateau that a single line reaches. An L corner: a crossing
    // where both lines end.
    // A feature node where no line crosses is a straight point of the chain.
    const NodeKind k = nodes_[n].kind;
    const bool l_corner = k == NodeKind::Crossing && at[n].size() == 2;
    const bool t_junction = (at[n].size() == 3 && (k == NodeKind::Crossing || k == NodeKind::Boundary ||
                                                    k == NodeKind::Flat || k == NodeKind::Feature)) ||
                            (at[n].size() == 2 && k == NodeKind::Feature && !nodes_[n].corner);
    if (out_id[n] != kInvalid && (l_corner || t_junction)) {
      r.straight_vertices[out_id[n]] = 1;
      ++r.stats.t_junctions;
    }
  }
  if (feat_) {
    r.features.vertices.assign(r.mesh.positions.size(), 0);
    for (Index n = 0; n < nodes_.size(); ++n)
      if (out_id[n] != kInvalid && on_feature(nodes_[n].sp)) {
        ++r.stats.feature_nodes;
        r.features.vertices[out_id[n]] = nodes_[n].corner ? 2 : 1;
      }
    for (const Dart& d : darts_) {
      if (!d.alive || !d.chain) continue;
      const Index a = out_id[d.tail], b = out_id[darts_[d.twin].tail];
      if (a != kInvalid && b != kInvalid && a < b) r.features.chain_edges.push_back({a, b});
    }
    tidy_features(r.features);
  }
  r.stats.crossings = crossings_;
  r.stats.split_faces = split_faces_;
  r.stats.line_ends = ends_;
}

}  // namespace hquad::flow_graph_internal
