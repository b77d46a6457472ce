#include "hquad/mesh/tri_mesh.h"

#include <algorithm>
#include <numeric>
#include <string>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "hquad/errors.h"

namespace hquad {

namespace {

std::string edge_name(Index a, Index b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

}  // namespace

Vec3 TriMesh::face_vector_area(Index f) const {
  const Triangle& t = triangles_[f];
  return (positions_[t[1]] - positions_[t[0]]).cross(positions_[t[2]] - positions_[t[0]]);
}

Vec3 TriMesh::face_normal(Index f) const {
  const Vec3 n = face_vector_area(f);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

Index TriMesh::valence(Index v) const {
  Index n = 0;
  for_each_outgoing(v, [&](Index) { ++n; });
  // A boundary vertex has one more edge than outgoing halfedges: the incoming boundary one.
  return is_boundary_vertex(v) ? n + 1 : n;
}

TriMesh TriMesh::build(std::vector<Vec3> positions, std::vector<Triangle> triangles, Vec3 origin) {
  TriMesh m;
  m.positions_ = std::move(positions);
  m.triangles_ = std::move(triangles);
  m.origin_ = origin;
  const Index nv = m.num_vertices();
  const Index nf = m.num_faces();
  const Index nh = 3 * nf;

  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = m.triangles_[f];
    for (Index i = 0; i < 3; ++i)
      if (t[i] >= nv)
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(t[i]) +
                         " but there are only " + std::to_string(nv) + " vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw InputError("face " + std::to_string(f) + " repeats a vertex");
  }

  if (nv > 0) {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : m.positions_) box.extend(p);
    m.bbox_diagonal_ = box.diagonal().norm();
  }

  // Outgoing halfedges bucketed by their start vertex (CSR), so a twin is
  // found among the few halfedges leaving the other endpoint.
  std::vector<Index> start(nv + 1, 0);
  for (Index h = 0; h < nh; ++h) ++start[m.from(h) + 1];
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  // out_to: the far end of each, so the twin scans compare one array.
  std::vector<Index> out(nh), out_to(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index h = 0; h < nh; ++h) {
      out_to[fill[m.from(h)]] = m.to(h);
      out[fill[m.from(h)]++] = h;
    }
  }

