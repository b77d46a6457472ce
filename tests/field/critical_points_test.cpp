#include "hquad/field/critical_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "hquad/field/harmonic.h"
#include "shapes.h"

using namespace hquad;

namespace {

Index count_kind(const CriticalPoints& cp, CriticalKind k) {
  Index n = 0;
  for (const CriticalSet& s : cp.sets) n += s.kind == k;
  return n;
}

void expect_no_critical_points(const CriticalPoints& cp) {
  EXPECT_EQ(count_kind(cp, CriticalKind::Minimum), 0u);
  EXPECT_EQ(count_kind(cp, CriticalKind::Maximum), 0u);
  EXPECT_EQ(count_kind(cp, CriticalKind::Saddle), 0u);
  EXPECT_TRUE(cp.morse_ok);
}

// The doubled Morse relation, spelled out from the reported counts.
void expect_doubled_relation(const TriMesh& m, const CriticalPoints& cp) {
  EXPECT_TRUE(cp.morse_ok);
  for (Index c = 0; c < m.num_components(); ++c) {
    const CriticalCounts& k = cp.components[c];
    const long lhs = 2 * (long(k.minima) - long(k.saddles) + long(k.maxima)) +
                     (long(k.boundary_minima) - long(k.boundary_saddles) + long(k.boundary_maxima));
    EXPECT_EQ(lhs, 2 * m.components()[c].euler_characteristic) << "component " << c;
  }
}

// Triangular lattice of (n+1)^2 points, unit edges; vertex (i, j) = j*(n+1)+i.
shapes::Shape triangular_lattice(int n) {
  shapes::Shape s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s.positions.emplace_back(i + 0.5 * j, 0.5 * std::sqrt(3.0) * j, 0.0);
  auto id = [&](int i, int j) { return Index(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      s.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

}  // namespace

TEST(CriticalPoints, TorusWithTwoLoopConstraintsHasNone) {
  const int n_major = 40, n_minor = 16;
  const TriMesh m = shapes::torus(n_major, n_minor).mesh();
  VertexConstraints c;
  for (int j = 0; j < n_minor; ++j) {
    c.vertices.push_back(Index(j));  // ring i = 0
    c.values.push_back(0.0);
    c.vertices.push_back(Index(13 * n_minor + j));  // ring i = 13
    c.values.push_back(1.0);
  }
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    HarmonicOptions o;
    o.weights = w;
    const CriticalPoints cp = classify_critical_points(m, solve_harmonic(m, c, o));
    expect_no_critical_points(cp);
    // The loops are extremal plateaus of index 0.
    ASSERT_EQ(cp.sets.size(), 2u);
    EXPECT_EQ(cp.sets[0].vertices.size(), std::size_t(n_minor));
    EXPECT_TRUE(cp.sets[0].lower_link_empty);
    EXPECT_TRUE(cp.sets[1].upper_link_empty);
    EXPECT_EQ(cp.vertex_kind[0], CriticalKind::Regular);
  }
}

TEST(CriticalPoints, CylinderWithBoundaryLoopsHasNone) {
  const TriMesh m = shapes::cylinder(20, 12).mesh();
  VertexConstraints c;
  for (Index i = 0; i < 20; ++i) {
    c.vertices.push_back(i);
    c.values.push_back(0.0);
    c.vertices.push_back(12 * 20 + i);
    c.values.push_back(1.0);
  }
  const CriticalPoints cp = classify_critical_points(m, solve_harmonic(m, c));
  expect_no_critical_points(cp);
  EXPECT_EQ(cp.total.boundary_minima + cp.total.boundary_maxima + cp.total.boundary_saddles, 0u);
}

TEST(CriticalPoints, OpenCurveConstraintIsOneMinimum) {
  const int n_lat = 20, n_lon = 24;
  const TriMesh m = shapes::uv_sphere(n_lat, n_lon).mesh();
  VertexConstraints c;
  for (int k = 3; k <= 12; ++k) {  // a meridian arc: consecutive rings at longitude 0 share edges
    c.vertices.push_back(Index(1 + (k - 1) * n_lon));
    c.values.push_back(0.0);
  }
  c.vertices.push_back(m.num_vertices() - 1);
  c.values.push_back(1.0);
  const CriticalPoints cp = classify_critical_points(m, solve_harmonic(m, c));
  EXPECT_EQ(cp.total.minima, 1u);
  EXPECT_EQ(cp.total.maxima, 1u);
  EXPECT_EQ(cp.total.saddles, 0u);
  EXPECT_TRUE(cp.morse_ok);
  const CriticalSet& curve = cp.sets[cp.vertex_set[c.vertices[0]]];
  EXPECT_EQ(curve.kind, CriticalKind::Minimum);
  EXPECT_EQ(curve.vertices.size(), 10u);
  for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k) EXPECT_EQ(cp.vertex_kind[c.vertices[k]], CriticalKind::Minimum);
}

TEST(CriticalPoints, MorseCountGenusZero) {
  const TriMesh m = shapes::icosphere(3).mesh();
  {
    const CriticalPoints cp = classify_critical_points(m, solve_harmonic(m, {{0, 3, 9}, {0.0, 0.0, 1.0}}));
    EXPECT_EQ(cp.total.minima, 2u);
    EXPECT_EQ(cp.total.maxima, 1u);
    EXPECT_EQ(cp.total.saddles, 1u);
    EXPECT_TRUE(cp.morse_ok);
  }
  {
    const CriticalPoints cp =
        classify_critical_points(m, solve_harmonic(m, {{0, 3, 9, 100, 400}, {0.0, 0.0, 1.0, 1.0, 1.0}}));
    EXPECT_EQ(cp.total.minima, 2u);
    EXPECT_EQ(cp.total.maxima, 3u);
    EXPECT_EQ(cp.total.saddles, 3u);
    EXPECT_TRUE(cp.morse_ok);
  }
}

TEST(CriticalPoints, MorseCountGenusOneAndTwo) {
  for (LaplacianWeights w : {LaplacianWeights::Cotan, LaplacianWeights::MeanValue}) {
    HarmonicOptions o;
    o.weights = w;
    const TriMesh t = shapes::torus(36, 18).mesh();
    const CriticalPoints ct = classify_critical_points(t, solve_harmonic(t, {{0, 18 * 18 + 5}, {0.0, 1.0}}, o));
    EXPECT_EQ(ct.total.minima, 1u);
    EXPECT_EQ(ct.total.maxima, 1u);
    EXPECT_EQ(ct.total.saddles, 2u);
    EXPECT_TRUE(ct.morse_ok);

    const TriMesh g = shapes::slab_with_holes(2, 3).mesh();
    ASSERT_EQ(g.components()[0].genus, 2);
    const CriticalPoints cg = classify_critical_points(g, solve_harmonic(g, {{0, g.num_vertices() - 1}, {0.0, 1.0}}, o));
    EXPECT_EQ(cg.total.minima, 1u);
    EXPECT_EQ(cg.total.maxima, 1u);
    EXPECT_EQ(cg.total.saddles, 4u);
    EXPECT_TRUE(cg.morse_ok);
  }
}

TEST(CriticalPoints, BoundaryMeshesSatisfyTheDoubledRelation) {
  const TriMesh g = shapes::grid(30, 24).mesh();
  const Index a = 12 * 31 + 8, b = 12 * 31 + 22;
  const CriticalPoints cg = classify_critical_points(g, solve_harmonic(g, {{a, b}, {0.0, 1.0}}));
  EXPECT_EQ(cg.total.minima, 1u);
  EXPECT_EQ(cg.total.maxima, 1u);
  EXPECT_EQ(cg.total.saddles, 0u);
  expect_doubled_relation(g, cg);

  const TriMesh c = shapes::cylinder(24, 16).mesh();
  const CriticalPoints cc = classify_critical_points(c, solve_harmonic(c, {{5 * 24 + 3, 11 * 24 + 15}, {0.0, 1.0}}));
  EXPECT_EQ(cc.total.minima, 1u);
  EXPECT_EQ(cc.total.maxima, 1u);
  expect_doubled_relation(c, cc);

  // u = x on a grid: every column is a plateau; the left and right sides are
  // one boundary minimum and one boundary maximum, everything else is regular.
  VertexData<double> u(g.num_vertices());
  for (Index v = 0; v < g.num_vertices(); ++v) u[v] = g.position(v).x();
  const CriticalPoints cx = classify_critical_points(g, u);
  EXPECT_EQ(cx.total.boundary_minima, 1u);
  EXPECT_EQ(cx.total.boundary_maxima, 1u);
  EXPECT_EQ(cx.total.boundary_saddles + cx.total.minima + cx.total.maxima + cx.total.saddles, 0u);
  EXPECT_EQ(cx.sets[cx.vertex_set[0]].vertices.size(), 25u);
  expect_doubled_relation(g, cx);
}

TEST(CriticalPoints, MonkeySaddleHasMultiplityTwo) {
  // Hexagonal fan: the ring alternates +, -, +, -, +, - around the centre.
  shapes::Shape fan;
  fan.positions.emplace_back(0, 0, 0);
  for (int k = 0; k < 6; ++k) fan.positions.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0);
  for (Index k = 0; k < 6; ++k) fan.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  const TriMesh m = fan.mesh();
  const CriticalPoints cp = classify_critical_points(m, {0.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0});
  ASSERT_NE(cp.vertex_set[0], kInvalid);
  const CriticalSet& s = cp.sets[cp.vertex_set[0]];
  EXPECT_EQ(s.kind, CriticalKind::Saddle);
  EXPECT_EQ(s.multiplicity(), 2);
  EXPECT_EQ(s.index_doubled, -4);
  EXPECT_EQ(cp.total.saddles, 2u);
  expect_doubled_relation(m, cp);

