// Saddles of any multiplicity, flat edges and constraint curves (u constant
// along mesh edges) through the whole pipeline: the field's critical sets
// (paper section 4.3), the seeds at saddles (section 5.2: one line into each
// up and down sector, 2 (m + 1) for a saddle of multiplicity m) and the
// extracted mesh (section 6), which must be closed / manifold / oriented like
// the input, keep chi, and have every vertex on the input surface.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hquad/field/critical_points.h"
#include "hquad/field/gradient.h"
#include "hquad/remesh.h"
#include "hquad/trace/gradient_flow.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- meshes ------------------------------------------------------------------

// shapes::uv_sphere(n_lat, n_lon): vertex 0 is the south pole, the last vertex
// the north pole, ring k (1 .. n_lat - 1) holds 1 + (k - 1) n_lon + i. With
// n_lon a multiple of 3 the mesh is exactly symmetric under rotation by 120
// degrees about z (every quad is split along the same diagonal).
struct Sphere {
  int n_lat, n_lon;
  shapes::Shape shape;
  PreparedMesh pm;
  Sphere(int lat, int lon) : n_lat(lat), n_lon(lon), shape(shapes::uv_sphere(lat, lon)), pm(prepare_mesh(shape.poly())) {}
  Index south() const { return 0; }
  Index north() const { return Index(shape.positions.size() - 1); }
  Index at(int k, int i) const { return Index(1 + (k - 1) * n_lon + ((i % n_lon) + n_lon) % n_lon); }
};

// The triangular lattice inside a hexagon of `radius` steps around vertex 0
// (at the origin): symmetric under rotation by 60 degrees about vertex 0.
shapes::Shape hex_disk(int radius) {
  shapes::Shape s;
  std::map<std::pair<int, int>, Index> id;
  auto inside = [&](int i, int j) { return std::abs(i) <= radius && std::abs(j) <= radius && std::abs(i + j) <= radius; };
  auto add = [&](int i, int j) {
    id[{i, j}] = Index(s.positions.size());
    s.positions.emplace_back(i + 0.5 * j, 0.5 * std::sqrt(3.0) * j, 0.0);
  };
  add(0, 0);
  for (int j = -radius; j <= radius; ++j)
    for (int i = -radius; i <= radius; ++i)
      if (inside(i, j) && !(i == 0 && j == 0)) add(i, j);
  for (int j = -radius; j < radius; ++j)
    for (int i = -radius; i < radius; ++i) {
      if (inside(i, j) && inside(i + 1, j) && inside(i, j + 1))
        s.triangles.push_back({id[{i, j}], id[{i + 1, j}], id[{i, j + 1}]});
      if (inside(i + 1, j) && inside(i + 1, j + 1) && inside(i, j + 1))
        s.triangles.push_back({id[{i + 1, j}], id[{i + 1, j + 1}], id[{i, j + 1}]});
    }
  return s;
}

// shapes::torus(60, 24): vertex (i, j) = i * 24 + j, indices taken cyclically.
Index torus_id(int i, int j) { return Index(((i % 60 + 60) % 60) * 24 + ((j % 24 + 24) % 24)); }

// ---- checks ------------------------------------------------------------------

bool is_vertex(const SurfacePoint& p, Index v) { return p.kind == SurfacePoint::Kind::Vertex && p.element == v; }

// The output vertex lying on input vertex v, kInvalid if there is none.
Index output_vertex_at(const RemeshResult& r, Index v) {
  for (Index o = 0; o < r.mesh.num_vertices(); ++o)
    if (is_vertex(r.vertex_points[o], v)) return o;
  return kInvalid;
}

// Valence of the output vertex on input vertex v; -1 if v is not an output vertex.
int output_valence_at(const RemeshResult& r, Index v) {
  const Index o = output_vertex_at(r, v);
  return o == kInvalid ? -1 : vertex_valences(r.mesh)[o];
}

const CriticalSet* set_of(const CriticalPoints& cp, Index v) {
  return cp.vertex_set[v] == kInvalid ? nullptr : &cp.sets[cp.vertex_set[v]];
}