  // The twins and the vertex fans are independent per halfedge and per
  // vertex: both cores take a share. A problem is noted per element and the
  // first in index order reported, so the message does not depend on the
  // thread count.
  enum : unsigned char { kOk, kThirdFace, kSameDirection, kManyFans };
  std::vector<unsigned char> problem(std::max(nh, nv), kOk);
  m.twin_.assign(nh, kInvalid);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nh, 8192), [&](const tbb::blocked_range<Index>& r) {
    for (Index h = r.begin(); h != r.end(); ++h) {
      const Index a = m.from(h), b = m.to(h);
      Index twin = kInvalid, same = 0;
      bool third = false;
      for (Index k = start[b]; k < start[b + 1]; ++k) {
        if (out_to[k] == a) {
          if (twin != kInvalid) third = true;
          twin = out[k];
        }
      }
      for (Index k = start[a]; k < start[a + 1]; ++k)
        if (out_to[k] == b) ++same;
      m.twin_[h] = twin;
      problem[h] = third ? kThirdFace : same > 1 ? kSameDirection : kOk;
    }
  });
  for (Index h = 0; h < nh; ++h) {
    if (problem[h] == kOk) continue;
    const Index a = m.from(h), b = m.to(h);
    if (problem[h] == kThirdFace)
      throw TopologyError("non-manifold " + edge_name(a, b) + ": more than two faces share it");
    throw TopologyError((m.twin_[h] != kInvalid ? "non-manifold " : "inconsistently oriented ") + edge_name(a, b) +
                        ": two faces use it in the same direction");
  }
  Index edges = 0;
  for (Index h = 0; h < nh; ++h)
    if (m.twin_[h] == kInvalid || h < m.twin_[h]) ++edges;
  m.num_edges_ = edges;

  // vertex -> outgoing halfedge: the boundary one if any, so CCW walks are complete.
  m.vertex_he_.assign(nv, kInvalid);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv, 8192), [&](const tbb::blocked_range<Index>& r) {
    for (Index v = r.begin(); v != r.end(); ++v) {
      Index he = kInvalid;
      for (Index k = start[v]; k < start[v + 1]; ++k) {
        const Index h = out[k];
        if (he == kInvalid || m.twin_[h] == kInvalid) he = h;
        if (m.twin_[h] == kInvalid) break;
      }
      m.vertex_he_[v] = he;
      // A manifold vertex has exactly one fan: the walk must see every outgoing halfedge.
      const Index count = start[v + 1] - start[v];
      Index seen = 0, boundary_out = 0;
      for (Index k = start[v]; k < start[v + 1]; ++k)
        if (m.twin_[out[k]] == kInvalid) ++boundary_out;
      m.for_each_outgoing(v, [&](Index) { ++seen; });
      problem[v] = seen != count || boundary_out > 1 ? kManyFans : kOk;
    }
  });
  for (Index v = 0; v < nv; ++v)
    if (problem[v] != kOk)
      throw TopologyError("non-manifold vertex " + std::to_string(v) + ": its faces form more than one fan");

  // Components by flood fill over twins.
  m.face_component_.assign(nf, kInvalid);
  std::vector<Index> stack;
  Index nc = 0;
  for (Index seed = 0; seed < nf; ++seed) {
    if (m.face_component_[seed] != kInvalid) continue;
    m.face_component_[seed] = nc;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (Index i = 0; i < 3; ++i) {
        const Index t = m.twin_[3 * f + i];
        if (t != kInvalid && m.face_component_[t / 3] == kInvalid) {
          m.face_component_[t / 3] = nc;
          stack.push_back(t / 3);
        }
      }
    }
    ++nc;
  }
  m.num_components_ = nc;
  m.vertex_component_.assign(nv, kInvalid);
  for (Index v = 0; v < nv; ++v)
    if (m.vertex_he_[v] != kInvalid) m.vertex_component_[v] = m.face_component_[m.vertex_he_[v] / 3];

  // Boundary loops: from a boundary halfedge a->b the next one leaves b.
  std::vector<char> on_loop(nh, 0);
  for (Index h0 = 0; h0 < nh; ++h0) {
    if (m.twin_[h0] != kInvalid || on_loop[h0]) continue;
    std::vector<Index> loop;
    Index h = h0;
    do {
      HQUAD_ASSERT(!on_loop[h], "boundary loop revisits a halfedge");
      on_loop[h] = 1;
      loop.push_back(h);
      h = m.vertex_he_[m.to(h)];
    } while (h != h0);
    m.boundary_loops_.push_back(std::move(loop));
  }

  m.component_info_.assign(nc, ComponentInfo{});
  for (Index v = 0; v < nv; ++v)
    if (m.vertex_component_[v] != kInvalid) ++m.component_info_[m.vertex_component_[v]].vertices;
  for (Index f = 0; f < nf; ++f) ++m.component_info_[m.face_component_[f]].faces;
  for (Index h = 0; h < nh; ++h)
    if (m.twin_[h] == kInvalid || h < m.twin_[h]) ++m.component_info_[m.face_component_[h / 3]].edges;
  for (Index l = 0; l < m.boundary_loops_.size(); ++l) ++m.component_info_[m.loop_component(l)].boundary_loops;
  for (ComponentInfo& c : m.component_info_) {
    c.euler_characteristic = long(c.vertices) - long(c.edges) + long(c.faces);
    c.genus = (2 - c.euler_characteristic - long(c.boundary_loops)) / 2;
  }
  return m;
}

PolyMesh to_poly_mesh(const TriMesh& mesh) {
  PolyMesh p;
  p.positions.reserve(mesh.num_vertices());
  for (const Vec3& x : mesh.positions()) p.positions.push_back(x + mesh.origin());
  p.face_vertices.reserve(3 * std::size_t(mesh.num_faces()));
  p.face_start.reserve(std::size_t(mesh.num_faces()) + 1);
  for (const Triangle& t : mesh.triangles()) p.add_face(t.data(), 3);
  return p;
}

}  // namespace hquad