  // u = Re(z^3) on a triangular lattice, centred at a lattice vertex.
  const int n = 12;
  const TriMesh L = triangular_lattice(n).mesh();
  const Index centre = Index((n / 2) * (n + 1) + n / 2);
  VertexData<double> u(L.num_vertices());
  for (Index v = 0; v < L.num_vertices(); ++v) {
    const Vec3 d = L.position(v) - L.position(centre);
    u[v] = d.x() * d.x() * d.x() - 3 * d.x() * d.y() * d.y();
  }
  const CriticalPoints cl = classify_critical_points(L, u);
  ASSERT_NE(cl.vertex_set[centre], kInvalid);
  EXPECT_EQ(cl.sets[cl.vertex_set[centre]].kind, CriticalKind::Saddle);
  EXPECT_EQ(cl.sets[cl.vertex_set[centre]].multiplicity(), 2);
  EXPECT_EQ(cl.total.saddles, 2u);
  EXPECT_EQ(cl.total.minima + cl.total.maxima, 0u);
  expect_doubled_relation(L, cl);
}

TEST(CriticalPoints, ExactIdentityForArbitraryFieldsWithPlateaus) {
  // Random fields quantised to a few levels make large, oddly shaped plateaus
  // (non-manifold links, holes); the doubled Morse relation must still hold.
  std::mt19937 rng(42);
  const std::vector<shapes::Shape> family = {shapes::icosphere(2), shapes::torus(20, 10), shapes::slab_with_holes(2, 2),
                                             shapes::grid(12, 9), shapes::cylinder(10, 6)};
  for (const shapes::Shape& s : family) {
    const TriMesh m = s.mesh();
    for (int levels : {2, 3, 5, 1000000}) {
      std::uniform_int_distribution<int> d(0, levels - 1);
      VertexData<double> u(m.num_vertices());
      for (double& x : u) x = d(rng);
      const CriticalPoints cp = classify_critical_points(m, u);
      expect_doubled_relation(m, cp);
      for (Index v = 0; v < m.num_vertices(); ++v)
        if (cp.vertex_set[v] != kInvalid) {
          EXPECT_EQ(cp.sets[cp.vertex_set[v]].value, u[v]);
        }
    }
  }
}

