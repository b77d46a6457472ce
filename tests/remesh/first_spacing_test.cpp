// The first estimate of the spacing for a target count is one function
// (area_spacing in remesh_spacing.h): the pipeline's first round traces with
// it (alpha 0, no curvature factor) and the automatic constraints' default
// cluster radius is 5 of it, so both always start from the same h.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hquad/hquad.h"
#include "hquad/remesh_spacing.h"
#include "shapes.h"

using namespace hquad;

namespace {

api::LoadedMesh torus() {
  const auto s = shapes::torus(60, 24);
  return api::load_mesh(s.xyz(), s.face_lists(), "torus");
}

}  // namespace

TEST(FirstSpacing, AreaSpacingIsTheNetCountFormula) {
  // A net of spacing h on area A has about 1.08 A / h^2 vertices.
  EXPECT_DOUBLE_EQ(area_spacing(1.0, 1.08), 1.0);
  EXPECT_DOUBLE_EQ(area_spacing(4.0, 1.08), 2.0);
  const auto s = shapes::torus(60, 24);
  const PreparedMesh pm = prepare_mesh(s.poly());
  // The sum of the face areas in face order, to the bit.
  double want = 0;
  for (Index f = 0; f < pm.mesh.num_faces(); ++f) want += pm.mesh.face_area(f);
  EXPECT_EQ(surface_area(pm.mesh), want);
}

TEST(FirstSpacing, FirstRoundAndClusterRadiusStartFromTheSameH) {
  const api::LoadedMesh l = torus();
  api::RemeshRequest req;
  req.options.target_vertices = 400;
  req.options.alpha = 0;  // the first round traces with the area estimate itself
  req.options.max_attempts = 1;
  req.options.final_count_tolerance = 0;  // no second run for the count
  const api::RemeshRunsResult out = api::compute_runs(l, req, api::plan_memory_runs(req), {});
  const double h = area_spacing(surface_area(l.prepared.mesh), 400.0);
  ASSERT_EQ(out.runs.size(), 1u);
  EXPECT_EQ(out.runs[0].result.attempts, 1);
  EXPECT_DOUBLE_EQ(out.runs[0].result.spacing, h);
  EXPECT_DOUBLE_EQ(out.constraints.automatic.cluster_radius, 5.0 * h);
}