// Length of the open curve (a vertex path) that output edges cover: output
// edges whose two ends lie on the curve (at a curve vertex or on a curve
// edge) and are consecutive along it, as a fraction of the curve's length.
double curve_coverage(const PreparedMesh& pm, const RemeshResult& r, const std::vector<Index>& curve) {
  const TriMesh& m = pm.mesh;
  std::map<Index, std::size_t> pos;
  for (std::size_t k = 0; k < curve.size(); ++k) pos[curve[k]] = k;
  std::vector<double> arc(curve.size(), 0.0);
  for (std::size_t k = 1; k < curve.size(); ++k)
    arc[k] = arc[k - 1] + (m.position(curve[k]) - m.position(curve[k - 1])).norm();
  // Arc-length parameter of an output vertex on the curve, or -1.
  auto param = [&](Index o) -> double {
    const SurfacePoint& p = r.vertex_points[o];
    if (p.kind == SurfacePoint::Kind::Vertex) {
      auto it = pos.find(p.element);
      return it == pos.end() ? -1.0 : arc[it->second];
    }
    if (p.kind != SurfacePoint::Kind::Edge) return -1.0;
    auto a = pos.find(m.from(p.element)), b = pos.find(m.to(p.element));
    if (a == pos.end() || b == pos.end() || (a->second + 1 != b->second && b->second + 1 != a->second)) return -1.0;
    return (1 - p.t) * arc[a->second] + p.t * arc[b->second];
  };
  std::set<std::pair<Index, Index>> edges;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index n = r.mesh.face_size(f);
    const Index* fv = r.mesh.face(f);
    for (Index i = 0; i < n; ++i) edges.insert(std::minmax(fv[i], fv[(i + 1) % n]));
  }
  // Output vertices on the curve, sorted along it; consecutive ones must be joined by an output edge.
  std::vector<std::pair<double, Index>> on;
  for (Index o = 0; o < r.mesh.num_vertices(); ++o)
    if (const double s = param(o); s >= 0) on.emplace_back(s, o);
  std::sort(on.begin(), on.end());
  double covered = 0;
  for (std::size_t k = 0; k + 1 < on.size(); ++k)
    if (edges.count(std::minmax(on[k].second, on[k + 1].second))) covered += on[k + 1].first - on[k].first;
  return covered / arc.back();
}

// Traces a line out of every up and down sector of vertex v (maximal CCW runs
// of neighbours above / below u(v), as the saddle seeding defines them); each
// must leave v into its sector. Returns the number of sectors that wrap past
// the vertex's first outgoing halfedge.
int expect_every_sector_leaves(const TriMesh& m, const VertexData<double>& u, Index v) {
  const GradientField g = compute_gradient(m, u);
  std::vector<Index> ring;
  m.for_each_outgoing(v, [&](Index h) { ring.push_back(h); });
  const std::size_t n = ring.size();
  int wrapping = 0;
  for (int sign : {+1, -1}) {
    auto in = [&](std::size_t i) { return sign * (u[m.to(ring[i % n])] - u[v]) > 0; };
    for (std::size_t i = 0; i < n; ++i) {
      if (!in(i) || in(i + n - 1)) continue;  // i starts a run
      std::size_t j = i;
      while (in(j + 1)) ++j;
      if (j >= n) ++wrapping;
      const FlowLine l =
          trace_gradient(m, u, g.g1, SurfacePoint::at_vertex(v), sign, {}, nullptr, nullptr, {ring[i], ring[j % n]});
      EXPECT_GE(l.points.size(), 2u) << "sign " << sign << ", sector [" << i << ", " << j % n << "] of " << n;
      if (l.points.size() < 2) continue;
      EXPECT_GT(sign * (l.u[1] - u[v]), 0) << "the line must leave v " << (sign > 0 ? "upwards" : "downwards");
      // The first step goes into the sector: to one of its vertices, or into
      // a face on either side of one of its edges.
      const SurfacePoint& q = l.points[1];
      bool inside = false;
      for (std::size_t k = i; k <= j; ++k) {
        const Index h = ring[k % n], before = ring[(k + n - 1) % n];
        inside = inside || is_vertex(q, m.to(h)) || l.faces[0] == TriMesh::face_of(h) ||
                 l.faces[0] == TriMesh::face_of(before);
      }
      EXPECT_TRUE(inside) << "sign " << sign << ": the first step leaves the sector [" << i << ", " << j % n << "]";
    }
  }
  return wrapping;
}

// ---- fields ------------------------------------------------------------------