TEST(CriticalPoints, ZeroAreaFacesAndFacelessVertices) {
  shapes::Shape s{{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {1, 0, 0}, {1, 0, 0}, {7, 7, 7}},
                  {{0, 4, 3}, {4, 2, 3}, {4, 1, 2}, {0, 5, 4}}};
  const TriMesh m = s.mesh();
  for (const VertexData<double>& u : {VertexData<double>{0, 2, 2, 0, 1, 1, 0}, VertexData<double>{0, 2, 2, 0, 1, 5, 3},
                                      VertexData<double>{1, 1, 1, 1, 1, 1, 1}}) {
    const CriticalPoints cp = classify_critical_points(m, u);
    expect_doubled_relation(m, cp);
    EXPECT_EQ(cp.vertex_kind[6], CriticalKind::Regular);
    EXPECT_EQ(cp.vertex_set[6], kInvalid);
  }
}

namespace {

// The brief's definition, evaluated by brute force from its parts: index(P) =
// chi(P) - chi(L-(P)), doubled across the boundary. Returns the doubled index
// and whether P's link is "nice" (every link vertex on at most two link edges,
// no link edge opposite P in both of its faces).
struct LinkIndex {
  int index_doubled;
  bool nice;
};

LinkIndex link_formula(const TriMesh& m, const VertexData<double>& u, const std::vector<Index>& plateau) {
  const Index nv = m.num_vertices();
  std::vector<char> in(nv, 0);
  for (Index v : plateau) in[v] = 1;
  const double c = u[plateau[0]];
  auto boundary_edge = [&](Index a, Index b) {
    bool found = false;
    for (Index h = 0; h < m.num_halfedges(); ++h)
      if (m.is_boundary_halfedge(h) && ((m.from(h) == a && m.to(h) == b) || (m.from(h) == b && m.to(h) == a)))
        found = true;
    return found;
  };
  long chiP = 0, chiPb = 0;
  bool touches = false;
  for (Index v : plateau) {
    ++chiP;
    if (m.is_boundary_vertex(v)) {
      ++chiPb;
      touches = true;
    }
  }
  std::map<std::pair<Index, Index>, int> link_edges;  // edge -> faces it is opposite P in
  std::set<Index> link_vertices;
  for (Index h = 0; h < m.num_halfedges(); ++h) {  // edges of P, each once
    const Index a = m.from(h), b = m.to(h);
    if (in[a] && in[b] && (m.is_boundary_halfedge(h) || a < b)) {
      --chiP;
      if (m.is_boundary_halfedge(h)) --chiPb;
    }
  }
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const int k = in[t[0]] + in[t[1]] + in[t[2]];
    if (k == 3) ++chiP;
    if (k == 0) continue;
    for (int i = 0; i < 3; ++i)
      if (!in[t[i]]) link_vertices.insert(t[i]);
    if (k == 1)
      for (int i = 0; i < 3; ++i)
        if (in[t[i]]) ++link_edges[std::minmax(t[(i + 1) % 3], t[(i + 2) % 3])];
  }
  bool nice = true;
  std::map<Index, int> degree;
  for (const auto& [e, faces] : link_edges) {
    if (faces > 1) nice = false;
    ++degree[e.first];
    ++degree[e.second];
  }
  for (const auto& [v, d] : degree)
    if (d > 2) nice = false;
  // Doubling glues L to its mirror only where P meets the boundary: a link
  // vertex on the boundary must hang off P by a boundary edge, and no link
  // edge may lie in the boundary; otherwise the formula's "L- intersected with
  // the boundary" glues points the doubled surface keeps apart (e.g. the
  // vertex next to a corner, whose ring touches the other side's boundary).
  for (Index w : link_vertices)
    if (m.is_boundary_vertex(w)) {
      bool hangs = false;
      for (Index p : plateau) hangs = hangs || boundary_edge(p, w);
      if (!hangs) nice = false;
    }
  for (const auto& [e, faces] : link_edges)
    if (boundary_edge(e.first, e.second)) nice = false;
  long chiL = 0, chiLb = 0;
  for (Index w : link_vertices)
    if (u[w] < c) {
      ++chiL;
      if (m.is_boundary_vertex(w)) ++chiLb;
    }
  for (const auto& [e, faces] : link_edges)
    if (u[e.first] < c && u[e.second] < c) {
      --chiL;
      if (boundary_edge(e.first, e.second)) --chiLb;
    }
  const long d = touches ? (2 * chiP - chiPb) - (2 * chiL - chiLb) : 2 * (chiP - chiL);
  return {int(d), nice};
}

}  // namespace

