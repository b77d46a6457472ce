// End-to-end tests of the conforming post-process (paper 6.2): remesh(),
// then make_conforming() and triangulate_faces(), on procedural shapes, and
// remesh() with `conforming` on the shared real meshes (shared_data.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "hquad/postprocess/conforming.h"
#include "hquad/field/auto_constraints.h"
#include "hquad/field/resolve_constraints.h"
#include "hquad/io/read_mesh.h"
#include "hquad/mesh/closest_point.h"
#include "hquad/remesh.h"
#include "hquad/postprocess/repair_faces.h"
#include "remesh_checks.h"
#include "shared_data.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;
using namespace hquad::testing_util;

namespace {

// Input normal at a surface point (area-weighted at a vertex, the two faces
// of an edge, the face): computed here independently of the library.
Vec3 normal_at(const TriMesh& m, const SurfacePoint& p) {
  Vec3 n = Vec3::Zero();
  if (p.kind == SurfacePoint::Kind::Vertex) {
    m.for_each_outgoing(p.element, [&](Index h) { n += m.face_vector_area(TriMesh::face_of(h)); });
  } else if (p.kind == SurfacePoint::Kind::Edge) {
    n = m.face_normal(TriMesh::face_of(p.element));
    if (m.twin(p.element) != kInvalid) n += m.face_normal(TriMesh::face_of(m.twin(p.element)));
  } else {
    n = m.face_normal(p.element);
  }
  return n.normalized();
}

struct FaceCounts {
  std::size_t inverted = 0;    // Newell normal against the input normals at the corners
  std::size_t degenerate = 0;  // triangles and quads with a corner sine <= 1e-3 (own normal)
  std::size_t straight = 0;    // corners of more than 170 degrees at straight vertices
};

FaceCounts count_faces(const TriMesh& input, const PolyMesh& m, const std::vector<SurfacePoint>& points,
                       const std::vector<char>& straight) {
  FaceCounts k;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const Index n = m.face_size(f);
    const Index* v = m.face(f);
    Vec3 newell = Vec3::Zero(), ref = Vec3::Zero();
    for (Index i = 1; i + 1 < n; ++i)
      newell += (m.positions[v[i]] - m.positions[v[0]]).cross(m.positions[v[i + 1]] - m.positions[v[0]]);
    for (Index i = 0; i < n; ++i) ref += normal_at(input, points[v[i]]);
    k.inverted += !(newell.dot(ref) > 0);
    double min_sine = 1;
    for (Index i = 0; i < n; ++i) {
      const Vec3& p = m.positions[v[i]];
      const Vec3 e1 = m.positions[v[(i + 1) % n]] - p, e2 = m.positions[v[(i + n - 1) % n]] - p;
      min_sine = std::min(min_sine, e1.cross(e2).dot(newell.normalized()) / (e1.norm() * e2.norm()));
      if (straight[v[i]] && e1.dot(e2) < std::cos(170.0 * M_PI / 180.0) * e1.norm() * e2.norm()) ++k.straight;
    }
    k.degenerate += n <= 4 && !(min_sine > 1e-3);
  }
  return k;
}

