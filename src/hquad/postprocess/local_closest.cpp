#include "hquad/postprocess/local_closest.h"

#include <algorithm>
#include <limits>

#include "hquad/mesh/closest_point.h"

namespace hquad {

LocalClosest::LocalClosest(const TriMesh& m) : m_(m), stamp_(m.num_faces(), 0) {}

const std::vector<Index>& LocalClosest::walk(const SurfacePoint* seeds, std::size_t n, const Vec3& p,
                                             Index& best_face, Vec3& best_bary) {
  ++round_;
  // A face farther than this from p cannot lead to a closer one within reach
  // of every seed (p lies between the seeds).
  double reach = 0;
  for (std::size_t i = 0; i < n; ++i) reach = std::max(reach, (seeds[i].position(m_) - p).norm());
  reach *= 1.5;
  std::vector<Index>& queue = queue_;
  queue.clear();
  for (std::size_t i = 0; i < n; ++i) seed(seeds[i], queue);
  double best = std::numeric_limits<double>::infinity();
  best_face = kInvalid;
  best_bary = Vec3::Zero();
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const Index f = queue[k];
    const Triangle& t = m_.triangle(f);
    const Vec3 bc = closest_point_on_triangle(p, m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
    const double d = (bc[0] * m_.position(t[0]) + bc[1] * m_.position(t[1]) + bc[2] * m_.position(t[2]) - p).norm();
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
  return queue;
}

SurfacePoint LocalClosest::near(const SurfacePoint* seeds, std::size_t n, const Vec3& p) {
  Index face = kInvalid;
  Vec3 bary;
  walk(seeds, n, p, face, bary);
  return SurfacePoint::in_face(face, bary);
}

SurfacePoint LocalClosest::near_on_curve(const SurfacePoint* seeds, std::size_t n, const Vec3& p,
                                         const std::vector<char>& on_curve, bool& found) {
  Index face = kInvalid;
  Vec3 bary;
  const std::vector<Index>& faces = walk(seeds, n, p, face, bary);
  found = false;
  double best = std::numeric_limits<double>::infinity();
  SurfacePoint out;
  for (Index f : faces)
    for (Index i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      if (h >= on_curve.size() || !on_curve[h]) continue;
      const Vec3 a = m_.position(m_.from(h)), b = m_.position(m_.to(h));
      const double t = std::clamp((p - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-300), 0.0, 1.0);
      const double d = (a + t * (b - a) - p).norm();
      if (d < best) {
        best = d;
        found = true;
        out = t == 0.0 ? SurfacePoint::at_vertex(m_.from(h))
              : t == 1.0 ? SurfacePoint::at_vertex(m_.to(h))
                         : SurfacePoint::on_edge(m_, h, t);
      }
    }
  return out;
}

void LocalClosest::visit(Index f, std::vector<Index>& queue) {
  if (stamp_[f] == round_) return;
  stamp_[f] = round_;
  queue.push_back(f);
}

void LocalClosest::seed(const SurfacePoint& s, std::vector<Index>& queue) {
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

SurfacePoint edge_midpoint(LocalClosest& closest, const TriMesh& m, const SurfacePoint& a, const SurfacePoint& b,
                           const std::vector<char>* curve, double curve_snap, bool& on_curve) {
  const Vec3 pa = a.position(m), pb = b.position(m);
  const Vec3 p = 0.5 * (pa + pb);
  const SurfacePoint seeds[2] = {a, b};
  SurfacePoint sp;
  on_curve = false;
  if (curve) sp = closest.near_on_curve(seeds, 2, p, *curve, on_curve);
  const double length = (pb - pa).norm();
  on_curve = on_curve && (sp.position(m) - p).norm() <= curve_snap * length &&
             (sp.position(m) - pa).norm() >= 0.25 * length && (sp.position(m) - pb).norm() >= 0.25 * length;
  if (!on_curve) sp = closest.near(seeds, 2, p);
  return sp;
}

}  // namespace hquad
