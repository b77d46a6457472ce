#include "hquad/postprocess/repair_faces.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <tbb/task_arena.h>

#include "hquad/postprocess/check_mesh.h"
#include "../shapes.h"
#include "flat_input.h"

using namespace hquad;

namespace {

using test::flat_input;
using test::tags;

// Survivors keep their positions, tags and flags together.
void expect_vertices_follow(const PolyMesh& before, const PolyMesh& after, const std::vector<SurfacePoint>& pts,
                            const std::vector<char>& flags, const std::vector<char>& flags_before) {
  ASSERT_EQ(pts.size(), after.num_vertices());
  ASSERT_EQ(flags.size(), after.num_vertices());
  for (Index v = 0; v < after.num_vertices(); ++v) {
    const Index old = pts[v].element;
    ASSERT_LT(old, before.num_vertices());
    EXPECT_EQ(after.positions[v], before.positions[old]);
    EXPECT_GE(flags[v], flags_before[old]);
  }
}

// A pentagon fan around an interior vertex c that sits a hair outside the
// bottom side: the two triangles on that side are wound against the surface
// (c placed out of order, as where two nodes swap on a thin strip).
PolyMesh fan_with_vertex_out_of_order() {
  PolyMesh m;
  m.positions = {Vec3(1, 1, 0), Vec3(2, 1, 0), Vec3(3, 1, 0), Vec3(3, 3, 0), Vec3(1, 3, 0), Vec3(2, 0.998, 0)};
  const Index c = 5;
  for (Index i = 0; i < 5; ++i) m.add_face({i, Index((i + 1) % 5), c});
  return m;
}

}  // namespace

TEST(RepairFaces, TrianglesWoundAgainstTheSurfaceAreCollapsedAway) {
  const TriMesh in = flat_input();
  PolyMesh m = fan_with_vertex_out_of_order();
  const PolyMesh before = m;
  const FaceDefects d0 = find_face_defects(in, m);
  ASSERT_EQ(d0.inverted.size(), 2u);  // faces 0 and 1, on the bottom side
  const MeshCheck c0 = check_mesh(m);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0), flags0;
  flags[5] = 1;
  flags0 = flags;
  const RepairFacesStats st = repair_faces(in, m, pts, flags);
  EXPECT_EQ(st.before.inverted.size(), 2u);
  EXPECT_TRUE(st.after.inverted.empty());
  EXPECT_TRUE(st.after.degenerate.empty());
  EXPECT_GE(st.collapses, 1u);
  const FaceDefects d1 = find_face_defects(in, m);
  EXPECT_TRUE(d1.inverted.empty());
  EXPECT_TRUE(d1.degenerate.empty());
  const MeshCheck c1 = check_mesh(m);
  EXPECT_TRUE(c1.manifold());
  EXPECT_EQ(c1.euler_characteristic(), c0.euler_characteristic());
  EXPECT_EQ(c1.boundary_loops, c0.boundary_loops);
  // The boundary vertex stays where it is; the interior one goes.
  EXPECT_EQ(m.num_vertices(), 5u);
  expect_vertices_follow(before, m, pts, flags, std::vector<char>(before.num_vertices(), 0));
  for (const SurfacePoint& p : pts) EXPECT_NE(p.element, 5u);
  // Its flag went to the survivor.
  std::size_t flagged = 0;
  for (char f : flags) flagged += f != 0;
  EXPECT_EQ(flagged, 1u);
}

