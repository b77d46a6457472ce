#include "hquad/trace/proximity_grid.h"

#include <gtest/gtest.h>

#include <random>

using namespace hquad;

namespace {

struct Seg {
  Vec3 a, b, n;
  Index line;
};

// Both queries against a scan of every segment: random short segments (as
// traced lines leave) and a few long ones over many cells, queried with
// radii from far below the cell width (where most neighbour cells are
// skipped by their distance) to twice it, near and away from the origin.
TEST(ProximityGrid, QueriesMatchAScanOverAllSegments) {
  for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(-37.5, 12.25, 3.0)}) {
    const double cell = 0.1;
    // One level, and levels from 4 cells down to a quarter of one (queries
    // of every radius below then scan a level of their own).
    ProximityGrid grid(cell), levels(4 * cell, cell / 8);
    ASSERT_EQ(levels.num_levels(), 5u);
    std::vector<Seg> segs;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> box(-1.0, 1.0), small(-0.03, 0.03);
    for (Index i = 0; i < 600; ++i) {
      const Vec3 a = shift + Vec3(box(rng), box(rng), box(rng));
      const Vec3 b = i % 50 == 0 ? Vec3(shift + Vec3(box(rng), box(rng), box(rng)))
                                 : Vec3(a + Vec3(small(rng), small(rng), small(rng)));
      const Vec3 n = i % 7 == 0 ? Vec3(0, 0, -1) : Vec3(0, 0, 1);
      segs.push_back({a, b, n, i / 10});
      grid.add_segment(a, b, n, i / 10);
      levels.add_segment(a, b, n, i / 10);
    }
    ASSERT_EQ(grid.num_segments(), segs.size());
    int hits = 0, misses = 0;
    for (int q = 0; q < 3000; ++q) {
      const Vec3 p = shift + Vec3(box(rng), box(rng), box(rng));
      const double radius = cell * (q % 4 == 0 ? 0.05 : q % 4 == 1 ? 0.3 : q % 4 == 2 ? 0.9 : 2.0);
      const Index ignore = q % 3 == 0 ? Index(q % 60) : kInvalid;
      const Vec3 normal(0, 0, 1);
      double best = radius;
      for (const Seg& s : segs)
        if (s.line != ignore && s.n.dot(normal) >= -0.3) best = std::min(best, point_segment_distance(p, s.a, s.b));
      EXPECT_EQ(grid.nearest(p, normal, radius, ignore), best) << "query " << q;
      EXPECT_EQ(grid.any_within(p, normal, radius, ignore), best < radius) << "query " << q;
      EXPECT_EQ(levels.nearest(p, normal, radius, ignore), best) << "query " << q;
      EXPECT_EQ(levels.any_within(p, normal, radius, ignore), best < radius) << "query " << q;
      (best < radius ? hits : misses)++;
    }
    // Both answers occur often, so the test sees both.
    EXPECT_GT(hits, 300);
    EXPECT_GT(misses, 300);
  }
}

// Where segments are dense (lines 0.002 apart in a corner) and the coarsest
// cells are 0.5 wide, a query of radius 0.001 there scans cells of its own
// size in a grid of levels, not cells holding some 250 lines.
TEST(ProximityGrid, SmallQueriesAmongDenseSegmentsMeasureFewOfThem) {
  ProximityGrid one(0.5), levels(0.5, 0.001);
  for (ProximityGrid* g : {&one, &levels}) {
    Index line = 0;
    for (int i = 0; i < 250; ++i, ++line)
      for (int k = 0; k < 100; ++k)  // dense lines along x, y = 0.002 i + 0.001
        g->add_segment(Vec3(0.005 * k, 0.002 * i + 0.001, 0), Vec3(0.005 * (k + 1), 0.002 * i + 0.001, 0),
                       Vec3(0, 0, 1), line);
    for (int i = 0; i < 10; ++i, ++line)  // coarse lines 0.5 apart
      g->add_segment(Vec3(0, 0.5 * i + 0.6, 0), Vec3(5, 0.5 * i + 0.6, 0), Vec3(0, 0, 1), line);
  }
  ProximityQueryCounts c_one, c_levels;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.0, 0.5);
  std::uniform_int_distribution<int> row(0, 248);
  for (int q = 0; q < 200; ++q) {
    // Between two dense lines, 0.001 from both: no segment within 0.0009.
    const Vec3 p(x(rng), 0.002 * row(rng) + 0.002, 0);
    EXPECT_FALSE(one.any_within(p, Vec3(0, 0, 1), 0.0009, kInvalid, &c_one));
    EXPECT_FALSE(levels.any_within(p, Vec3(0, 0, 1), 0.0009, kInvalid, &c_levels));
  }
  EXPECT_EQ(c_one.queries, 200u);
  EXPECT_EQ(c_levels.queries, 200u);
  // One level: every segment of the 0.5-wide cell around the point.
  EXPECT_GT(c_one.segments, 200u * 1000);
  // Levels down to 0.001: cells 0.00195 wide hold pieces of one dense line.
  EXPECT_LT(c_levels.segments, 200u * 12);
}

TEST(ProximityGrid, EmptyGridFindsNothing) {
  const ProximityGrid grid(0.5);
  EXPECT_FALSE(grid.any_within(Vec3::Zero(), Vec3(0, 0, 1), 1.0));
  EXPECT_EQ(grid.nearest(Vec3::Zero(), Vec3(0, 0, 1), 1.0), 1.0);
}

}  // namespace