std::vector<long> sorted(std::vector<long> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Properties of every conforming result. Degenerate and inverted faces are
// never added (the remesher output may have some on real meshes); `strict`:
// none at all, and no straight corner left at a T-junction.
void expect_conforming(const PreparedMesh& pm, const RemeshResult& r, const ConformResult& c, bool strict,
                       double min_quad_fraction = 0.85) {
  const MeshCheck before = r.check, after = check_mesh(c.mesh);
  for (std::size_t f = 0; f < c.mesh.num_faces(); ++f)
    ASSERT_TRUE(c.mesh.face_size(f) == 3 || c.mesh.face_size(f) == 4)
        << "face " << f << ": " << c.mesh.face_size(f);
  EXPECT_EQ(c.stats.unsplit_polygons, 0u);
  // No vertex on another edge's interior (the evaluator's T-junction test).
  EXPECT_EQ(count_t_junctions(c.mesh), 0u);
  EXPECT_TRUE(after.manifold()) << "nonmanifold edges " << after.nonmanifold_edges << ", inconsistent "
                                << after.inconsistent_edges << ", nm vertices " << after.nonmanifold_vertices;
  long chi = 0;
  for (const auto& comp : pm.mesh.components()) chi += comp.euler_characteristic;
  EXPECT_EQ(after.euler_characteristic(), chi);
  EXPECT_EQ(sorted(after.component_euler), sorted(before.component_euler));
  EXPECT_EQ(after.closed(), before.closed());
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.vertices, before.vertices + c.stats.added_vertices);
  EXPECT_GE(c.stats.quad_fraction(), min_quad_fraction);
  const double raw_quads = before.faces_by_size.size() > 4 ? double(before.faces_by_size[4]) : 0.0;
  // Every quad is kept or gains company, except poor quads (a straight
  // corner: a triangle in disguise), which are split into two triangles.
  EXPECT_GE(double(c.stats.quads_out) + double(c.stats.split_quads), raw_quads) << "quads were lost";
  // Old vertices stay; every vertex is exactly at its point of the surface.
  ASSERT_EQ(c.mesh.positions.size(), r.mesh.positions.size() + c.stats.added_vertices);
  ASSERT_EQ(c.vertex_points.size(), c.mesh.positions.size());
  EXPECT_TRUE(std::equal(r.mesh.positions.begin(), r.mesh.positions.end(), c.mesh.positions.begin()));
  for (std::size_t v = r.mesh.positions.size(); v < c.mesh.positions.size(); ++v)
    ASSERT_LT((c.vertex_points[v].position(pm.mesh) + pm.mesh.origin() - c.mesh.positions[v]).norm(),
              1e-9 * pm.mesh.bbox_diagonal());

  const FaceCounts was = count_faces(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  std::vector<char> straight = r.straight_vertices;
  straight.resize(c.mesh.positions.size(), 0);  // added vertices are proper corners
  const FaceCounts is = count_faces(pm.mesh, c.mesh, c.vertex_points, straight);
  SCOPED_TRACE("before: " + std::to_string(was.inverted) + " inverted, " + std::to_string(was.degenerate) +
               " degenerate, " + std::to_string(was.straight) + " straight corners; reported after: " +
               std::to_string(c.stats.inverted_out) + " inverted, " + std::to_string(c.stats.degenerate_out) +
               " degenerate; fallback " + std::to_string(c.stats.fallback_splits) + " forced " +
               std::to_string(c.stats.forced_splits) + " groups " + std::to_string(c.stats.merged_groups));
  // Only faces cut from polygons that were already broken (no split agrees
  // with the input normals at their corners) may face the wrong way.
  EXPECT_LE(is.inverted, was.inverted + c.stats.fallback_faces);
  EXPECT_LE(is.degenerate, was.degenerate);
  if (strict) {
    EXPECT_EQ(is.inverted, 0u);
    EXPECT_EQ(is.degenerate, 0u);
    EXPECT_EQ(is.straight, 0u);
  }

  const PolyMesh tri = triangulate_faces(c.mesh);
  const MeshCheck t = check_mesh(tri);
  EXPECT_EQ(t.faces_by_size.size(), 4u) << "only triangles";
  EXPECT_EQ(t.faces, c.stats.triangles_out + 2 * c.stats.quads_out);
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.euler_characteristic(), chi);
}

}  // namespace

