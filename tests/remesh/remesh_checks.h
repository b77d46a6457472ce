#pragma once
// Helpers the remesh tests share: point constraints from a list, and the
// properties every remesh output must have.
//
// The topology of an output is checked here from its faces alone, by code
// that shares nothing with the library's own check (extract/check_mesh), so a
// bug there cannot make a broken output pass. Each expect_* below reports at
// most one failure, naming what it found, so tests of the checks themselves
// can expect exactly one (EXPECT_NONFATAL_FAILURE).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hquad/field/auto_constraints.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/remesh.h"

namespace hquad::testing_util {

inline VertexConstraints points(std::initializer_list<std::pair<Index, double>> list) {
  VertexConstraints c;
  for (auto [v, x] : list) {
    c.vertices.push_back(v);
    c.values.push_back(x);
  }
  return c;
}

/// The constraints `hquad remesh` uses without -c (apps/hquad/main.cpp):
/// automatic, clustered within 5 h of the spacing estimated from the area for
/// `target` vertices.
inline VertexConstraints cli_default_constraints(const PreparedMesh& pm, std::size_t target) {
  double area = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) area += pm.mesh.face_area(f);
  AutoConstraintOptions ao;
  ao.cluster_radius = 5.0 * std::sqrt(1.08 * area / double(target));
  return auto_constraints(pm.mesh, ao).constraints;
}

/// What the faces of a polygon mesh say about its topology.
struct PolyTopology {
  std::size_t small_faces = 0;            ///< fewer than 3 corners
  std::size_t repeated_vertex_faces = 0;  ///< a vertex twice in one face
  std::size_t nonmanifold_edges = 0;      ///< used by more than two faces
  std::size_t inconsistent_edges = 0;     ///< two faces run it the same way
  std::size_t pinched_vertices = 0;       ///< faces around it form more than one fan
  std::size_t unused_vertices = 0;        ///< in no face
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::vector<Index> vertex_component;  ///< by face connectivity; kInvalid for unused vertices
  std::vector<long> component_chi;      ///< V - E + F per component

  bool manifold_and_consistent() const {
    return small_faces + repeated_vertex_faces + nonmanifold_edges + inconsistent_edges + pinched_vertices +
               unused_vertices ==
           0;
  }
  std::string summary() const {
    std::ostringstream s;
    s << "faces under 3 corners " << small_faces << ", repeated-vertex faces " << repeated_vertex_faces
      << ", nonmanifold edges " << nonmanifold_edges << ", inconsistently oriented edges " << inconsistent_edges
      << ", pinched vertices " << pinched_vertices << ", unused vertices " << unused_vertices;
    return s.str();
  }
};