// A minimum at the north pole and three equal maxima 120 degrees apart on the
// equator: by symmetry the south pole is a monkey saddle (chi = 2 = 1 + 3 - 2).
VertexConstraints monkey_constraints(const Sphere& s) {
  const int k = s.n_lat / 2;
  return {{s.north(), s.at(k, 0), s.at(k, s.n_lon / 3), s.at(k, 2 * s.n_lon / 3)}, {0.0, 1.0, 1.0, 1.0}};
}

RemeshOptions with_spacing(const PreparedMesh& pm, double fraction_of_diagonal) {
  RemeshOptions o;
  o.spacing = fraction_of_diagonal * pm.mesh.bbox_diagonal();
  return o;
}

}  // namespace

// ---- monkey saddles --------------------------------------------------------------

TEST(Saddle, MonkeySaddleOnASymmetricSphereIsClassifiedWithMultiplicityTwo) {
  const Sphere s(30, 45);
  const RemeshField f = solve_remesh_field(s.pm, monkey_constraints(s));
  const CriticalPoints cp = classify_critical_points(s.pm.mesh, f.u);
  const CriticalSet* saddle = set_of(cp, s.south());
  ASSERT_NE(saddle, nullptr);
  EXPECT_EQ(saddle->kind, CriticalKind::Saddle);
  EXPECT_EQ(saddle->multiplicity(), 2);
  EXPECT_EQ(saddle->index_doubled, -4);
  EXPECT_EQ(saddle->vertices.size(), 1u);
  EXPECT_EQ(cp.total.minima, 1u);
  EXPECT_EQ(cp.total.maxima, 3u);
  EXPECT_EQ(cp.total.saddles, 2u) << "the monkey saddle is the only one and counts twice";
  EXPECT_TRUE(cp.morse_ok);
  // Three up and three down sectors around the pole.
  int changes = 0;
  std::vector<double> ring;
  s.pm.mesh.for_each_neighbour(s.south(), [&](Index w) { ring.push_back(f.u[w] - f.u[s.south()]); });
  for (std::size_t i = 0; i < ring.size(); ++i) changes += (ring[i] > 0) != (ring[(i + 1) % ring.size()] > 0);
  EXPECT_EQ(changes, 6);
}

TEST(Saddle, GradientLinesLeaveEverySectorEvenOneWrappingPastTheFirstHalfedge) {
  // Regression: the sector walk started at the vertex's first outgoing
  // halfedge and stopped at the sector's last one, so a sector wrapping past
  // the start (here the up sector towards the maximum at longitude 0) gave a
  // line of one point, and the saddle lost a separatrix.
  const Sphere s(30, 45);
  const RemeshField f = solve_remesh_field(s.pm, monkey_constraints(s));
  EXPECT_GE(expect_every_sector_leaves(s.pm.mesh, f.u, s.south()), 1) << "the test needs a wrapping sector";
  // Simple saddles at both poles (min, max, min, max on the equator).
  const int k = s.n_lat / 2;
  const VertexConstraints c{{s.at(k, 0), s.at(k, 11), s.at(k, 22), s.at(k, 33)}, {0.0, 1.0, 0.0, 1.0}};
  const RemeshField g = solve_remesh_field(s.pm, c);
  int wrapping = 0;
  for (Index v : {s.south(), s.north()}) {
    const CriticalPoints cp = classify_critical_points(s.pm.mesh, g.u);  // kept alive: set points into it
    const CriticalSet* set = set_of(cp, v);
    ASSERT_TRUE(set && set->kind == CriticalKind::Saddle && set->multiplicity() == 1);
    wrapping += expect_every_sector_leaves(s.pm.mesh, g.u, v);
  }
  EXPECT_GE(wrapping, 1);
}

TEST(Saddle, MonkeySaddleOnASphereIsAnOutputVertexWithSixLines) {
  const Sphere s(30, 45);
  const VertexConstraints c = monkey_constraints(s);
  for (double alpha : {0.0, 1.0})
    for (double h : {0.03, 0.05, 0.08, 0.12}) {
      SCOPED_TRACE("alpha " + std::to_string(alpha) + ", h " + std::to_string(h) + " D");
      RemeshOptions o = with_spacing(s.pm, h);
      o.alpha = alpha;
      const RemeshResult r = remesh(s.pm, c, o);
      expect_valid(s.pm, r);
      EXPECT_EQ(r.check.euler_characteristic(), 2);
      EXPECT_EQ(r.critical.saddles, 2u);
      // Paper section 5.2: a seed in each up and down sector, 2 (m + 1) = 6 lines.
      EXPECT_EQ(output_valence_at(r, s.south()), 6);
    }
  // And at a target vertex count (the spacing search and its retries).
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult r = remesh(s.pm, c, o);
  expect_valid(s.pm, r);
  EXPECT_EQ(output_valence_at(r, s.south()), 6);
}

