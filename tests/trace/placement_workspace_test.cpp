#include <gtest/gtest.h>

#include "hquad/errors.h"
#include "hquad/trace/placement_workspace.h"
#include "hquad/trace/seeding.h"
#include "shapes.h"

using namespace hquad;

namespace {

// Per-face gradient of a piecewise-linear field (test-local).
FaceData<Vec3> face_gradient(const TriMesh& m, const VertexData<double>& u) {
  FaceData<Vec3> g(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const Vec3 n2 = m.face_vector_area(f);
    Vec3 s = Vec3::Zero();
    for (int i = 0; i < 3; ++i) s += u[t[i]] * n2.cross(m.position(t[(i + 2) % 3]) - m.position(t[(i + 1) % 3]));
    g[f] = s / n2.squaredNorm();
  }
  return g;
}

void expect_same_lines(const std::vector<FlowLine>& a, const std::vector<FlowLine>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].points.size(), b[i].points.size()) << "line " << i;
    EXPECT_EQ(a[i].faces, b[i].faces) << "line " << i;
    EXPECT_EQ(a[i].u, b[i].u) << "line " << i;
    for (std::size_t k = 0; k < a[i].points.size(); ++k) {
      EXPECT_EQ(a[i].points[k].kind, b[i].points[k].kind);
      EXPECT_EQ(a[i].points[k].element, b[i].points[k].element);
      EXPECT_EQ(a[i].points[k].t, b[i].points[k].t);
      EXPECT_EQ(a[i].points[k].bary, b[i].points[k].bary);
    }
  }
}

struct TorusCase {
  TriMesh m = shapes::torus(120, 50).mesh();
  VertexData<double> u;
  FaceData<Vec3> g;
  CriticalSeeds crit;
  TorusCase() {
    u.resize(m.num_vertices());
    for (Index v = 0; v < m.num_vertices(); ++v) u[v] = m.position(v).x() + 0.5 * m.position(v).z();
    g = face_gradient(m, u);
    for (Index v = 0; v < m.num_vertices(); ++v) {
      bool lower = false, higher = false;
      m.for_each_outgoing(v, [&](Index e) { (u[m.to(e)] < u[v] ? lower : higher) = true; });
      if (!lower) crit.minima.push_back(v);
      if (!higher) crit.maxima.push_back(v);
    }
  }
  // A spacing that varies over the surface, so the per-face spacing, its
  // median and the gap pass's cells differ between the two rounds below.
  VertexData<double> spacing(double h) const {
    VertexData<double> hv(m.num_vertices());
    for (Index v = 0; v < m.num_vertices(); ++v) hv[v] = h * (1.0 + 0.3 * m.position(v).y());
    return hv;
  }
};

}  // namespace

TEST(PlacementWorkspace, RoundsOnOneWorkspaceGiveTheNetsOfFreshPlacements) {
  // The rounds of the vertex-count correction share one workspace: each
  // round's net must be the one a placement without it makes (the reused
  // buffers hold the last round's values until rewritten), whichever round
  // came first, and a later round at a smaller spacing allocates none of
  // the per-face buffers again.
  const TorusCase c;
  const PlacementOptions po;
  PlacementWorkspace ws(c.m);
  const VertexData<double> h_coarse = c.spacing(0.12), h_fine = c.spacing(0.08);
  const VertexData<double> h_iso = c.spacing(0.1);
  const FlowNet fresh_coarse = place_flow_lines(c.m, c.u, c.g, h_coarse, h_iso, c.crit, po);
  const FlowNet fresh_fine = place_flow_lines(c.m, c.u, c.g, h_fine, h_fine, c.crit, po);
  ASSERT_GT(fresh_fine.gradient.size() + fresh_fine.isolines.size(), 50u);
  ASSERT_NE(fresh_coarse.gradient.size(), fresh_fine.gradient.size());

  const FlowNet first = place_flow_lines(c.m, c.u, c.g, h_coarse, h_iso, c.crit, po, nullptr, &ws);
  expect_same_lines(first.gradient, fresh_coarse.gradient);
  expect_same_lines(first.isolines, fresh_coarse.isolines);
  const Vec3* normals = ws.face_normals().data();
  const void* buffers[2][3];
  for (int f = 0; f < 2; ++f) {
    const FamilyPlacementBuffers& b = ws.family(f);
    EXPECT_EQ(b.face_h.size(), c.m.num_faces());
    EXPECT_EQ(b.cell_keys.size(), c.m.num_faces());
    EXPECT_EQ(b.spacing_scratch.size(), c.m.num_vertices());
    buffers[f][0] = b.face_h.data();
    buffers[f][1] = b.cell_keys.data();
    buffers[f][2] = b.spacing_scratch.data();
  }

  const FlowNet second = place_flow_lines(c.m, c.u, c.g, h_fine, h_fine, c.crit, po, nullptr, &ws);
  expect_same_lines(second.gradient, fresh_fine.gradient);
  expect_same_lines(second.isolines, fresh_fine.isolines);
  EXPECT_EQ(ws.face_normals().data(), normals);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(ws.family(f).face_h.data(), buffers[f][0]) << "family " << f;
    EXPECT_EQ(ws.family(f).cell_keys.data(), buffers[f][1]) << "family " << f;
    EXPECT_EQ(ws.family(f).spacing_scratch.data(), buffers[f][2]) << "family " << f;
  }

  // And back to the first spacing on the same workspace.
  const FlowNet third = place_flow_lines(c.m, c.u, c.g, h_coarse, h_iso, c.crit, po, nullptr, &ws);
  expect_same_lines(third.gradient, fresh_coarse.gradient);
  expect_same_lines(third.isolines, fresh_coarse.isolines);
}

TEST(PlacementWorkspace, WorkspaceOfAnotherMeshIsRefused) {
  const TorusCase c;
  const TriMesh other = shapes::torus(120, 50).mesh();
  PlacementWorkspace ws(other);
  const VertexData<double> h = c.spacing(0.1);
  EXPECT_THROW(place_flow_lines(c.m, c.u, c.g, h, h, c.crit, {}, nullptr, &ws), InternalError);
}

TEST(PlacementWorkspace, SmoothedNormalsAreTheUnitSumsOfTheVertexNormals) {
  // Each face's normal is the normalised sum of its corners' unit
  // area-weighted normals (test-local sums, in face order as the library's).
  const TriMesh m = shapes::uv_sphere(8, 12).mesh();
  std::vector<Vec3> vn(m.num_vertices(), Vec3::Zero());
  for (Index f = 0; f < m.num_faces(); ++f)
    for (Index v : m.triangle(f)) vn[v] += m.face_vector_area(f);
  const FaceData<Vec3> n = smoothed_face_normals(m);
  ASSERT_EQ(n.size(), m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    const Vec3 want = (vn[t[0]].normalized() + vn[t[1]].normalized() + vn[t[2]].normalized()).normalized();
    EXPECT_EQ(n[f], want) << "face " << f;
    EXPECT_GT(n[f].dot(m.face_normal(f)), 0.5);
  }
  PlacementWorkspace ws(m);
  EXPECT_EQ(ws.face_normals(), n);
}
