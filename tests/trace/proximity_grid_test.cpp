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
    ProximityGrid grid(cell);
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
      (best < radius ? hits : misses)++;
    }
    // Both answers occur often, so the test sees both.
    EXPECT_GT(hits, 300);
    EXPECT_GT(misses, 300);
  }
}

TEST(ProximityGrid, EmptyGridFindsNothing) {
  const ProximityGrid grid(0.5);
  EXPECT_FALSE(grid.any_within(Vec3::Zero(), Vec3(0, 0, 1), 1.0));
  EXPECT_EQ(grid.nearest(Vec3::Zero(), Vec3(0, 0, 1), 1.0), 1.0);
}

}  // namespace