TEST(Saddle, MonkeySaddleInADiskFromBoundaryValues) {
  // u = Re(exp(-i 20 deg) z^3) on the boundary of a hexagonal lattice disk; the
  // rotation keeps the zero lines of u off lattice rays, so no two vertices
  // tie. The harmonic field has a monkey saddle at the centre (chi = 1 = 6 / 2 - 2).
  const auto disk = hex_disk(12);
  const PreparedMesh pm = prepare_mesh(disk.poly());
  const TriMesh& m = pm.mesh;
  VertexConstraints c;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (m.is_boundary_vertex(v)) {
      const Vec3 p = m.position(v) - m.position(0);
      c.vertices.push_back(v);
      c.values.push_back(std::pow(p.norm(), 3) * std::cos(3 * std::atan2(p.y(), p.x()) - 20 * kPi / 180));
    }
  const RemeshField f = solve_remesh_field(pm, c);
  const CriticalPoints cp = classify_critical_points(m, f.u);
  const CriticalSet* saddle = set_of(cp, 0);
  ASSERT_NE(saddle, nullptr);
  EXPECT_EQ(saddle->kind, CriticalKind::Saddle);
  EXPECT_EQ(saddle->multiplicity(), 2);
  EXPECT_EQ(cp.total.saddles, 2u);
  EXPECT_EQ(cp.total.minima + cp.total.maxima, 0u);
  EXPECT_EQ(cp.total.boundary_minima, 3u);
  EXPECT_EQ(cp.total.boundary_maxima, 3u);
  EXPECT_TRUE(cp.morse_ok);
  expect_every_sector_leaves(m, f.u, 0);
  for (double h : {0.03, 0.05, 0.08}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(pm, c, with_spacing(pm, h));
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 1);
    EXPECT_EQ(output_valence_at(r, 0), 6);
  }
}

// ---- simple saddles, adjacent saddles, saddles on the boundary ----------------------

TEST(Saddle, SimpleSaddlesOnTheSphereAndTorusAreOutputVerticesOfValenceFour) {
  // Paper section 5.2: four seeds at a simple saddle. Checked on the sphere
  // (saddles at the poles) and on a torus with two minima and two maxima of
  // different values placed without symmetry (four saddles), at spacings
  // from below the input's edge length (alpha = 1 makes h about 0.03 model
  // units at 0.03 D, the torus edges are 0.14 - 0.18) to coarse.
  const Sphere s(30, 45);
  const int k = s.n_lat / 2;
  const VertexConstraints cs{{s.at(k, 0), s.at(k, 11), s.at(k, 22), s.at(k, 33)}, {0.0, 1.0, 0.0, 1.0}};
  const auto torus = shapes::torus(60, 24);
  const PreparedMesh pt = prepare_mesh(torus.poly());
  const VertexConstraints ct{{torus_id(0, 0), torus_id(27, 3), torus_id(14, 2), torus_id(47, -2)}, {0.0, 0.1, 1.0, 0.9}};
  for (auto [pm, c, want_saddles] : {std::make_tuple(&s.pm, &cs, 2u), std::make_tuple(&pt, &ct, 4u)}) {
    const RemeshField f = solve_remesh_field(*pm, *c);
    const CriticalPoints cp = classify_critical_points(pm->mesh, f.u);
    EXPECT_EQ(cp.total.saddles, want_saddles);
    EXPECT_TRUE(cp.morse_ok);
    std::vector<Index> saddles;
    for (const CriticalSet& set : cp.sets)
      if (set.kind == CriticalKind::Saddle) saddles.push_back(set.vertices[0]);
    for (double h : {0.015, 0.03, 0.05, 0.08}) {
      SCOPED_TRACE("h " + std::to_string(h) + " D");
      const RemeshResult r = remesh(*pm, *c, with_spacing(*pm, h));
      expect_valid(*pm, r);
      for (Index v : saddles) EXPECT_EQ(output_valence_at(r, v), 4) << "saddle at input vertex " << v;
    }
  }
}

