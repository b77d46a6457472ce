// Feature chains that end on a boundary loop (issue 12): their corners on
// the rim and the faces between a chain and the rim.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>

#include "hquad/extract/flow_graph.h"
#include "shapes.h"

using namespace hquad;

namespace {

struct Counts {
  long euler = 0;
  std::size_t boundary_edges = 0;
};

Counts count(const PolyMesh& p) {
  std::map<std::pair<Index, Index>, int> uses;
  for (std::size_t f = 0; f < p.num_faces(); ++f) {
    const Index* c = p.face(f);
    const Index n = p.face_size(f);
    for (Index i = 0; i < n; ++i) ++uses[std::minmax(c[i], c[(i + 1) % n])];
  }
  Counts k;
  for (const auto& e : uses) k.boundary_edges += e.second == 1;
  k.euler = long(p.num_vertices()) - long(uses.size()) + long(p.num_faces());
  return k;
}

}  // namespace

// A crease that leaves the rim, runs beside it one input edge away and comes
// back to it: its two corners are spliced into the rim edge that spans them
// (GraphBuilder::splice_into_rim), so the face between the chain and the rim
// is that one rim edge and the chain, all within a tenth of the spacing of
// the rim edge. The sliver rule drops the one edge of such a face that is not
// on a chain; here that is the rim edge, and dropping it opened the hole into
// the face: the unit square came out with no boundary at all. (The octopus
// cut about y lost a seam loop that way, and its mirrored output kept a
// boundary loop on a closed input.) The rim edge stays, and the output is a
// disk with its boundary.
TEST(RimFeatures, AChainBesideTheRimNeverOpensIt) {
  const int n = 20;
  const shapes::Shape s = shapes::grid(n, n);
  const TriMesh m = s.mesh();
  ASSERT_EQ(m.boundary_loops().size(), 1u);
  auto id = [&](int i, int j) { return Index(j * (n + 1) + i); };
  FeatureChain c;
  c.vertices.push_back(id(6, 0));
  for (int i = 6; i <= 10; ++i) c.vertices.push_back(id(i, 1));
  c.vertices.push_back(id(10, 0));
  for (std::size_t k = 0; k + 1 < c.vertices.size(); ++k)
    c.length += (m.position(c.vertices[k + 1]) - m.position(c.vertices[k])).norm();
  FeatureSkeleton feat;
  feat.chains.push_back(c);
  feat.corners = {id(6, 0), id(10, 0)};
  std::sort(feat.corners.begin(), feat.corners.end());
  feat.vertex_chain.assign(m.num_vertices(), kInvalid);
  for (Index v : c.vertices) feat.vertex_chain[v] = 0;
  VertexData<double> u(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) u[v] = m.position(v).x();
  const FaceData<Vec3> g2(m.num_faces(), Vec3(0, 1, 0));
  const VertexData<double> h(m.num_vertices(), 1.0);  // the chain is 0.05 from the rim: a sliver
  const ExtractResult r = extract_mesh(m, u, g2, FlowNet{}, CriticalSeeds{}, h, ExtractOptions{}, &feat);
  const Counts k = count(r.mesh);
  EXPECT_GT(k.boundary_edges, 0u) << "the square's boundary is kept";
  EXPECT_EQ(k.euler, 1) << "a disk";
  // Both corners are output vertices on the output's boundary.
  std::map<std::pair<Index, Index>, int> uses;
  for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) {
    const Index* cv = r.mesh.face(f);
    const Index sz = r.mesh.face_size(f);
    for (Index i = 0; i < sz; ++i) ++uses[std::minmax(cv[i], cv[(i + 1) % sz])];
  }
  std::vector<char> on_rim(r.mesh.num_vertices(), 0);
  for (const auto& e : uses)
    if (e.second == 1) on_rim[e.first.first] = on_rim[e.first.second] = 1;
  for (Index corner : feat.corners) {
    bool found = false;
    for (Index v = 0; v < r.vertex_points.size(); ++v) {
      const SurfacePoint& sp = r.vertex_points[v];
      if (sp.kind == SurfacePoint::Kind::Vertex && sp.element == corner) {
        found = true;
        EXPECT_TRUE(on_rim[v]) << "corner " << corner << " lies on the output's boundary";
      }
    }
    EXPECT_TRUE(found) << "corner " << corner << " is an output vertex";
  }
}