TEST(RepairFaces, CollinearTriangleIsCollapsedIntoItsNeighbour) {
  // A quad above a line a - m - b, a pentagon below using a - m - b, and the
  // zero-area triangle (a, m, b) between them: the graph was right but m sits
  // on the straight segment a - b.
  const TriMesh in = flat_input();
  PolyMesh m;
  m.positions = {Vec3(1, 2, 0), Vec3(2, 2, 0), Vec3(3, 2, 0), Vec3(1, 3, 0), Vec3(3, 3, 0), Vec3(1, 1, 0), Vec3(3, 1, 0)};
  const Index a = 0, mid = 1, b = 2, t1 = 3, t2 = 4, u1 = 5, u2 = 6;
  m.add_face({a, b, t2, t1});
  m.add_face({u1, u2, b, mid, a});
  m.add_face({a, mid, b});
  const PolyMesh before = m;
  const MeshCheck c0 = check_mesh(m);
  ASSERT_TRUE(c0.manifold());
  const FaceDefects d0 = find_face_defects(in, m);
  ASSERT_EQ(d0.degenerate.size(), 1u);
  EXPECT_EQ(d0.degenerate[0], 2u);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const RepairFacesStats st = repair_faces(in, m, pts, flags);
  EXPECT_TRUE(st.after.degenerate.empty());
  EXPECT_TRUE(st.after.inverted.empty());
  const MeshCheck c1 = check_mesh(m);
  EXPECT_TRUE(c1.manifold());
  EXPECT_EQ(c1.euler_characteristic(), c0.euler_characteristic());
  EXPECT_EQ(c1.boundary_loops, c0.boundary_loops);
  // Two quads are left.
  ASSERT_EQ(m.num_faces(), 2u);
  EXPECT_EQ(m.face_size(0), 4u);
  EXPECT_EQ(m.face_size(1), 4u);
  expect_vertices_follow(before, m, pts, flags, std::vector<char>(before.num_vertices(), 0));
}

TEST(RepairFaces, CollapseThatWouldCutOffATipIsRefused) {
  // The same wound-back fan, but with the interior vertex far outside: taking
  // it away would move the output surface by much more than the allowed
  // deviation, so nothing is collapsed.
  const TriMesh in = flat_input();
  PolyMesh m = fan_with_vertex_out_of_order();
  m.positions[5] = Vec3(2, 0.5, 0);
  ASSERT_FALSE(find_face_defects(in, m).inverted.empty());
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  RepairFacesOptions o;
  o.split = false;
  repair_faces(in, m, pts, flags, o);
  // (Collapsing the bottom side's middle vertex, which lies on the straight
  // side, is allowed and leaves one inverted triangle; the tip stays.)
  bool tip = false;
  for (const SurfacePoint& p : pts) tip = tip || p.element == 5;
  EXPECT_TRUE(tip);
  EXPECT_FALSE(find_face_defects(in, m).inverted.empty());
  // A larger allowance lets it go.
  o.max_collapse_deviation = 0.2;
  const RepairFacesStats st2 = repair_faces(in, m, pts, flags, o);
  EXPECT_GE(st2.collapses, 1u);
  EXPECT_TRUE(st2.after.inverted.empty());
}

TEST(RepairFaces, GoodMeshIsLeftAlone) {
  const TriMesh in = flat_input();
  PolyMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.positions.push_back(Vec3(0.5 + i, 0.5 + j, 0));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const Index v = Index(4 * j + i);
      m.add_face({v, v + 1, v + 5, v + 4});
    }
  const PolyMesh before = m;
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const RepairFacesStats st = repair_faces(in, m, pts, flags);
  EXPECT_TRUE(st.before.inverted.empty());
  EXPECT_TRUE(st.before.degenerate.empty());
  EXPECT_EQ(st.splits + st.collapses, 0u);
  EXPECT_EQ(m.face_vertices, before.face_vertices);
  EXPECT_EQ(m.positions, before.positions);
}

TEST(RepairFaces, DefectsAreMeasuredAgainstTheInputSide) {
  // The same grid of quads, wound clockwise: every face is inverted relative
  // to the input (normal +z), none is degenerate.
  const TriMesh in = flat_input();
  PolyMesh m;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.positions.push_back(Vec3(1.0 + i, 1.0 + j, 0));
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const Index v = Index(3 * j + i);
      m.add_face({v, v + 3, v + 4, v + 1});
    }
  const FaceDefects d = find_face_defects(in, m);
  EXPECT_EQ(d.inverted.size(), 4u);
  EXPECT_TRUE(d.degenerate.empty());
}