TEST(Saddle, LinesRunningIntoASaddleEndThere) {
  // Around vertex 0 of the hexagonal disk: a down run (n2, n3, n4) whose two
  // faces at edge 0-n3 both slope towards that edge (the flow converges on it)
  // and two up neighbours n1, n5 between down neighbours: vertex 0 is a
  // saddle. A line rising in face (0, n2, n3) reaches edge 0-n3, slides along
  // it into the saddle and must end there: continuing, it would run through
  // the saddle along one of its own separatrices, an edge of the net passing
  // through a node.
  const auto disk = hex_disk(3);
  const PreparedMesh pm = prepare_mesh(disk.poly());
  const TriMesh& m = pm.mesh;
  std::vector<Index> ring(6, kInvalid);  // ring[k] at angle 60 k degrees
  m.for_each_neighbour(0, [&](Index w) {
    const Vec3 d = m.position(w) - m.position(0);
    ring[std::size_t(std::lround(std::atan2(d.y(), d.x()) / (kPi / 3)) + 6) % 6] = w;
  });
  for (Index w : ring) ASSERT_NE(w, kInvalid);
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = 10 + (m.position(v) - m.position(0)).x();  // far away: anything
  u[0] = 0;
  const double ring_u[6] = {-1, 1, -2, -1, -2, 1};
  for (int k = 0; k < 6; ++k) u[ring[k]] = ring_u[k];
  const CriticalPoints cp = classify_critical_points(m, u);  // kept alive: saddle points into it
  const CriticalSet* saddle = set_of(cp, 0);
  ASSERT_NE(saddle, nullptr);
  ASSERT_EQ(saddle->kind, CriticalKind::Saddle);
  Index face = kInvalid;  // the face (0, n2, n3)
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    if (std::count(t.begin(), t.end(), 0) && std::count(t.begin(), t.end(), ring[2]) &&
        std::count(t.begin(), t.end(), ring[3]))
      face = f;
  }
  ASSERT_NE(face, kInvalid);
  const GradientField g = compute_gradient(m, u);
  GradientTraceStats stats;
  const FlowLine l = trace_gradient(m, u, g.g1, SurfacePoint::in_face(face, Vec3::Constant(1.0 / 3)), +1, {}, nullptr, &stats);
  EXPECT_GE(stats.edge_slides, 1u) << "the line should reach the saddle by the converging-edge rule";
  ASSERT_GE(l.points.size(), 2u);
  EXPECT_TRUE(is_vertex(l.points.back(), 0)) << "the line ran through the saddle";
  EXPECT_EQ(l.end_reason, StopReason::ReachedExtremum);
  // Lines that start at the saddle still leave it.
  expect_every_sector_leaves(m, u, 0);
}

TEST(Saddle, TwoSaddlesOnAdjacentVertices) {
  // u = Re(z^3 - 3 eps z) + 0.01 y with eps = 1/4 has simple saddles at
  // z = +-1/2: with z measured from the midpoint of the lattice edge from
  // vertex 0 to its neighbour at (1, 0) they sit on its two ends, so their
  // separatrices start one edge apart.
  // Nearly connected saddles compete for the same path: the one seeded first
  // keeps its four lines, the other may lose the ones its neighbour's lines
  // run along (a limitation of evenly spaced placement, not of topology).
  const auto disk = hex_disk(12);
  const PreparedMesh pm = prepare_mesh(disk.poly());
  const TriMesh& m = pm.mesh;
  Index right = kInvalid;  // the lattice neighbour at (1, 0) of vertex 0
  m.for_each_neighbour(0, [&](Index w) {
    if ((m.position(w) - m.position(0) - Vec3(1, 0, 0)).norm() < 1e-9) right = w;
  });
  ASSERT_NE(right, kInvalid);
  VertexData<double> u(m.num_vertices());
  const Vec3 mid = m.position(0) + Vec3(0.5, 0, 0);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 d = m.position(v) - mid;
    u[v] = d.x() * d.x() * d.x() - 3 * d.x() * d.y() * d.y() - 0.75 * d.x() + 0.01 * d.y();
  }
  const CriticalPoints cp = classify_critical_points(m, u);
  for (Index v : {Index(0), right}) {
    const CriticalSet* set = set_of(cp, v);
    ASSERT_NE(set, nullptr) << v;
    EXPECT_EQ(set->kind, CriticalKind::Saddle);
    EXPECT_EQ(set->multiplicity(), 1);
  }
  EXPECT_EQ(cp.total.saddles, 2u);
  EXPECT_TRUE(cp.morse_ok);
  for (double h : {0.03, 0.05, 0.08}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh_with_field(pm, u, with_spacing(pm, h));
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 1);
    EXPECT_TRUE(output_valence_at(r, 0) == 4 || output_valence_at(r, right) == 4);
  }
}

