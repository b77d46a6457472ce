#include "hquad/minimal_part_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <tuple>

#include "hquad/errors.h"

namespace hquad {

namespace {

using Quadric = Eigen::Matrix4d;

struct Candidate {
  double cost;
  Index from, to;                  // local vertex ids: `from` collapses onto `to`
  std::uint32_t stamp_from, stamp_to;  // their stamps when it was queued
  // The smallest cost first, then the smallest ids: one order on every machine.
  bool operator>(const Candidate& o) const {
    return std::tie(cost, from, to) > std::tie(o.cost, o.from, o.to);
  }
};

class Collapser {
 public:
  Collapser(std::vector<Vec3> positions, std::vector<Triangle> faces)
      : p_(std::move(positions)), faces_(std::move(faces)), alive_(faces_.size(), 1), vf_(p_.size()),
        q_(p_.size(), Quadric::Zero()), stamp_(p_.size(), 0) {
    for (std::size_t f = 0; f < faces_.size(); ++f)
      for (Index v : faces_[f]) vf_[v].push_back(Index(f));
    // The input's normal at each vertex (area weighted), which every face
    // on it must keep facing: what "outwards" means on a part thinner than
    // the faces (a pebble's rim).
    normal_.assign(p_.size(), Vec3::Zero());
    for (const Triangle& t : faces_)
      for (Index v : t) normal_[v] += normal2(t);
    for (Vec3& n : normal_)
      if (n.norm() > 0) n.normalize();
    live_faces_ = faces_.size();
    vertices_ = 0;
    for (const auto& l : vf_) vertices_ += l.empty() ? 0 : 1;
    // Plane quadrics weighted by area; along the boundary a plane through the
    // edge across the face holds the rim in place (weighted as a face of the
    // edge's length squared, ten times over: a rim moves only where it is
    // straight).
    for (const Triangle& t : faces_) {
      const Vec3 n2 = (p_[t[1]] - p_[t[0]]).cross(p_[t[2]] - p_[t[0]]);
      const double len = n2.norm();
      if (!(len > 0)) continue;
      const Vec3 n = n2 / len;
      const Quadric k = plane(n, p_[t[0]], 0.5 * len);
      for (Index v : t) q_[v] += k;
    }
    for (std::size_t f = 0; f < faces_.size(); ++f)
      for (int i = 0; i < 3; ++i) {
        const Index a = faces_[f][i], b = faces_[f][(i + 1) % 3];
        if (edge_faces(a, b) != 1) continue;
        const Triangle& t = faces_[f];
        const Vec3 n2 = (p_[t[1]] - p_[t[0]]).cross(p_[t[2]] - p_[t[0]]);
        const Vec3 e = p_[b] - p_[a];
        const Vec3 across = e.cross(n2);
        if (!(across.norm() > 0)) continue;
        const Quadric k = plane(across.normalized(), p_[a], 10.0 * e.squaredNorm());
        q_[a] += k;
        q_[b] += k;
      }
  }

  // `relaxed`: a face need only face the mean of its corners' input
  // normals, and a closed part must keep a quarter of its input volume.
  void run(Index target, double min_cos, bool relaxed = false) {
    min_cos_ = min_cos;
    relaxed_ = relaxed;
    if (relaxed && !volume_known_) {
      // The volume the strict collapses left (a thin part's is already far
      // below the input's), kept from here on.
      volume_known_ = true;
      closed_ = true;
      for (std::size_t f = 0; f < faces_.size() && closed_; ++f)
        for (int i = 0; i < 3; ++i)
          if (alive_[f] && edge_faces(faces_[f][i], faces_[f][(i + 1) % 3]) != 2) closed_ = false;
      volume0_ = volume_ = live_volume();
    }
    for (Index v = 0; v < p_.size(); ++v) queue_edges_of(v);
    while (vertices_ > target && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (c.stamp_from != stamp_[c.from] || c.stamp_to != stamp_[c.to]) continue;
      if (!allowed(c.from, c.to)) continue;
      collapse(c.from, c.to);
    }
  }

