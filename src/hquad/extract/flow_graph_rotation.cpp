#include "hquad/extract/flow_graph_internal.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace hquad::flow_graph_internal {

double Angles::at_vertex(Index v, Index face, const Vec3& d) {
  const Fan& fan = fan_of(v);
  for (std::size_t k = 0; k < fan.he.size(); ++k) {
    if (TriMesh::face_of(fan.he[k]) != face) continue;
    const Vec3 e = m_.position(m_.to(fan.he[k])) - m_.position(v);
    const double a = std::atan2(e.cross(d).dot(m_.face_normal(face)), e.dot(d));
    // Strictly inside the face's sector: a line never ties with a dart
    // running along a mesh edge (a boundary or feature chain).
    const double sector = fan.theta[k + 1] - fan.theta[k];
    return fan.theta[k] + std::clamp(a, 1e-6 * sector, (1 - 1e-6) * sector);
  }
  return 0.0;  // the face does not touch v: cannot happen for segments leaving v
}

double Angles::edge_at_vertex(Index v, Index w) {
  const Fan& fan = fan_of(v);
  for (std::size_t k = 0; k < fan.he.size(); ++k)
    if (m_.to(fan.he[k]) == w) return fan.theta[k];
  return fan.theta.back();  // the incoming boundary edge closes an open fan
}

double Angles::at_edge(Index h, Index face, const Vec3& d) const {
  const Vec3 x = (m_.position(m_.to(h)) - m_.position(m_.from(h))).normalized();
  // Strictly inside (0, pi) or (pi, 2 pi): lines cross the edge, they never
  // run along it like a boundary or feature chain dart (angles 0 and pi).
  constexpr double eps = 1e-6;
  double a = std::atan2(x.cross(d).dot(m_.face_normal(face)), x.dot(d));
  if (face == TriMesh::face_of(h)) {
    // Rounding can put a direction along the edge just outside the face's
    // half plane: fold it back to the nearer end (along or against h).
    if (a < 0) a = a > -kPi / 2 ? eps : kPi - eps;
    return std::clamp(a, eps, kPi - eps);
  }
  if (a > 0) a = a < kPi / 2 ? -eps : -kPi + eps;
  return std::clamp(a + 2 * kPi, kPi + eps, 2 * kPi - eps);
}

const Angles::Fan& Angles::fan_of(Index v) {
  auto it = fans_.find(v);
  if (it != fans_.end()) return it->second;
  Fan f;
  double acc = 0;
  m_.for_each_outgoing(v, [&](Index h) {
    f.he.push_back(h);
    f.theta.push_back(acc);
    const Vec3 a = m_.position(m_.to(h)) - m_.position(v);
    const Vec3 b = m_.position(m_.from(TriMesh::prev(h))) - m_.position(v);
    acc += std::atan2(a.cross(b).norm(), a.dot(b));
  });
  f.theta.push_back(acc);
  // Closed fans are scaled to a full turn so angles are comparable across the cut.
  if (!m_.is_boundary_vertex(v) && acc > 0)
    for (double& t : f.theta) t *= 2 * kPi / acc;
  return fans_.emplace(v, std::move(f)).first->second;
}

std::vector<std::vector<Index>> GraphBuilder::darts_at() const {
  std::vector<std::vector<Index>> at(nodes_.size());
  for (Index d = 0; d < darts_.size(); ++d)
    if (darts_[d].alive) at[darts_[d].tail].push_back(d);
  return at;
}

long GraphBuilder::tie_key(Index d) const {
  const long edge = long(d / 2);
  return darts_[d].tail < darts_[darts_[d].twin].tail ? edge : -edge;
}

bool GraphBuilder::rotation_less(Index a, Index b) const {
  if (darts_[a].angle != darts_[b].angle) return darts_[a].angle < darts_[b].angle;
  return tie_key(a) < tie_key(b);
}

}  // namespace hquad::flow_graph_internal