TEST(Saddle, SymmetricTorusWithSaddleConnections) {
  // Two minima and two maxima of equal values alternating round the outer
  // equator: by symmetry the four saddles sit on the inner equator and each
  // pair of neighbours is joined by a separatrix along it (saddle
  // connections). The net must still cut the torus into disks.
  const auto torus = shapes::torus(60, 24);
  const PreparedMesh pt = prepare_mesh(torus.poly());
  const VertexConstraints c{{torus_id(0, 0), torus_id(30, 0), torus_id(15, 0), torus_id(45, 0)}, {0.0, 0.0, 1.0, 1.0}};
  const CriticalPoints cp = classify_critical_points(pt.mesh, solve_remesh_field(pt, c).u);
  EXPECT_EQ(cp.total.saddles, 4u);
  for (const CriticalSet& set : cp.sets) {
    if (set.kind == CriticalKind::Saddle) {
      EXPECT_EQ(set.vertices[0] % 24, 12u) << "a saddle off the inner equator";
    }
  }
  for (double h : {0.015, 0.03, 0.05, 0.08}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(pt, c, with_spacing(pt, h));
    expect_valid(pt, r);
    EXPECT_EQ(r.check.euler_characteristic(), 0);
  }
}

TEST(Saddle, SaddleOnTheBoundary) {
  // Minima at the two left corners of a square, a maximum in the middle of the
  // right side: between the minima the left side has a boundary saddle.
  const auto g = shapes::grid(20, 20);
  const PreparedMesh pm = prepare_mesh(g.poly());
  const Index left_mid = 10 * 21;
  const VertexConstraints c{{0, 20 * 21, 10 * 21 + 20}, {0.0, 0.0, 1.0}};
  const RemeshField f = solve_remesh_field(pm, c);
  const CriticalPoints cp = classify_critical_points(pm.mesh, f.u);
  const CriticalSet* saddle = set_of(cp, left_mid);
  ASSERT_NE(saddle, nullptr);
  EXPECT_EQ(saddle->kind, CriticalKind::Saddle);
  EXPECT_TRUE(saddle->on_boundary);
  EXPECT_EQ(cp.total.boundary_saddles, 1u);
  EXPECT_EQ(cp.total.saddles, 0u);
  EXPECT_TRUE(cp.morse_ok);
  for (double h : {0.03, 0.05, 0.08, 0.12}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(pm, c, with_spacing(pm, h));
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 1);
    EXPECT_NE(output_vertex_at(r, left_mid), kInvalid) << "the boundary saddle is a corner of the output";
  }
}

// ---- flat edges at and near saddles ------------------------------------------------

TEST(Saddle, FlatEdgeThroughTheSaddle) {
  // Min, max, min, max on the equator make simple saddles at both poles, at
  // u = 1/2 by symmetry; constraining the south pole and one neighbour to
  // exactly 1/2 makes the saddle a plateau of two vertices (a flat edge).
  const Sphere s(30, 45);
  const int k = s.n_lat / 2;
  const Index nb = s.at(1, 0);
  const VertexConstraints c{{s.at(k, 0), s.at(k, 11), s.at(k, 22), s.at(k, 33), s.south(), nb},
                            {0.0, 1.0, 0.0, 1.0, 0.5, 0.5}};
  const RemeshField f = solve_remesh_field(s.pm, c);
  const CriticalPoints cp = classify_critical_points(s.pm.mesh, f.u);
  const CriticalSet* plateau = set_of(cp, s.south());
  ASSERT_NE(plateau, nullptr);
  EXPECT_EQ(plateau->vertices, (std::vector<Index>{s.south(), nb}));
  EXPECT_EQ(plateau->kind, CriticalKind::Saddle);
  EXPECT_EQ(plateau->multiplicity(), 1);
  EXPECT_EQ(cp.total.saddles, 2u);
  EXPECT_TRUE(cp.morse_ok);
  for (double h : {0.03, 0.05, 0.08, 0.12}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(s.pm, c, with_spacing(s.pm, h));
    expect_valid(s.pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 2);
    // The plateau is seeded like a saddle, from the pole, whose ring shows
    // all four runs: without seeds it left no vertex in the output.
    EXPECT_EQ(output_valence_at(r, s.south()), 4);
  }
}