TEST(ConformingRemesh, SphereWithPoleConstraints) {
  const auto s = shapes::uv_sphere(40, 60);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 600;
  const RemeshResult r = remesh(pm, points({{0, 0.0}, {Index(s.positions.size() - 1), 1.0}}), o);
  const ConformResult c = make_conforming(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  expect_conforming(pm, r, c, true);
  EXPECT_TRUE(check_mesh(c.mesh).closed());
}

TEST(ConformingRemesh, TorusWithTwoLoops) {
  const auto s = shapes::torus(80, 30);
  const PreparedMesh pm = prepare_mesh(s.poly());
  VertexConstraints loops;
  for (Index j = 0; j < 30; ++j) {
    loops.vertices.push_back(0 * 30 + j);
    loops.values.push_back(0.0);
    loops.vertices.push_back(40 * 30 + j);
    loops.values.push_back(1.0);
  }
  RemeshOptions o;
  o.target_vertices = 800;
  const RemeshResult r = remesh(pm, loops, o);
  const ConformResult c = make_conforming(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  // Not strict: next to the constraint loops the extraction makes a few
  // sliver polygons (half a ring around the tube, closed by an edge through
  // it) that no split can align with the surface.
  expect_conforming(pm, r, c, false);
  EXPECT_EQ(check_mesh(c.mesh).euler_characteristic(), 0);
}

TEST(ConformingRemesh, GenusTwo) {
  const auto s = shapes::slab_with_holes(2, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.spacing = 0.05 * pm.mesh.bbox_diagonal();
  o.features = false;
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  const ConformResult c = make_conforming(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  expect_conforming(pm, r, c, true);
  EXPECT_EQ(check_mesh(c.mesh).euler_characteristic(), -2);
}

TEST(ConformingRemesh, GenusTwoWithSharpFeatures) {
  // The slab is all 90-degree creases: the feature-following net has odd
  // faces all along them (see the shared meshes below), so only validity
  // and "more quads than before" are asked for here.
  const auto s = shapes::slab_with_holes(2, 6);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.spacing = 0.05 * pm.mesh.bbox_diagonal();
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  const ConformResult c = make_conforming(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  expect_conforming(pm, r, c, false, 0.7);
  EXPECT_EQ(check_mesh(c.mesh).euler_characteristic(), -2);
}

TEST(ConformingRemesh, OpenCylinderKeepsItsBoundaries) {
  const auto s = shapes::cylinder(40, 30, 1.0, 3.0);
  const PreparedMesh pm = prepare_mesh(s.poly());
  RemeshOptions o;
  o.target_vertices = 500;
  const RemeshResult r = remesh(pm, diameter_constraints(pm.mesh), o);
  const ConformResult c = make_conforming(pm.mesh, r.mesh, r.vertex_points, r.straight_vertices);
  expect_conforming(pm, r, c, true);
  EXPECT_EQ(check_mesh(c.mesh).boundary_loops, 2u);
}

// The shared real meshes as `hquad remesh IN OUT --conforming` makes them:
// the conforming = true path of remesh() (each attempt judged by its
// conforming result), the CLI's default (automatic) constraints, 5000
// vertices. docs/PERFORMANCE.md claims no inverted and no degenerate face and
// at least 85% quads on all 12.
TEST(ConformingRemesh, SharedMeshes) {
  const fs::path dir = shared_data("meshes");
  HQUAD_REQUIRE_SHARED_DATA(dir);
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".obj") meshes.push_back(e.path());
  std::sort(meshes.begin(), meshes.end());
  ASSERT_EQ(meshes.size(), 12u);
  for (const fs::path& path : meshes) {
    SCOPED_TRACE(path.stem().string());
    const PreparedMesh pm = prepare_mesh(read_mesh(path.string()));
    RemeshOptions o;
    o.conforming = true;
    const RemeshResult r = remesh(pm, cli_default_constraints(pm, o.target_vertices), o);
    expect_valid(pm, r);
    std::size_t quads = 0;
    for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
      ASSERT_TRUE(r.mesh.face_size(f) == 3 || r.mesh.face_size(f) == 4) << "face " << f << ": " << r.mesh.face_size(f);
      quads += r.mesh.face_size(f) == 4;
    }
    EXPECT_GE(double(quads) / double(r.mesh.num_faces()), 0.85);
    EXPECT_EQ(count_t_junctions(r.mesh), 0u);
    EXPECT_NEAR(double(r.mesh.num_vertices()), double(o.target_vertices), 0.1 * double(o.target_vertices));
    const FaceDefects d = find_face_defects(pm.mesh, r.mesh);
    EXPECT_EQ(d.inverted.size(), 0u) << "inverted faces";
    EXPECT_EQ(d.degenerate.size(), 0u) << "degenerate faces";
  }
}
