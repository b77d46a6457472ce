// A user's sizing field (RemeshOptions::sizing): the output's local edge
// length follows it, a jump in it gives a clean transition, and a constant
// field changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "hquad/errors.h"
#include "hquad/postprocess/repair_faces.h"
#include "hquad/remesh.h"
#include "hquad/remesh_spacing.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

constexpr int kAround = 96, kAlong = 180;
constexpr double kLength = 12.0;

// An open tube along z (radius 1, z in [0, 12]) with u = 0 on its bottom
// ring and 1 on its top ring: gradient lines run along it, isolines round it,
// and no critical point adds its own finer spacing.
struct Tube {
  PreparedMesh pm = prepare_mesh(shapes::cylinder(kAround, kAlong, 1.0, kLength).poly());
  VertexConstraints ends() const {
    VertexConstraints c;
    for (Index j = 0; j < kAround; ++j) {
      c.vertices.push_back(j);
      c.values.push_back(0.0);
      c.vertices.push_back(Index(kAlong * kAround + j));
      c.values.push_back(1.0);
    }
    return c;
  }
  double z_of(Index v) const { return pm.mesh.position(v).z() + pm.mesh.origin().z(); }
  VertexData<double> sizing(const std::function<double(double)>& h) const {
    VertexData<double> s(pm.mesh.num_vertices());
    for (Index v = 0; v < s.size(); ++v) s[v] = h(z_of(v));
    return s;
  }
};

// Mean output edge length and mean requested h (at the edge's midpoint) in
// each tenth of the tube's length.
struct Tenths {
  std::vector<double> length = std::vector<double>(10, 0.0), wanted = std::vector<double>(10, 0.0);
  std::vector<int> edges = std::vector<int>(10, 0);
};
Tenths edge_lengths_by_tenth(const PolyMesh& mesh, const std::function<double(double)>& h) {
  Tenths t;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Index n = mesh.face_size(f);
    for (Index k = 0; k < n; ++k) {
      const Index a = mesh.face(f)[k], b = mesh.face(f)[(k + 1) % n];
      const Vec3 pa = mesh.positions[a], pb = mesh.positions[b];
      const double z = 0.5 * (pa.z() + pb.z());
      const int bin = std::clamp(int(z / kLength * 10.0), 0, 9);
      t.length[bin] += (pa - pb).norm();
      t.wanted[bin] += h(z);
      ++t.edges[bin];
    }
  }
  return t;
}

std::size_t folded_faces(const PreparedMesh& pm, const PolyMesh& mesh) {
  return find_face_defects(pm.mesh, mesh).inverted.size();
}

}  // namespace

// h grows by a factor 4 from one end to the other (geometrically, so every
// tenth asks 15% more than the one before): each tenth's mean edge length is
// within 25% of the h asked there.
TEST(Sizing, EdgeLengthFollowsAFieldVaryingFourfold) {
  const Tube tube;
  const auto h = [](double z) { return 0.12 * std::pow(4.0, z / kLength); };
  RemeshOptions o;
  o.alpha = 0;  // the field alone (alpha's eq. 13 would make the curved tube finer)
  o.target_vertices = 0;
  o.sizing = tube.sizing(h);
  const RemeshResult r = remesh(tube.pm, tube.ends(), o);
  expect_valid(tube.pm, r);
  const Tenths t = edge_lengths_by_tenth(r.mesh, h);
  for (int k = 0; k < 10; ++k) {
    ASSERT_GT(t.edges[k], 0) << "tenth " << k;
    const double got = t.length[k] / t.edges[k], want = t.wanted[k] / t.edges[k];
    EXPECT_NEAR(got / want, 1.0, 0.25) << "tenth " << k << ": mean edge " << got << ", asked " << want;
  }
  EXPECT_EQ(folded_faces(tube.pm, r.mesh), 0u);
}