TEST(Saddle, LevelThroughVerticesAndAFlatDiagonalAtTheSaddle) {
  // u = x^2 - y^2 at the vertices of a grid whose diagonals all run along
  // x = y: u is exactly 0 along that diagonal (a plateau of flat edges through
  // the saddle, reaching the boundary at two corners) and at the vertices of
  // the other diagonal, which the zero level passes through.
  const auto g = shapes::grid(20, 20, 1.0, 1.0, false);
  const PreparedMesh pm = prepare_mesh(g.poly());
  VertexData<double> u(pm.mesh.num_vertices());
  for (Index v = 0; v < u.size(); ++v) {
    const int i = int(v % 21) - 10, j = int(v / 21) - 10;
    u[v] = double(i * i - j * j);
  }
  const CriticalPoints cp = classify_critical_points(pm.mesh, u);
  const CriticalSet* plateau = set_of(cp, 10 * 21 + 10);
  ASSERT_NE(plateau, nullptr);
  EXPECT_EQ(plateau->vertices.size(), 21u);
  EXPECT_EQ(plateau->kind, CriticalKind::Saddle);
  EXPECT_TRUE(plateau->on_boundary);
  EXPECT_TRUE(cp.morse_ok);
  for (double h : {0.03, 0.05, 0.08, 0.12}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh_with_field(pm, u, with_spacing(pm, h));
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 1);
    EXPECT_EQ(output_valence_at(r, 10 * 21 + 10), 4) << "the saddle plateau is seeded at its centre";
  }
}

// ---- constraint curves and flat regions -------------------------------------------

TEST(Saddle, MaximumCurveOnASphereIsDrawnByOutputEdges) {
  // An open meridian arc of 21 vertices at u = 1 and a point minimum opposite:
  // the arc is one maximal set, so no saddle (chi = 2 = 1 + 1).
  const Sphere s(30, 45);
  std::vector<Index> arc;
  for (int k = 5; k <= 25; ++k) arc.push_back(s.at(k, 0));
  VertexConstraints c{{s.at(15, 22)}, {0.0}};
  for (Index v : arc) c.vertices.push_back(v), c.values.push_back(1.0);
  const RemeshField f = solve_remesh_field(s.pm, c);
  const CriticalPoints cp = classify_critical_points(s.pm.mesh, f.u);
  const CriticalSet* top = set_of(cp, arc[0]);
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(top->vertices.size(), arc.size());
  EXPECT_EQ(top->kind, CriticalKind::Maximum);
  EXPECT_EQ(cp.total.saddles, 0u);
  for (double h : {0.03, 0.05, 0.08, 0.12}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(s.pm, c, with_spacing(s.pm, h));
    expect_valid(s.pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 2);
    EXPECT_NE(output_vertex_at(r, arc.front()), kInvalid);
    EXPECT_NE(output_vertex_at(r, arc.back()), kInvalid);
    EXPECT_NEAR(curve_coverage(s.pm, r, arc), 1.0, 1e-9);
  }
}

TEST(Saddle, MaximumCurveOnATorus) {
  // An arc of a third of the outer equator at u = 1 and a point minimum on the
  // inner equator opposite: chi = 0 = 1 + 1 - 2 saddles.
  const auto torus = shapes::torus(60, 24);
  const PreparedMesh pm = prepare_mesh(torus.poly());
  std::vector<Index> arc;
  for (int i = 0; i <= 20; ++i) arc.push_back(Index(i * 24));
  VertexConstraints c{{Index(40 * 24 + 12)}, {0.0}};
  for (Index v : arc) c.vertices.push_back(v), c.values.push_back(1.0);
  const RemeshField f = solve_remesh_field(pm, c);
  const CriticalPoints cp = classify_critical_points(pm.mesh, f.u);
  ASSERT_NE(set_of(cp, arc[0]), nullptr);
  EXPECT_EQ(set_of(cp, arc[0])->kind, CriticalKind::Maximum);
  EXPECT_EQ(cp.total.saddles, 2u);
  EXPECT_TRUE(cp.morse_ok);
  for (double h : {0.03, 0.05, 0.08}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(pm, c, with_spacing(pm, h));
    expect_valid(pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 0);
    EXPECT_NEAR(curve_coverage(pm, r, arc), 1.0, 1e-9);
    for (const CriticalSet& set : cp.sets) {
      if (set.kind == CriticalKind::Saddle) {
        EXPECT_EQ(output_valence_at(r, set.vertices[0]), 4);
      }
    }
  }
}

