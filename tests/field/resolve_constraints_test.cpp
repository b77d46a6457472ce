#include "hquad/field/resolve_constraints.h"

#include <gtest/gtest.h>

#include "hquad/errors.h"
#include "shapes.h"

using namespace hquad;

namespace {

std::string error_of(const ConstraintSpec& spec, const PreparedMesh& pm) {
  try {
    resolve_constraints(spec, pm);
  } catch (const ConstraintError& e) {
    return e.what();
  }
  return "";
}

PointConstraint point(std::size_t v, double x) {
  PointConstraint p;
  p.vertex = v;
  p.value.number = x;
  return p;
}

}  // namespace

TEST(ResolveConstraints, PointsByIndexAndPosition) {
  const auto s = shapes::uv_sphere(8, 12);
  PolyMesh poly = s.poly();
  for (Vec3& p : poly.positions) p += Vec3(1000, 0, 0);  // preparation recentres; positions are model coordinates
  const PreparedMesh pm = prepare_mesh(poly);
  ConstraintSpec spec;
  spec.points.push_back(point(0, 0.0));
  PointConstraint top;
  top.position = Vec3(1000, 0, 1.01);
  top.value.kind = ConstraintValue::Kind::Max;
  spec.points.push_back(top);
  const VertexConstraints vc = resolve_constraints(spec, pm);
  ASSERT_EQ(vc.vertices.size(), 2u);
  EXPECT_EQ(vc.vertices[0], 0u);
  EXPECT_EQ(vc.vertices[1], s.positions.size() - 1);
  EXPECT_EQ(vc.values[1], 1.0);
}

TEST(ResolveConstraints, LoopIsJoinedAndClosed) {
  const auto s = shapes::cylinder(12, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  ConstraintSpec spec;
  CurveConstraint loop;
  loop.vertices = {3 * 12 + 0, 3 * 12 + 4, 3 * 12 + 8};  // three vertices of ring 3
  loop.value.number = 0.5;
  spec.loops.push_back(loop);
  const VertexConstraints vc = resolve_constraints(spec, pm);
  EXPECT_EQ(vc.vertices.size(), 12u);  // the whole ring, joined by shortest paths
  for (Index v : vc.vertices) EXPECT_EQ(v / 12, 3u);
}

TEST(ResolveConstraints, CurveFromPositions) {
  const auto s = shapes::grid(10, 10);
  const PreparedMesh pm = prepare_mesh(s.poly());
  ConstraintSpec spec;
  CurveConstraint c;
  c.positions = {Vec3(0, 0.5, 0), Vec3(1, 0.5, 0)};
  c.value.number = 1;
  spec.curves.push_back(c);
  const VertexConstraints vc = resolve_constraints(spec, pm);
  EXPECT_EQ(vc.vertices.size(), 11u);
  for (Index v : vc.vertices) EXPECT_NEAR(pm.mesh.position(v).y() + pm.mesh.origin().y(), 0.5, 1e-12);
}

TEST(ResolveConstraints, ErrorsNameTheItem) {
  auto s = shapes::icosphere(1);
  PolyMesh poly = s.poly();
  poly.positions.emplace_back(9, 9, 9);  // unreferenced vertex 42
  const PreparedMesh pm = prepare_mesh(poly);
  ConstraintSpec missing;
  missing.points.push_back(point(0, 0));
  missing.points.push_back(point(500, 1));
  EXPECT_NE(error_of(missing, pm).find("points[1]: vertex 500 does not exist"), std::string::npos);
  ConstraintSpec dropped;
  dropped.points.push_back(point(42, 1));
  EXPECT_NE(error_of(dropped, pm).find("belongs to no face"), std::string::npos);
  ConstraintSpec far;
  PointConstraint p;
  p.position = Vec3(0, 0, 3);
  far.points.push_back(p);
  EXPECT_NE(error_of(far, pm).find("from the surface"), std::string::npos);
  ConstraintSpec twice;
  twice.points.push_back(point(3, 0));
  twice.points.push_back(point(3, 1));
  EXPECT_NE(error_of(twice, pm).find("already has the value"), std::string::npos);
}

TEST(ResolveConstraints, LoopAcrossComponentsCannotClose) {
  auto a = shapes::icosphere(1);
  auto b = shapes::icosphere(1);
  PolyMesh poly = a.poly();
  const Index off = Index(poly.positions.size());
  for (const Vec3& p : b.positions) poly.positions.push_back(p + Vec3(5, 0, 0));
  for (const Triangle& t : b.triangles) poly.add_face({t[0] + off, t[1] + off, t[2] + off});
  const PreparedMesh pm = prepare_mesh(poly);
  ConstraintSpec spec;
  CurveConstraint loop;
  loop.vertices = {0, 1, off};
  spec.loops.push_back(loop);
  EXPECT_NE(error_of(spec, pm).find("loop cannot be closed"), std::string::npos);
}

TEST(ResolveConstraints, DiameterPerComponent) {
  const auto s = shapes::cylinder(8, 20, 1.0, 10.0);
  const PreparedMesh pm = prepare_mesh(s.poly());
  const VertexConstraints vc = diameter_constraints(pm.mesh);
  ASSERT_EQ(vc.vertices.size(), 2u);
  const double z0 = pm.mesh.position(vc.vertices[0]).z(), z1 = pm.mesh.position(vc.vertices[1]).z();
  EXPECT_NEAR(std::abs(z0 - z1), 10.0, 1e-9);  // the two ends of the long axis
}
