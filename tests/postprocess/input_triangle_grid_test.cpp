#include "hquad/postprocess/input_triangle_grid.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "hquad/mesh/closest_point.h"
#include "../shapes.h"

using namespace hquad;

namespace {

double distance_to(const TriMesh& m, Index f, const Vec3& p) {
  const auto& t = m.triangle(f);
  const Vec3 &a = m.position(t[0]), &b = m.position(t[1]), &c = m.position(t[2]);
  const Vec3 w = closest_point_on_triangle(p, a, b, c);
  return (w[0] * a + w[1] * b + w[2] * c - p).norm();
}

// The grid's answer against a scan of every triangle, for points on the
// surface (bound 0, as for an output vertex), near it (as face centres of an
// output are) and farther, with bounds that hold: the distance to a known
// surface point, and three times that.
void expect_matches_scan(const TriMesh& m, unsigned seed) {
  const InputTriangleGrid grid(m);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<Index> face(0, m.num_faces() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-1.0, 1.0);
  for (int q = 0; q < 400; ++q) {
    const Index f0 = face(rng);
    const auto& t = m.triangle(f0);
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const double reach = q % 5 == 0 ? 0.0 : q % 4 == 0 ? 2.0 * grid.cell_size() : 0.2 * grid.cell_size();
    const Vec3 on = m.position(t[0]) + u * (m.position(t[1]) - m.position(t[0])) +
                    v * (m.position(t[2]) - m.position(t[0]));
    const Vec3 p = on + reach * Vec3(offset(rng), offset(rng), offset(rng));
    const double known = (p - on).norm();
    double best = std::numeric_limits<double>::infinity();
    for (Index f = 0; f < m.num_faces(); ++f) best = std::min(best, distance_to(m, f, p));
    for (double bound : {known, 3.0 * known}) {
      std::vector<Index> ties;
      const Index got = grid.closest(p, bound, &ties);
      ASSERT_NE(got, kInvalid);
      EXPECT_EQ(distance_to(m, got, p), best) << "query " << q;
      EXPECT_EQ(grid.closest(p, bound), got) << "the ties change nothing";
      ASSERT_FALSE(ties.empty());
      EXPECT_NE(std::find(ties.begin(), ties.end(), got), ties.end());
      for (Index f : ties) EXPECT_LE(distance_to(m, f, p), best * (1 + 1e-9) + 1e-12 * grid.cell_size());
    }
  }
}

TEST(InputTriangleGrid, ClosestMatchesAScanOverAllTriangles) {
  expect_matches_scan(shapes::torus(40, 20).mesh(), 1);
  expect_matches_scan(shapes::icosphere(3).mesh(), 2);
  expect_matches_scan(shapes::perturbed(shapes::box(6), 0.05, 3).mesh(), 3);
}

TEST(InputTriangleGrid, TrianglesManyCellsWideAreFoundEverywhere) {
  // One large triangle over a fine grid: the mean edge (and so the cell) is
  // far below its size, so it is registered in every cell its box reaches.
  shapes::Shape s = shapes::grid(30, 30, 1.0, 1.0);
  const Index base = Index(s.positions.size());
  s.positions.insert(s.positions.end(), {Vec3(-0.5, -0.5, 0.5), Vec3(2.0, -0.5, 0.5), Vec3(-0.5, 2.0, 0.5)});
  s.triangles.push_back({base, base + 1, base + 2});
  const TriMesh m = s.mesh();
  const InputTriangleGrid grid(m);
  ASSERT_LT(grid.cell_size(), 0.1);
  const Index big = m.num_faces() - 1;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p = m.position(base) + Vec3(0.5 + 0.7 * unit(rng), 0.5 + 0.7 * unit(rng), -0.05);
    EXPECT_EQ(grid.closest(p, 0.05), big) << "query " << q;
  }
  expect_matches_scan(m, 4);
}

TEST(InputTriangleGrid, NearVertexEveryTouchingTriangleIsATie) {
  // Above an interior vertex of a flat grid, every triangle around it is at
  // the same distance: all of them are ties, and the same one is returned
  // however often the grid is asked or rebuilt.
  const TriMesh m = shapes::grid(10, 10, 1.0, 1.0).mesh();
  const Vec3 p = m.position(5 * 11 + 5) + Vec3(0, 0, 0.01);
  const InputTriangleGrid a(m), b(m);
  std::vector<Index> ties;
  const Index got = a.closest(p, 0.0, &ties);
  EXPECT_EQ(b.closest(p, 0.0), got);
  EXPECT_GE(ties.size(), 4u);
  for (Index f : ties) EXPECT_NEAR(distance_to(m, f, p), 0.01, 1e-12);
}

TEST(InputTriangleGrid, EmptyMeshHasNoClosestTriangle) {
  const TriMesh m;
  const InputTriangleGrid grid(m);
  EXPECT_EQ(grid.closest(Vec3::Zero(), 1.0), kInvalid);
}

}  // namespace