TEST(Saddle, CurveConstraintAtAMiddleValue) {
  // Poles at 0 and 1 and a meridian arc at 1/2: the arc crosses the levels the
  // poles alone would give, so it is a regular plateau (index 0): gradient
  // lines meet it from both sides.
  const Sphere s(30, 45);
  VertexConstraints c{{s.south(), s.north()}, {0.0, 1.0}};
  std::vector<Index> arc;
  for (int k = 8; k <= 22; ++k) arc.push_back(s.at(k, 0));
  for (Index v : arc) c.vertices.push_back(v), c.values.push_back(0.5);
  const RemeshField f = solve_remesh_field(s.pm, c);
  const CriticalPoints cp = classify_critical_points(s.pm.mesh, f.u);
  EXPECT_EQ(set_of(cp, arc[0]), nullptr) << "a regular plateau";
  EXPECT_EQ(cp.total.minima + cp.total.maxima, 2u);
  EXPECT_EQ(cp.total.saddles, 0u);
  // A latitude arc at 0.2 where the poles alone give about 0.8: a valley, so
  // a minimal set and one more saddle (chi = 2 = 2 + 1 - 1).
  VertexConstraints v{{s.south(), s.north()}, {0.0, 1.0}};
  std::vector<Index> valley;
  for (int i = 0; i <= 15; ++i) valley.push_back(s.at(24, i));
  for (Index x : valley) v.vertices.push_back(x), v.values.push_back(0.2);
  const RemeshField fv = solve_remesh_field(s.pm, v);
  const CriticalPoints cv = classify_critical_points(s.pm.mesh, fv.u);
  ASSERT_NE(set_of(cv, valley[0]), nullptr);
  EXPECT_EQ(set_of(cv, valley[0])->kind, CriticalKind::Minimum);
  EXPECT_EQ(cv.total.saddles, 1u);
  EXPECT_TRUE(cv.morse_ok);
  for (double h : {0.03, 0.05, 0.08, 0.12}) {
    SCOPED_TRACE("h " + std::to_string(h) + " D");
    const RemeshResult r = remesh(s.pm, c, with_spacing(s.pm, h));
    expect_valid(s.pm, r);
    EXPECT_EQ(r.check.euler_characteristic(), 2);
    const RemeshResult rv = remesh(s.pm, v, with_spacing(s.pm, h));
    expect_valid(s.pm, rv);
    EXPECT_EQ(rv.check.euler_characteristic(), 2);
    EXPECT_NEAR(curve_coverage(s.pm, rv, valley), 1.0, 1e-9) << "an extremal curve is drawn";
  }
}

TEST(Saddle, FlatRegions) {
  // A vertex and its whole ring at one value: a disk-shaped plateau, as a
  // maximum (with a point minimum) and at a middle value (between the poles).
  const Sphere s(30, 45);
  const Index centre = s.at(15, 0);
  std::vector<Index> patch{centre};
  s.pm.mesh.for_each_neighbour(centre, [&](Index w) { patch.push_back(w); });
  VertexConstraints top{{s.south()}, {0.0}}, mid{{s.south(), s.north()}, {0.0, 1.0}};
  for (Index v : patch) {
    top.vertices.push_back(v), top.values.push_back(1.0);
    mid.vertices.push_back(v), mid.values.push_back(0.5);
  }
  const CriticalPoints ct = classify_critical_points(s.pm.mesh, solve_remesh_field(s.pm, top).u);
  ASSERT_NE(set_of(ct, centre), nullptr);
  EXPECT_EQ(set_of(ct, centre)->vertices.size(), patch.size());
  EXPECT_EQ(set_of(ct, centre)->kind, CriticalKind::Maximum);
  EXPECT_TRUE(ct.morse_ok);
  for (const VertexConstraints* c : {&top, &mid})
    for (double h : {0.03, 0.05, 0.08, 0.12}) {
      SCOPED_TRACE("h " + std::to_string(h) + " D");
      const RemeshResult r = remesh(s.pm, *c, with_spacing(s.pm, h));
      expect_valid(s.pm, r);
      EXPECT_EQ(r.check.euler_characteristic(), 2);
    }
}