namespace detail {

struct Dsu {
  std::vector<std::size_t> parent;
  explicit Dsu(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

inline std::uint64_t edge_key(Index a, Index b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
}

/// Nearest input triangle to a point, through a uniform grid of the
/// triangles' bounding boxes, so the checks below can sample densely on real
/// meshes (a scan over all faces per query made them minutes under ASan).
class NearestTriangle {
 public:
  explicit NearestTriangle(const TriMesh& m) : m_(m) {
    lo_ = hi_ = m.position(0);
    for (Index v = 1; v < m.num_vertices(); ++v) {
      lo_ = lo_.cwiseMin(m.position(v));
      hi_ = hi_.cwiseMax(m.position(v));
    }
    const Vec3 ext = (hi_ - lo_).cwiseMax(Vec3::Constant(1e-12 * (m.bbox_diagonal() + 1e-300)));
    // About eight triangles per cell of the surface (the cells a surface
    // crosses number about its area over the cell area; the box's half
    // surface stands in for the area). Empty cells cost a vector each.
    const double cells = std::max(1.0, double(m.num_faces()) / 8.0);
    cell_ = std::max({std::sqrt(ext.x() * ext.y() + ext.y() * ext.z() + ext.z() * ext.x()) / std::sqrt(cells),
                      ext.maxCoeff() / 128.0, 1e-300});
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, int(std::ceil(ext[k] / cell_)));
    bins_.assign(std::size_t(n_[0]) * n_[1] * n_[2], {});
    for (Index f = 0; f < m.num_faces(); ++f) {
      const Triangle& t = m.triangle(f);
      Vec3 a = m.position(t[0]), b = a;
      for (Index v : t) {
        a = a.cwiseMin(m.position(v));
        b = b.cwiseMax(m.position(v));
      }
      const auto i0 = cell_of(a), i1 = cell_of(b);
      for (int x = i0[0]; x <= i1[0]; ++x)
        for (int y = i0[1]; y <= i1[1]; ++y)
          for (int z = i0[2]; z <= i1[2]; ++z) bins_[index(x, y, z)].push_back(f);
    }
  }

  /// The input components with a face within `tol` of the nearest distance
  /// to p (mesh coordinates): one, unless p lies where components touch or
  /// coincide (sheets cut apart at a non-manifold edge share positions).
  std::vector<Index> nearest_components(const Vec3& p, double tol) const {
    std::vector<std::pair<double, Index>> found;  // (distance, face)
    const double best = scan(p, tol, [&](Index f, double d) { found.push_back({d, f}); });
    std::vector<Index> comps;
    for (const auto& [d, f] : found)
      if (d <= best + tol) comps.push_back(m_.face_component(f));
    std::sort(comps.begin(), comps.end());
    comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
    return comps;
  }

  /// The input face nearest to p (mesh coordinates).
  Index face(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    Index best_face = kInvalid;
    scan(p, 0.0, [&](Index f, double d) {
      if (d < best) {
        best = d;
        best_face = f;
      }
    });
    return best_face;
  }

 private:
  // Visits (face, distance to p) ring by ring of cells around p's cell, until
  // every face within `slack` of the nearest found has been visited; returns
  // that nearest distance.
  template <class Visit>
  double scan(const Vec3& p, double slack, Visit&& visit) const {
    const auto c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    const int max_ring = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r <= max_ring; ++r) {
      for (int x = c[0] - r; x <= c[0] + r; ++x)
        for (int y = c[1] - r; y <= c[1] + r; ++y)
          for (int z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
            for (Index f : bins_[index(x, y, z)]) {
              const Triangle& t = m_.triangle(f);
              const Vec3 w = closest_point_on_triangle(p, m_.position(t[0]), m_.position(t[1]), m_.position(t[2]));
              const Vec3 q = w[0] * m_.position(t[0]) + w[1] * m_.position(t[1]) + w[2] * m_.position(t[2]);
              const double d = (q - p).norm();
              best = std::min(best, d);
              visit(f, d);
            }
          }
      // Everything in ring r + 1 and beyond is at least r cells away (p may
      // lie outside the grid: then its clamped cell bounds it less tightly).
      if (best + slack <= double(r) * cell_ - outside(p)) break;
    }
    return best;
  }

  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::clamp(int(std::floor((p[k] - lo_[k]) / cell_)), 0, n_[k] - 1);
    return c;
  }
  // How far p lies outside the grid's box (0 inside).
  double outside(const Vec3& p) const {
    return ((lo_ - p).cwiseMax(0.0) + (p - hi_).cwiseMax(0.0)).norm();
  }
  std::size_t index(int x, int y, int z) const { return (std::size_t(z) * n_[1] + y) * n_[0] + x; }

  const TriMesh& m_;
  Vec3 lo_, hi_;
  double cell_ = 1;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<Index>> bins_;
};

}  // namespace detail