  Index vertices() const { return vertices_; }

  std::vector<Triangle> faces() const {
    std::vector<Triangle> out;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (alive_[f]) out.push_back(faces_[f]);
    return out;
  }

 private:
  static Quadric plane(const Vec3& n, const Vec3& on, double weight) {
    Eigen::Vector4d k(n.x(), n.y(), n.z(), -n.dot(on));
    return weight * k * k.transpose();
  }

  Vec3 normal2(const Triangle& t) const { return (p_[t[1]] - p_[t[0]]).cross(p_[t[2]] - p_[t[0]]); }

  // Live faces holding the edge a-b (either direction).
  int edge_faces(Index a, Index b) const {
    int n = 0;
    for (Index f : vf_[a])
      if (alive_[f] && std::find(faces_[f].begin(), faces_[f].end(), b) != faces_[f].end()) ++n;
    return n;
  }

  std::vector<Index> neighbours(Index v) const {
    std::vector<Index> out;
    for (Index f : vf_[v])
      if (alive_[f])
        for (Index w : faces_[f])
          if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  bool on_boundary(Index v) const {
    for (Index w : neighbours(v))
      if (edge_faces(v, w) == 1) return true;
    return false;
  }

  double cost(Index a, Index b) const {
    const Eigen::Vector4d x(p_[b].x(), p_[b].y(), p_[b].z(), 1.0);
    return std::max(0.0, double(x.transpose() * (q_[a] + q_[b]) * x));
  }

  void queue_edges_of(Index v) {
    for (Index w : neighbours(v)) {
      heap_.push({cost(v, w), v, w, stamp_[v], stamp_[w]});
      heap_.push({cost(w, v), w, v, stamp_[w], stamp_[v]});
    }
  }

  // Collapsing a onto b keeps a manifold of the same topology and boundary,
  // every face turned by less than the bound, of some area, and no two faces
  // on one vertex triple (the tetrahedron stays).
  bool allowed(Index a, Index b) const {
    const int shared = edge_faces(a, b);
    if (shared == 0) return false;
    const bool boundary_edge = shared == 1;
    // A rim vertex moves only along its rim (an interior one may join it).
    if (on_boundary(a) && !boundary_edge) return false;
    // Link condition: the common neighbours are the shared faces' far corners.
    std::vector<Index> na = neighbours(a), nb = neighbours(b), common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != std::size_t(shared)) return false;
    if (live_faces_ <= std::size_t(shared)) return false;
    double delta = 0;  // the closed part's volume change (relaxed only)
    for (Index f : vf_[a]) {
      if (!alive_[f]) continue;
      Triangle t = faces_[f];
      if (std::find(t.begin(), t.end(), b) != t.end()) {
        delta -= tet_volume(t);
        continue;
      }
      const Vec3 before = normal2(t);
      for (Index& v : t)
        if (v == a) v = b;
      const Vec3 after = normal2(t);
      const double la = after.norm(), lb = before.norm();
      if (!(la > 1e-12 * lb) || !(la > 0)) return false;
      if (after.dot(before) < min_cos_ * la * lb) return false;
      if (relaxed_) {
        if (!(after.dot(normal_[t[0]] + normal_[t[1]] + normal_[t[2]]) > 0)) return false;
        delta += tet_volume(t) - tet_volume(faces_[f]);
      } else {
        for (Index v : t)
          if (!(after.dot(normal_[v]) > 0)) return false;
      }
      Triangle key = t;
      std::sort(key.begin(), key.end());
      for (Index g : vf_[b]) {
        if (!alive_[g] || g == f) continue;
        Triangle other = faces_[g];
        std::sort(other.begin(), other.end());
        if (other == key) return false;
      }
    }
    if (relaxed_ && closed_ && volume0_ > 0 && !(volume_ + delta > 0.25 * volume0_)) return false;
    return true;
  }

  double tet_volume(const Triangle& t) const { return p_[t[0]].dot(p_[t[1]].cross(p_[t[2]])) / 6.0; }