namespace {

// A 3 x 3 grid of quads on the flat input whose lower-left interior vertex
// (5) was placed past its diagonal neighbour (10): the quad between them is
// wound against the surface, though every vertex is a point of the input.
PolyMesh grid_with_folded_vertex() {
  PolyMesh m;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) m.positions.push_back(Vec3(0.5 + i, 0.5 + j, 0));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const Index v = Index(4 * j + i);
      m.add_face({v, v + 1, v + 5, v + 4});
    }
  m.positions[5] = Vec3(2.8, 2.8, 0);
  return m;
}

}  // namespace

TEST(RepairFaces, FoldedVertexIsMovedBackOntoTheSurface) {
  // Neither a split nor a collapse may be used: only moving vertex 5 (to the
  // mean of its neighbours, on the input surface) unfolds the quads, and it
  // keeps every face a quad.
  const TriMesh in = flat_input();
  PolyMesh m = grid_with_folded_vertex();
  const PolyMesh before = m;
  ASSERT_FALSE(find_face_defects(in, m).inverted.empty());
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  RepairFacesOptions o;
  o.split = false;
  o.collapse = false;
  const RepairFacesStats st = repair_faces(in, m, pts, flags, o);
  EXPECT_FALSE(st.before.inverted.empty());
  EXPECT_GE(st.relocations, 1u);
  EXPECT_TRUE(st.after.inverted.empty());
  EXPECT_TRUE(st.after.degenerate.empty());
  EXPECT_TRUE(find_face_defects(in, m).inverted.empty());
  // Same faces, same vertices; only vertex 5 moved, to a point of the input.
  EXPECT_EQ(m.face_vertices, before.face_vertices);
  ASSERT_EQ(m.num_vertices(), before.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (v != 5) {
      EXPECT_EQ(m.positions[v], before.positions[v]);
    }
  EXPECT_NE(m.positions[5], before.positions[5]);
  EXPECT_NEAR(m.positions[5].z(), 0.0, 1e-12);
  EXPECT_NEAR((pts[5].position(in) + in.origin() - m.positions[5]).norm(), 0.0, 1e-12);
  // Towards its neighbours' mean (the least move that unfolds the quads).
  EXPECT_LT((m.positions[5] - Vec3(1.5, 1.5, 0)).norm(), (before.positions[5] - Vec3(1.5, 1.5, 0)).norm() - 0.1);
  // Without relocation nothing can be done.
  PolyMesh m2 = before;
  auto pts2 = tags(m2);
  std::vector<char> flags2(m2.num_vertices(), 0);
  o.relocate = false;
  const RepairFacesStats st2 = repair_faces(in, m2, pts2, flags2, o);
  EXPECT_EQ(st2.relocations, 0u);
  EXPECT_FALSE(st2.after.inverted.empty());
}

TEST(RepairFaces, FeatureFlaggedAndBoundaryVerticesAreNeverMoved) {
  const TriMesh in = flat_input();
  RepairFacesOptions o;
  o.split = false;
  o.collapse = false;
  // The only vertex that could fix the fold is `kept`: nothing moves.
  auto run = [&](PolyMesh m, std::vector<char> flags, std::vector<char>* features, Index kept, bool left = true) {
    const PolyMesh before = m;
    auto pts = tags(m);
    const RepairFacesStats st = repair_faces(in, m, pts, flags, o, features);
    ASSERT_EQ(m.num_vertices(), before.num_vertices());
    EXPECT_EQ(m.positions[kept], before.positions[kept]);
    EXPECT_EQ(pts[kept].element, kept);
    if (left) {
      EXPECT_FALSE(st.after.inverted.empty());
    }
  };
  // The folded interior vertex on a feature chain, or a corner.
  for (char mark : {char(1), char(2)}) {
    std::vector<char> features(16, 0);
    features[5] = mark;
    run(grid_with_folded_vertex(), std::vector<char>(16, 0), &features, 5);
  }
  // The folded vertex flagged (the end of a stopped line).
  {
    std::vector<char> flags(16, 0);
    flags[5] = 1;
    run(grid_with_folded_vertex(), flags, nullptr, 5);
  }
  // A boundary vertex (1, bottom side) placed past its neighbour (2): the
  // quads beside it fold, but it stays where it is (interior vertices may
  // move; they cannot unfold it).
  {
    PolyMesh m = grid_with_folded_vertex();
    m.positions[5] = Vec3(1.5, 1.5, 0);
    m.positions[1] = Vec3(2.8, 1.7, 0);
    ASSERT_FALSE(find_face_defects(in, m).inverted.empty());
    run(m, std::vector<char>(16, 0), nullptr, 1, false);
  }
}

TEST(RepairFaces, FaceOverASharpRidgeIsInvertedWhenEitherSideFacesAway) {
  // A steep roof along the x axis: side a faces -y, side b +y, the ridge at
  // z = 1. A quad above the ridge, tilted towards -y, has its centre's
  // closest input point on the ridge: both sides are "the closest triangle".
  // It faces away from side b, so it is inverted whichever one an evaluator
  // picks (side a is found first by the grid search).
  const std::vector<Vec3> p = {Vec3(0, 0, 1),    Vec3(1, 0, 1),    Vec3(0, -0.1, 0),
                               Vec3(1, -0.1, 0), Vec3(0, 0.1, 0), Vec3(1, 0.1, 0)};
  const TriMesh in = TriMesh::build(p, {{2, 3, 1}, {2, 1, 0}, {5, 4, 0}, {5, 0, 1}});
  ASSERT_LT(in.face_vector_area(0).y(), 0);
  ASSERT_GT(in.face_vector_area(2).y(), 0);
  PolyMesh m;
  m.positions = {Vec3(0.25, -0.2, 1.94), Vec3(0.75, -0.2, 1.94), Vec3(0.75, 0.2, 2.06), Vec3(0.25, 0.2, 2.06)};
  m.add_face({0, 1, 2, 3});
  const FaceDefects d = find_face_defects(in, m);
  EXPECT_EQ(d.inverted.size(), 1u);
  // Tilted the other way it faces away from side a only: inverted too.
  for (Vec3& q : m.positions) q.z() = 4.0 - q.z();
  EXPECT_EQ(find_face_defects(in, m).inverted.size(), 1u);
  // Level with the ridge's roof line it faces away from neither.
  for (Vec3& q : m.positions) q.z() = 2.0;
  EXPECT_TRUE(find_face_defects(in, m).inverted.empty());
}

namespace {

// A fan of six triangles around one interior vertex v whose link is an L
// (its kernel, where v unfolds every triangle, is the corner square
// [1, 1.8]^2). v lies right of the L's inner side, so the triangle on that
// side is wound against the surface. The mean of v's neighbours lies outside
// the kernel and so does the bad triangle's centre: moving towards either
// leaves it folded (as a vertex ringing a part about as thin as the net);
// a move half way towards the L's corner unfolds it.
PolyMesh fan_around_an_l() {
  PolyMesh m;
  m.positions = {Vec3(1, 1, 0),     Vec3(3, 1, 0), Vec3(3, 1.8, 0), Vec3(1.8, 1.8, 0),
                 Vec3(1.8, 3, 0),   Vec3(1, 3, 0), Vec3(2.0, 1.6, 0)};
  const Index v = 6;
  for (Index i = 0; i < 6; ++i) m.add_face({v, i, Index((i + 1) % 6)});
  return m;
}

}  // namespace

TEST(RepairFaces, VertexWhoseNeighboursMeanDoesNotUnfoldItMovesAlongAnEdge) {
  const TriMesh in = flat_input();
  const PolyMesh before = fan_around_an_l();
  ASSERT_EQ(find_face_defects(in, before).inverted.size(), 1u);
  RepairFacesOptions o;
  o.split = false;
  o.collapse = false;
  o.relocate_along_edges = true;
  // Without the moves along edges (the default) the relocation finds nothing.
  {
    PolyMesh m = before;
    auto pts = tags(m);
    std::vector<char> flags(m.num_vertices(), 0);
    RepairFacesOptions plain = o;
    plain.relocate_along_edges = RepairFacesOptions{}.relocate_along_edges;
    ASSERT_FALSE(plain.relocate_along_edges);
    const RepairFacesStats st = repair_faces(in, m, pts, flags, plain);
    EXPECT_EQ(st.relocations, 0u);
    EXPECT_EQ(st.after.inverted.size(), 1u);
    EXPECT_EQ(m.positions, before.positions);
  }
  PolyMesh m = before;
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const RepairFacesStats st = repair_faces(in, m, pts, flags, o);
  EXPECT_GE(st.relocations, 1u);
  EXPECT_TRUE(st.after.inverted.empty());
  EXPECT_TRUE(st.after.degenerate.empty());
  EXPECT_TRUE(find_face_defects(in, m).inverted.empty());
  // Same faces; only v moved, into the kernel and onto the input surface.
  EXPECT_EQ(m.face_vertices, before.face_vertices);
  ASSERT_EQ(m.num_vertices(), before.num_vertices());
  for (Index w = 0; w < 6; ++w) EXPECT_EQ(m.positions[w], before.positions[w]);
  EXPECT_LT(m.positions[6].x(), 1.8);
  EXPECT_LT(m.positions[6].y(), 1.8);
  EXPECT_NEAR(m.positions[6].z(), 0.0, 1e-12);
  EXPECT_NEAR((pts[6].position(in) + in.origin() - m.positions[6]).norm(), 0.0, 1e-12);
}

// 60 x 60 quads over the flat input's square (3600 faces, many blocks of the
// parallel scans); every 7th wound the other way, every 11th squashed onto
// one side of its cell (no area). The lists: those faces in increasing order.
static PolyMesh grid_with_defects(std::vector<Index>* inverted, std::vector<Index>* degenerate) {
  const int n = 60;
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back(Vec3(4.0 * i / n, 4.0 * j / n, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index v = Index((n + 1) * j + i), f = Index(m.num_faces());
      if (f % 11 == 5) {
        const Index w = Index(m.positions.size());
        m.positions.push_back(0.5 * (m.positions[v] + m.positions[v + 1]));
        m.add_face({v, w, v + 1});
        degenerate->push_back(f);
      } else if (f % 7 == 3) {
        m.add_face({v, v + Index(n + 1), v + Index(n + 2), v + 1});
        inverted->push_back(f);
      } else {
        m.add_face({v, v + 1, v + Index(n + 2), v + Index(n + 1)});
      }
    }
  return m;
}

// The defect scan judges blocks of faces on all cores: the lists are the
// same whatever the thread count.
TEST(RepairFaces, DefectListsAreTheSameOnOneThreadAsOnSeveral) {
  const TriMesh in = flat_input();
  std::vector<Index> want_inverted, want_degenerate;
  const PolyMesh m = grid_with_defects(&want_inverted, &want_degenerate);
  for (int threads : {1, 2, 4}) {
    tbb::task_arena arena(threads);
    FaceDefects d;
    arena.execute([&] { d = find_face_defects(in, m); });
    EXPECT_EQ(d.inverted, want_inverted) << threads << " threads";
    EXPECT_EQ(d.degenerate, want_degenerate) << threads << " threads";
  }
}

// Each repair pass judges its faces on all cores: the repaired mesh, its
// points and the counts (the work too) are the same whatever the thread count.
TEST(RepairFaces, RepairIsTheSameOnOneThreadAsOnSeveral) {
  const TriMesh in = flat_input();
  std::vector<Index> inverted, degenerate;
  const PolyMesh start = grid_with_defects(&inverted, &degenerate);
  struct Run {
    PolyMesh mesh;
    std::vector<SurfacePoint> points;
    RepairFacesStats stats;
  };
  auto repair_on = [&](int threads) {
    tbb::task_arena arena(threads);
    Run r{start, tags(start), {}};
    std::vector<char> flags(start.num_vertices(), 0);
    arena.execute([&] { r.stats = repair_faces(in, r.mesh, r.points, flags); });
    return r;
  };
  const Run one = repair_on(1);
  ASSERT_EQ(one.stats.before.inverted, inverted);
  ASSERT_GT(one.stats.splits + one.stats.collapses + one.stats.relocations, 0u);
  for (int threads : {2, 4}) {
    const Run many = repair_on(threads);
    EXPECT_EQ(many.mesh.positions, one.mesh.positions) << threads << " threads";
    EXPECT_EQ(many.mesh.face_start, one.mesh.face_start) << threads << " threads";
    EXPECT_EQ(many.mesh.face_vertices, one.mesh.face_vertices) << threads << " threads";
    ASSERT_EQ(many.points.size(), one.points.size());
    for (std::size_t v = 0; v < one.points.size(); ++v) EXPECT_EQ(many.points[v].element, one.points[v].element);
    EXPECT_EQ(many.stats.after.inverted, one.stats.after.inverted);
    EXPECT_EQ(many.stats.after.degenerate, one.stats.after.degenerate);
    EXPECT_EQ(many.stats.splits, one.stats.splits);
    EXPECT_EQ(many.stats.collapses, one.stats.collapses);
    EXPECT_EQ(many.stats.relocations, one.stats.relocations);
    EXPECT_EQ(many.stats.work, one.stats.work);
  }
}

// A repair pass judges again only the faces around the last pass's edits and
// keeps the other faces' verdicts. On the grid with defects (several passes,
// splits, collapses and moves) the repair must do what judging every face
// again did: these are the figures of that code (commit b7b0fa7).
TEST(RepairFaces, PassesThatKeepVerdictsRepairAsJudgingEveryFaceDid) {
  const TriMesh in = flat_input();
  std::vector<Index> inverted, degenerate;
  PolyMesh m = grid_with_defects(&inverted, &degenerate);
  auto pts = tags(m);
  std::vector<char> flags(m.num_vertices(), 0);
  const RepairFacesStats st = repair_faces(in, m, pts, flags);
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a of the face lists
  for (Index v : m.face_vertices) hash = (hash ^ v) * 1099511628211ULL;
  for (Index v : m.face_start) hash = (hash ^ v) * 1099511628211ULL;
  EXPECT_EQ(st.splits, 0u);
  EXPECT_EQ(st.collapses, 361u);
  EXPECT_EQ(st.relocations, 0u);
  EXPECT_EQ(st.work, 763638u);
  EXPECT_EQ(st.after.inverted.size(), 433u);
  EXPECT_TRUE(st.after.degenerate.empty());
  EXPECT_EQ(m.num_faces(), 3273u);
  EXPECT_EQ(m.num_vertices(), 3687u);
  EXPECT_EQ(hash, 1346838001767015968ULL);
  // What is left is what a fresh judgement finds.
  const FaceDefects fresh = find_face_defects(in, m);
  EXPECT_EQ(fresh.inverted, st.after.inverted);
  EXPECT_EQ(fresh.degenerate, st.after.degenerate);
}

// The degenerate length is a fraction of the bounding box of the vertices
// faces use; dissolve_valence_two computed that box again on its own and
// now asks the test for it.
TEST(FaceDefectTest, DiagonalIsOfTheVerticesFacesUse) {
  const TriMesh m = shapes::grid(2, 2).mesh();
  PolyMesh mesh;
  mesh.positions = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(100, 100, 100)};
  mesh.add_face({0, 1, 2});
  EXPECT_DOUBLE_EQ(FaceDefectTest(m, mesh).diagonal(), 5.0) << "vertex 3 is used by no face";
  PolyMesh empty;
  empty.positions = {Vec3(1, 2, 3)};
  EXPECT_EQ(FaceDefectTest(m, empty).diagonal(), 0.0);
}