inline PolyTopology poly_topology(const PolyMesh& mesh) {
  PolyTopology t;
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  // Every use of an undirected edge: (face, runs from the smaller vertex).
  std::map<std::uint64_t, std::vector<std::pair<std::size_t, bool>>> uses;
  std::vector<std::vector<std::size_t>> vertex_faces(nv);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    if (n < 3) ++t.small_faces;
    std::vector<Index> sorted(fv, fv + n);
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) ++t.repeated_vertex_faces;
    for (Index i = 0; i < n; ++i) {
      const Index a = fv[i], b = fv[(i + 1) % n];
      uses[detail::edge_key(a, b)].push_back({f, a < b});
      vertex_faces[a].push_back(f);
    }
  }
  std::map<Index, std::vector<Index>> boundary_next;  // boundary edges a -> b
  for (const auto& [key, u] : uses) {
    if (u.size() > 2) ++t.nonmanifold_edges;
    if (u.size() == 2 && u[0].second == u[1].second) ++t.inconsistent_edges;
    if (u.size() == 1) {
      ++t.boundary_edges;
      const Index lo = Index(key >> 32), hi = Index(key & 0xffffffffu);
      if (u[0].second)
        boundary_next[lo].push_back(hi);
      else
        boundary_next[hi].push_back(lo);
    }
  }
  // Fans: around v, faces sharing an edge at v are one fan.
  for (std::size_t v = 0; v < nv; ++v) {
    std::vector<std::size_t>& fs = vertex_faces[v];
    std::sort(fs.begin(), fs.end());
    fs.erase(std::unique(fs.begin(), fs.end()), fs.end());
    if (fs.empty()) {
      ++t.unused_vertices;
      continue;
    }
    std::map<Index, std::vector<std::size_t>> by_neighbour;
    for (std::size_t k = 0; k < fs.size(); ++k) {
      const Index n = mesh.face_size(fs[k]);
      const Index* fv = mesh.face(fs[k]);
      for (Index i = 0; i < n; ++i)
        if (fv[i] == Index(v)) {
          by_neighbour[fv[(i + 1) % n]].push_back(k);
          by_neighbour[fv[(i + n - 1) % n]].push_back(k);
        }
    }
    detail::Dsu fans(fs.size());
    for (const auto& [w, ks] : by_neighbour)
      for (std::size_t k : ks) fans.join(k, ks[0]);
    std::size_t count = 0;
    for (std::size_t k = 0; k < fs.size(); ++k) count += fans.find(k) == k;
    if (count > 1) ++t.pinched_vertices;
  }
  // Boundary loops, followed edge to edge (where a vertex has two outgoing
  // boundary edges it is pinched, counted above; the loops are then a guess).
  std::map<Index, std::size_t> next_unused;
  for (const auto& [a, bs] : boundary_next) next_unused[a] = 0;
  for (const auto& [start, bs] : boundary_next) {
    while (next_unused[start] < bs.size()) {
      Index a = start;
      for (std::size_t steps = 0; steps <= t.boundary_edges; ++steps) {
        auto it = boundary_next.find(a);
        if (it == boundary_next.end() || next_unused[a] >= it->second.size()) break;
        const Index b = it->second[next_unused[a]++];
        a = b;
        if (a == start) break;
      }
      ++t.boundary_loops;
    }
  }
  // Components through shared vertices, and V - E + F of each.
  detail::Dsu comp(nv);
  for (std::size_t f = 0; f < nf; ++f)
    for (Index i = 1; i < mesh.face_size(f); ++i) comp.join(mesh.face(f)[0], mesh.face(f)[i]);
  t.vertex_component.assign(nv, kInvalid);
  std::map<std::size_t, Index> id;
  for (std::size_t v = 0; v < nv; ++v) {
    if (vertex_faces[v].empty()) continue;
    auto [it, added] = id.emplace(comp.find(v), Index(id.size()));
    t.vertex_component[v] = it->second;
    if (added) t.component_chi.push_back(0);
    ++t.component_chi[it->second];
  }
  for (const auto& [key, u] : uses) --t.component_chi[t.vertex_component[Index(key >> 32)]];
  for (std::size_t f = 0; f < nf; ++f)
    if (mesh.face_size(f) > 0) ++t.component_chi[t.vertex_component[mesh.face(f)[0]]];
  return t;
}

/// Every edge in at most two faces and run both ways there, every vertex used
/// and with one fan of faces, no face repeating a vertex.
inline void expect_manifold_and_consistent(const PolyMesh& mesh) {
  const PolyTopology t = poly_topology(mesh);
  EXPECT_TRUE(t.manifold_and_consistent()) << "output is not a consistently oriented 2-manifold: " << t.summary();
}

/// As many boundary loops as the input (so closed exactly when it is).
inline void expect_boundary_like_input(const PreparedMesh& pm, const PolyMesh& mesh) {
  const PolyTopology t = poly_topology(mesh);
  EXPECT_EQ(t.boundary_loops, pm.mesh.boundary_loops().size())
      << "output boundary loops differ from the input's (" << t.boundary_edges << " boundary edges)";
}

