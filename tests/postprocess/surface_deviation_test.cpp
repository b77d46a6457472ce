#include "hquad/postprocess/surface_deviation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hquad/mesh/prepare.h"
#include "shapes.h"

using namespace hquad;

namespace {

PolyMesh scaled(PolyMesh m, double s) {
  for (Vec3& p : m.positions) p *= s;
  return m;
}

}  // namespace

TEST(SurfaceDeviation, SameSurfaceIsZero) {
  const PolyMesh sphere = shapes::icosphere(3).poly();
  const PreparedMesh pm = prepare_mesh(sphere);
  const SurfaceDeviation d = measure_surface_deviation(pm.mesh, sphere);
  EXPECT_LT(d.input_to_output, 1e-12);
  EXPECT_LT(d.output_to_input, 1e-12);
  EXPECT_TRUE(d.far_input_faces.empty());
}

// A sphere 2% larger lies 0.02 from the unit one everywhere (up to its
// flat facets, which are closer to the centre than its vertices).
TEST(SurfaceDeviation, ScaledSphereBothWays) {
  const PolyMesh sphere = shapes::icosphere(3).poly();
  const PreparedMesh pm = prepare_mesh(sphere);
  SurfaceDeviationOptions o;
  o.samples = 20000;
  o.far_distance = 0.01;
  const SurfaceDeviation d = measure_surface_deviation(pm.mesh, scaled(sphere, 1.02), o);
  // About 0.02, give or take the facets' sag (about 0.005 at this level).
  EXPECT_GT(d.input_to_output, 0.015);
  EXPECT_LT(d.input_to_output, 0.03);
  EXPECT_GT(d.output_to_input, 0.015);
  EXPECT_LT(d.output_to_input, 0.03);
  EXPECT_EQ(d.far_input_faces.size(), pm.mesh.num_faces());
  ASSERT_EQ(d.far_distances.size(), d.far_input_faces.size());
  for (double x : d.far_distances) EXPECT_GT(x, 0.01);
}

// One side only: a hemisphere of the output against the whole sphere is
// close one way (output to input) and a sphere's diameter off the other.
TEST(SurfaceDeviation, MissingPartShowsOneWay) {
  const PolyMesh sphere = shapes::icosphere(3).poly();
  const PreparedMesh pm = prepare_mesh(sphere);
  PolyMesh half;
  half.positions = sphere.positions;
  half.face_start = {0};
  for (std::size_t f = 0; f < sphere.num_faces(); ++f) {
    const Index* v = sphere.face(f);
    if (sphere.positions[v[0]].z() + sphere.positions[v[1]].z() + sphere.positions[v[2]].z() < 0) continue;
    for (int k = 0; k < 3; ++k) half.face_vertices.push_back(v[k]);
    half.face_start.push_back(Index(half.face_vertices.size()));
  }
  const SurfaceDeviation d = measure_surface_deviation(pm.mesh, half);
  EXPECT_LT(d.output_to_input, 1e-12);
  EXPECT_GT(d.input_to_output, 0.9);  // the south pole is about 1 from the hemisphere's rim
}

TEST(SurfaceDeviation, EmptyOutputIsInfinitelyFar) {
  const PreparedMesh pm = prepare_mesh(shapes::icosphere(1).poly());
  const SurfaceDeviation d = measure_surface_deviation(pm.mesh, PolyMesh{});
  EXPECT_TRUE(std::isinf(d.input_to_output));
  EXPECT_TRUE(std::isinf(d.output_to_input));
}