// The same field scaled to a target count keeps its ratios: the coarse end's
// edges stay about 4 times the fine end's.
TEST(Sizing, TargetCountScalesTheFieldKeepingItsRatios) {
  const Tube tube;
  const auto h = [](double z) { return 0.12 * std::pow(4.0, z / kLength); };
  RemeshOptions o;
  o.alpha = 0;
  o.target_vertices = 3000;
  o.sizing = tube.sizing(h);
  const RemeshResult r = remesh(tube.pm, tube.ends(), o);
  expect_valid(tube.pm, r);
  EXPECT_NEAR(double(r.mesh.num_vertices()), 3000.0, 300.0);
  // Each tenth's ratio of mean edge to asked h, against their median (the
  // field's scale): within 25% everywhere.
  const Tenths t = edge_lengths_by_tenth(r.mesh, h);
  std::vector<double> ratio(10);
  for (int k = 0; k < 10; ++k) ratio[k] = (t.length[k] / t.edges[k]) / (t.wanted[k] / t.edges[k]);
  std::vector<double> sorted = ratio;
  std::sort(sorted.begin(), sorted.end());
  const double scale = 0.5 * (sorted[4] + sorted[5]);
  for (int k = 0; k < 10; ++k)
    EXPECT_NEAR(ratio[k] / scale, 1.0, 0.25) << "tenth " << k << " (scale " << scale << ")";
}

// h jumps from 0.12 to 0.36 in the middle: the gradient lines that the
// coarse half has no room for stop there (T-junction ends), nothing folds,
// and each side keeps its own spacing.
TEST(Sizing, AJumpGivesStoppedLinesAndNoFoldedFaces) {
  const Tube tube;
  const auto h = [](double z) { return z < 0.5 * kLength ? 0.12 : 0.36; };
  RemeshOptions o;
  o.alpha = 0;
  o.target_vertices = 0;
  o.sizing = tube.sizing(h);
  const RemeshResult r = remesh(tube.pm, tube.ends(), o);
  expect_valid(tube.pm, r);
  EXPECT_EQ(folded_faces(tube.pm, r.mesh), 0u);
  // Ends of stopped lines per unit of length, within 1 of the jump and
  // elsewhere (away from the boundary rings, where every line's end is a
  // straight boundary vertex).
  double at_jump = 0, elsewhere = 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
    if (!r.straight_vertices[v]) continue;
    const double z = r.mesh.positions[v].z();
    if (z < 0.5 || z > kLength - 0.5) continue;
    (std::abs(z - 0.5 * kLength) < 1.0 ? at_jump : elsewhere) += 1;
  }
  // Round the tube about 52 lines below the jump and 17 above it: most of
  // the difference stops there.
  EXPECT_GE(at_jump, 25);
  EXPECT_GE(at_jump / 2.0, 3.0 * elsewhere / (kLength - 3.0))
      << at_jump << " at the jump, " << elsewhere << " elsewhere";
  const Tenths t = edge_lengths_by_tenth(r.mesh, h);
  for (int k : {0, 1, 2, 3, 6, 7, 8, 9}) {
    const double got = t.length[k] / t.edges[k], want = t.wanted[k] / t.edges[k];
    EXPECT_NEAR(got / want, 1.0, 0.25) << "tenth " << k << ": mean edge " << got << ", asked " << want;
  }
}

// A constant field scaled to the default target is the default run, to the
// bit: its factors are exactly 1 and h comes from the count as before.
TEST(Sizing, ConstantFieldWithTargetIsTheDefaultRun) {
  const Tube tube;
  RemeshOptions plain;
  plain.target_vertices = 1500;
  RemeshOptions sized = plain;
  sized.sizing.assign(tube.pm.mesh.num_vertices(), 0.37);
  const RemeshResult a = remesh(tube.pm, tube.ends(), plain), b = remesh(tube.pm, tube.ends(), sized);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.face_vertices, b.mesh.face_vertices);
  double reference = 0;
  const std::vector<double> f = remesh_detail::sizing_factors(tube.pm.mesh, sized.sizing, &reference);
  EXPECT_EQ(reference, 0.37);
  for (double x : f) ASSERT_EQ(x, 1.0);
}

TEST(Sizing, BadFieldsAreOptionErrors) {
  const Tube tube;
  RemeshOptions o;
  o.sizing.assign(tube.pm.mesh.num_vertices() - 1, 0.2);
  EXPECT_THROW(remesh(tube.pm, tube.ends(), o), OptionError);
  o.sizing.assign(tube.pm.mesh.num_vertices(), 0.2);
  o.sizing[7] = 0;
  EXPECT_THROW(remesh(tube.pm, tube.ends(), o), OptionError);
  o.sizing[7] = std::nan("");
  EXPECT_THROW(remesh(tube.pm, tube.ends(), o), OptionError);
  o.sizing[7] = 0.2;
  o.spacing = 0.2;
  EXPECT_THROW(remesh(tube.pm, tube.ends(), o), OptionError);
}