  double live_volume() const {
    double v = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (alive_[f]) v += tet_volume(faces_[f]);
    return v;
  }

  void collapse(Index a, Index b) {
    if (relaxed_) {
      // The faces on a-b go, the others on a move to b.
      for (Index f : vf_[a]) {
        if (!alive_[f]) continue;
        Triangle t = faces_[f];
        volume_ -= tet_volume(t);
        if (std::find(t.begin(), t.end(), b) != t.end()) continue;
        for (Index& v : t)
          if (v == a) v = b;
        volume_ += tet_volume(t);
      }
    }
    for (Index f : vf_[a]) {
      if (!alive_[f]) continue;
      Triangle& t = faces_[f];
      if (std::find(t.begin(), t.end(), b) != t.end()) {
        alive_[f] = 0;
        --live_faces_;
        continue;
      }
      for (Index& v : t)
        if (v == a) v = b;
      vf_[b].push_back(f);
    }
    vf_[a].clear();  // dead faces stay listed at the others: every walk skips them
    q_[b] += q_[a];
    --vertices_;
    ++stamp_[a];
    const std::vector<Index> ring = neighbours(b);
    ++stamp_[b];
    for (Index w : ring) ++stamp_[w];
    queue_edges_of(b);
    for (Index w : ring) queue_edges_of(w);
  }

  std::vector<Vec3> p_;
  std::vector<Triangle> faces_;
  std::vector<char> alive_;
  std::vector<std::vector<Index>> vf_;
  std::vector<Quadric> q_;
  std::vector<Vec3> normal_;
  std::vector<std::uint32_t> stamp_;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap_;
  Index vertices_ = 0;
  std::size_t live_faces_ = 0;
  double min_cos_ = 0.5;
  bool relaxed_ = false, closed_ = false, volume_known_ = false;
  double volume0_ = 0, volume_ = 0;  // at the first relaxed run, now

};

}  // namespace

std::vector<Triangle> minimal_part_mesh(const TriMesh& m, Index component, const MinimalPartOptions& options) {
  if (component >= m.num_components()) throw InternalError("minimal_part_mesh: component out of range");
  if (!(options.max_normal_turn_deg > 0 && options.max_normal_turn_deg < 180))
    throw InternalError("minimal_part_mesh: the normal turn bound must lie in (0, 180) degrees");
  // The component's faces with local vertex ids (in order of first use).
  std::vector<Index> global;
  std::vector<Triangle> faces;
  std::vector<Index> local_of;  // sparse: only the component's vertices are set
  for (Index f = 0; f < m.num_faces(); ++f) {
    if (m.face_component(f) != component) continue;
    if (local_of.empty()) local_of.assign(m.num_vertices(), kInvalid);
    Triangle t = m.triangle(f);
    for (Index& v : t) {
      if (local_of[v] == kInvalid) {
        local_of[v] = Index(global.size());
        global.push_back(v);
      }
      v = local_of[v];
    }
    faces.push_back(t);
  }
  std::vector<Vec3> positions;
  positions.reserve(global.size());
  for (Index v : global) positions.push_back(m.position(v));
  Collapser c(std::move(positions), std::move(faces));
  const double pi = std::acos(-1.0);
  const Index target = std::max<Index>(4, options.target_vertices);
  c.run(target, std::cos(options.max_normal_turn_deg * pi / 180.0));
  if (options.relax_turn)
    for (double deg : {90.0, 120.0, 150.0})
      if (c.vertices() > target && deg > options.max_normal_turn_deg) c.run(target, std::cos(deg * pi / 180.0), true);
  std::vector<Triangle> out = c.faces();
  for (Triangle& t : out)
    for (Index& v : t) v = global[v];
  return out;
}

namespace {

// Angle at corner b of the polygon path a-b-c, in degrees.
double corner_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = a - b, w = c - b;
  const double nu = u.norm(), nw = w.norm();
  if (!(nu > 0) || !(nw > 0)) return 0;
  return std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0)) * 180.0 / std::acos(-1.0);
}

