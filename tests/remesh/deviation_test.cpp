// The deviation bound (RemeshOptions::max_deviation): rounds refine the
// spacing where the output strays until the two-sided distance holds, and a
// budget that cannot hold it is an error.
#include <gtest/gtest.h>

#include <string>

#include "hquad/errors.h"
#include "hquad/postprocess/surface_deviation.h"
#include "hquad/remesh.h"
#include "remesh_checks.h"
#include "shapes.h"

using namespace hquad;
using namespace hquad::testing_util;

namespace {

// A torus with a thin tube: curvature 1/0.3 round the tube and 1/2.3 along
// it, so a coarse net strays most round the tube.
PreparedMesh thin_torus() { return prepare_mesh(shapes::torus(120, 40, 2.0, 0.3).poly()); }

}  // namespace

TEST(DeviationBound, RoundsRefineUntilTheBoundHolds) {
  const PreparedMesh pm = thin_torus();
  const VertexConstraints c = cli_default_constraints(pm, 400);
  RemeshOptions plain;
  plain.target_vertices = 400;
  const RemeshResult first = remesh(pm, c, plain);
  const double diag = pm.mesh.bbox_diagonal();
  const SurfaceDeviation before = measure_surface_deviation(pm.mesh, first.mesh);
  const double bound = 0.004;
  ASSERT_GT(std::max(before.input_to_output, before.output_to_input), bound * diag)
      << "the first round must miss it";

  RemeshOptions o = plain;
  o.max_deviation = bound;
  const RemeshResult r = remesh(pm, c, o);
  expect_valid(pm, r);
  EXPECT_GT(r.deviation_rounds, 1);
  EXPECT_LE(r.deviation_input_to_output, bound);
  EXPECT_LE(r.deviation_output_to_input, bound);
  // An independent sample (another count) agrees that it holds, and on the
  // maximum to within the sampling (the largest distance of a sample is
  // below the true one by up to about the samples' spacing times the slope).
  SurfaceDeviationOptions so;
  so.samples = 123457;
  const SurfaceDeviation after = measure_surface_deviation(pm.mesh, r.mesh, so);
  EXPECT_LE(after.input_to_output, bound * diag);
  EXPECT_LE(after.output_to_input, bound * diag);
  EXPECT_NEAR(after.input_to_output / diag, r.deviation_input_to_output, 0.1 * bound);
  EXPECT_NEAR(after.output_to_input / diag, r.deviation_output_to_input, 0.1 * bound);
}

TEST(DeviationBound, ABoundTheBudgetCannotMeetIsAnError) {
  const PreparedMesh pm = thin_torus();
  const VertexConstraints c = cli_default_constraints(pm, 400);
  RemeshOptions o;
  o.target_vertices = 400;
  o.max_deviation = 0.0005;
  o.max_vertices = 800;
  try {
    remesh(pm, c, o);
    FAIL() << "no error";
  } catch (const OptionError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the deviation bound 0.05% of the diagonal was not met"), std::string::npos) << m;
    EXPECT_NE(m.find("budget of 800"), std::string::npos) << m;
  }
}

TEST(DeviationBound, BadBoundsAreOptionErrors) {
  const PreparedMesh pm = thin_torus();
  const VertexConstraints c = cli_default_constraints(pm, 400);
  RemeshOptions o;
  o.target_vertices = 400;
  o.max_deviation = -0.1;
  EXPECT_THROW(remesh(pm, c, o), OptionError);
  o.max_deviation = 1.5;
  EXPECT_THROW(remesh(pm, c, o), OptionError);
}