/// One output component per input component, matched by where its
/// vertices are (each on the input surface: the input component nearest to a
/// sample of them), each with that component's Euler characteristic. A
/// vertex where input components touch (sheets cut apart at a non-manifold
/// edge share positions) has no vote; a component whose every vertex is such
/// is matched by its face centres.
inline void expect_euler_per_component(const PreparedMesh& pm, const PolyMesh& mesh) {
  const PolyTopology t = poly_topology(mesh);
  const std::size_t nin = pm.mesh.num_components(), nout = t.component_chi.size();
  std::vector<std::vector<Index>> members(nout);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (t.vertex_component[v] != kInvalid) members[t.vertex_component[v]].push_back(Index(v));
  std::vector<std::vector<std::size_t>> faces_of(nout);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index c = t.vertex_component[mesh.face(f)[0]];
    if (c != kInvalid) faces_of[c].push_back(f);
  }
  std::vector<std::vector<std::size_t>> matched(nin);  // output components per input component
  std::ostringstream problems;
  const detail::NearestTriangle nearest(pm.mesh);
  const double tol = 1e-9 * pm.mesh.bbox_diagonal();
  for (std::size_t oc = 0; oc < nout; ++oc) {
    std::vector<std::size_t> votes(nin, 0);
    std::size_t cast = 0;
    const std::size_t stride = std::max<std::size_t>(1, members[oc].size() / 64);
    for (std::size_t k = 0; k < members[oc].size(); k += stride) {
      const std::vector<Index> near = nearest.nearest_components(mesh.positions[members[oc][k]] - pm.mesh.origin(), tol);
      if (near.size() != 1) continue;
      ++votes[near[0]];
      ++cast;
    }
    if (cast == 0)
      for (std::size_t f : faces_of[oc]) {
        const std::size_t n = mesh.face_size(f);
        Vec3 centre = Vec3::Zero();
        for (std::size_t i = 0; i < n; ++i) centre += mesh.positions[mesh.face(f)[i]];
        centre /= double(n);
        ++votes[pm.mesh.face_component(nearest.face(centre - pm.mesh.origin()))];
      }
    matched[std::max_element(votes.begin(), votes.end()) - votes.begin()].push_back(oc);
  }
  for (std::size_t ic = 0; ic < nin; ++ic) {
    const long want = pm.mesh.components()[ic].euler_characteristic;
    if (matched[ic].size() != 1) {
      problems << " input component " << ic << " (chi " << want << ") has " << matched[ic].size()
               << " output components;";
      continue;
    }
    const long got = t.component_chi[matched[ic][0]];
    if (got != want) problems << " input component " << ic << ": chi " << got << ", want " << want << ";";
  }
  EXPECT_TRUE(problems.str().empty()) << "Euler characteristic per component:" << problems.str();
}