struct QuadCandidate {
  double deviation, fold;  // degrees: the largest corner's from 90, the normals' angle
  Index a, b;              // the edge, a < b
  std::size_t t1, t2;      // t1 runs a -> b
  bool operator<(const QuadCandidate& o) const {
    return std::tie(deviation, fold, a, b) < std::tie(o.deviation, o.fold, o.a, o.b);
  }
};

}  // namespace

std::vector<std::vector<Index>> pair_triangles_into_quads(const TriMesh& m, const std::vector<Triangle>& triangles,
                                                          const QuadPairingOptions& options) {
  if (!(options.max_fold_deg >= 0 && options.max_fold_deg < 180) ||
      !(options.max_corner_deviation_deg >= 0 && options.max_corner_deviation_deg < 90))
    throw InternalError("pair_triangles_into_quads: a bound out of range");
  // Each directed edge's triangle; an edge with two triangles, one each way,
  // is a candidate (a boundary or a non-manifold edge is none).
  std::map<std::pair<Index, Index>, std::size_t> directed;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) directed.emplace(std::make_pair(triangles[t][i], triangles[t][(i + 1) % 3]), t);
  auto pos = [&](Index v) { return m.position(v); };
  auto far_corner = [&](std::size_t t, Index a, Index b) {
    for (Index v : triangles[t])
      if (v != a && v != b) return v;
    return kInvalid;
  };
  std::vector<QuadCandidate> candidates;
  for (const auto& [e, t1] : directed) {
    const auto [a, b] = e;
    if (a > b) continue;  // each undirected edge once, from its a -> b triangle
    const auto twin = directed.find({b, a});
    if (twin == directed.end() || twin->second == t1) continue;
    const std::size_t t2 = twin->second;
    const Index c = far_corner(t1, a, b), d = far_corner(t2, a, b);
    if (c == kInvalid || d == kInvalid || c == d) continue;
    const Vec3 n1 = (pos(b) - pos(a)).cross(pos(c) - pos(a)), n2 = (pos(a) - pos(b)).cross(pos(d) - pos(b));
    if (!(n1.norm() > 0) || !(n2.norm() > 0)) continue;
    const double fold =
        std::acos(std::clamp(n1.dot(n2) / (n1.norm() * n2.norm()), -1.0, 1.0)) * 180.0 / std::acos(-1.0);
    if (fold > options.max_fold_deg) continue;
    // The quad a, d, b, c: its corners.
    const Index q[4] = {a, d, b, c};
    double deviation = 0;
    for (int i = 0; i < 4; ++i)
      deviation = std::max(deviation, std::abs(corner_deg(pos(q[(i + 3) % 4]), pos(q[i]), pos(q[(i + 1) % 4])) - 90.0));
    if (deviation > options.max_corner_deviation_deg) continue;
    candidates.push_back({deviation, fold, a, b, t1, t2});
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::size_t> partner(triangles.size(), triangles.size());
  std::vector<std::pair<Index, Index>> edge_of(triangles.size());
  for (const QuadCandidate& k : candidates) {
    if (partner[k.t1] != triangles.size() || partner[k.t2] != triangles.size()) continue;
    partner[k.t1] = k.t2;
    partner[k.t2] = k.t1;
    edge_of[k.t1] = edge_of[k.t2] = {k.a, k.b};
  }
  std::vector<std::vector<Index>> out;
  out.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (partner[t] == triangles.size()) {
      out.push_back({triangles[t][0], triangles[t][1], triangles[t][2]});
      continue;
    }
    if (partner[t] < t) continue;  // written with its first triangle
    // Rotate so the shared edge runs x -> y in t; the quad is x, w, y, z
    // with z t's far corner and w the partner's.
    const auto [a, b] = edge_of[t];
    const bool forward = directed.at({a, b}) == t;
    const Index x = forward ? a : b, y = forward ? b : a;
    out.push_back({x, far_corner(partner[t], a, b), y, far_corner(t, a, b)});
  }
  return out;
}

}  // namespace hquad