TEST(CriticalPoints, LowerStarIndexEqualsTheLinkFormula) {
  std::mt19937 rng(7);
  int compared = 0, nice_mismatches = 0, other_mismatches = 0, not_nice = 0;
  for (const shapes::Shape& s : {shapes::icosphere(1), shapes::torus(10, 6), shapes::grid(7, 6), shapes::cylinder(8, 4)}) {
    const TriMesh m = s.mesh();
    for (int levels : {2, 3, 4, 8, 1000000}) {
      std::uniform_int_distribution<int> d(0, levels - 1);
      VertexData<double> u(m.num_vertices());
      for (double& x : u) x = d(rng);
      const CriticalPoints cp = classify_critical_points(m, u);
      // Plateaus by flood fill over flat edges.
      std::vector<char> seen(m.num_vertices(), 0);
      for (Index v0 = 0; v0 < m.num_vertices(); ++v0) {
        if (seen[v0]) continue;
        std::vector<Index> plateau = {v0}, stack = {v0};
        seen[v0] = 1;
        while (!stack.empty()) {
          const Index v = stack.back();
          stack.pop_back();
          for (Index h = 0; h < m.num_halfedges(); ++h) {
            Index w = kInvalid;
            if (m.from(h) == v) w = m.to(h);
            if (m.to(h) == v) w = m.from(h);
            if (w != kInvalid && !seen[w] && u[w] == u[v]) {
              seen[w] = 1;
              plateau.push_back(w);
              stack.push_back(w);
            }
          }
        }
        const LinkIndex ref = link_formula(m, u, plateau);
        const Index set = cp.vertex_set[v0];
        const int ours = set == kInvalid ? 0 : cp.sets[set].index_doubled;
        ++compared;
        if (!ref.nice) ++not_nice;
        if (ours != ref.index_doubled) ++(ref.nice ? nice_mismatches : other_mismatches);
      }
    }
  }
  EXPECT_EQ(nice_mismatches, 0);
  EXPECT_GT(compared, 400);
  EXPECT_GT(not_nice, 0);  // the random fields do reach non-manifold links
  RecordProperty("non_nice_mismatches", other_mismatches);
}