/// Faces turn the same way as the input surface under them: per output
/// component, more than `min_fraction` of the face area has a (Newell) normal
/// within 90 degrees of the input's normal around its corners (the sum of
/// the normals of the input triangles nearest to points a tenth of the way
/// from each corner to the face's centre: a corner itself can sit on a sharp
/// edge, where the nearest triangle is either side's, and the centre of a
/// coarse face on a small part can be nearer to another part of the surface).
/// The default, a majority, is what "oriented as the input" means: a flipped
/// component agrees on almost none. A part the net wraps in a few large faces
/// agrees on less than all (the octopus's eyes, ogre's small parts, before
/// they had a spacing of their own: see kWrappedPartsFraction and the test
/// that asks it of them).
inline void expect_oriented_as_input(const PreparedMesh& pm, const PolyMesh& mesh, double min_fraction = 0.5) {
  const PolyTopology t = poly_topology(mesh);
  std::vector<double> agree(t.component_chi.size(), 0.0), total(t.component_chi.size(), 0.0);
  const detail::NearestTriangle nearest(pm.mesh);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    const Index* fv = mesh.face(f);
    if (n < 3) continue;
    Vec3 area = Vec3::Zero(), centre = Vec3::Zero();  // Newell's area vector
    const Vec3& o = mesh.positions[fv[0]];
    for (Index i = 0; i < n; ++i) {
      area += (mesh.positions[fv[i]] - o).cross(mesh.positions[fv[(i + 1) % n]] - o);
      centre += mesh.positions[fv[i]];
    }
    centre /= double(n);
    Vec3 ref = Vec3::Zero();
    for (Index i = 0; i < n; ++i) {
      const Vec3 inset = 0.9 * mesh.positions[fv[i]] + 0.1 * centre - pm.mesh.origin();
      ref += pm.mesh.face_normal(nearest.face(inset));
    }
    const double a = 0.5 * area.norm();
    if (!(a > 0)) continue;
    const Index c = t.vertex_component[fv[0]];
    total[c] += a;
    if (area.dot(ref) > 0) agree[c] += a;
  }
  std::ostringstream problems;
  for (std::size_t c = 0; c < total.size(); ++c)
    if (total[c] > 0 && !(agree[c] > min_fraction * total[c]))
      problems << " component " << c << ": " << agree[c] / total[c] << " of its area;";
  EXPECT_TRUE(problems.str().empty()) << "output not oriented as the input:" << problems.str();
}

/// What a part reaches now that the net no longer wraps parts smaller than
/// its spacing in a few large faces (docs/PERFORMANCE.md).
constexpr double kWrappedPartsFraction = 0.9;

/// The output's topology from its faces alone: a consistently oriented
/// 2-manifold, oriented as the input, with the input's boundary loops and
/// each input component's Euler characteristic.
inline void expect_valid_mesh(const PreparedMesh& pm, const PolyMesh& mesh) {
  expect_manifold_and_consistent(mesh);
  expect_boundary_like_input(pm, mesh);
  expect_euler_per_component(pm, mesh);
  expect_oriented_as_input(pm, mesh);
}

/// expect_valid_mesh, the library's own verdict agreeing, and every output
/// vertex a valid surface point at its stored position and (sampled) on the
/// input surface.
inline void expect_valid(const PreparedMesh& pm, const RemeshResult& r) {
  expect_valid_mesh(pm, r.mesh);
  const MeshCheck& c = r.check;
  EXPECT_TRUE(c.manifold()) << "library check: nonmanifold edges " << c.nonmanifold_edges << ", inconsistent "
                            << c.inconsistent_edges << ", repeated " << c.repeated_vertex_faces << ", nm vertices "
                            << c.nonmanifold_vertices;
  long chi = 0;
  for (const auto& comp : pm.mesh.components()) chi += comp.euler_characteristic;
  EXPECT_EQ(c.euler_characteristic(), chi);
  EXPECT_EQ(c.boundary_loops, pm.mesh.boundary_loops().size());
  ASSERT_EQ(r.vertex_points.size(), r.mesh.num_vertices());
  const double tol = 1e-9 * pm.mesh.bbox_diagonal();
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    const SurfacePoint& p = r.vertex_points[v];
    EXPECT_NO_THROW(p.validate(pm.mesh)) << "output vertex " << v;
    EXPECT_LT((r.mesh.positions[v] - (p.position(pm.mesh) + pm.mesh.origin())).norm(), tol) << "output vertex " << v;
  }
  // Every vertex within tol of the surface, measured here, not through its
  // surface point.
  const detail::NearestTriangle nearest(pm.mesh);
  std::size_t off_surface = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    const Vec3 p = r.mesh.positions[v] - pm.mesh.origin();
    const Triangle& t = pm.mesh.triangle(nearest.face(p));
    const Vec3 w = closest_point_on_triangle(p, pm.mesh.position(t[0]), pm.mesh.position(t[1]), pm.mesh.position(t[2]));
    const Vec3 q = w[0] * pm.mesh.position(t[0]) + w[1] * pm.mesh.position(t[1]) + w[2] * pm.mesh.position(t[2]);
    off_surface += !((q - p).norm() < tol);
  }
  EXPECT_EQ(off_surface, 0u) << "output vertices off the input surface";
}

}  // namespace hquad::testing_util
