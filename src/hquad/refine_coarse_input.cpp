#include "hquad/refine_coarse_input.h"

#include <algorithm>
#include <cmath>

#include "hquad/errors.h"

namespace hquad {

namespace {

double median_edge_length(const TriMesh& m) {
  std::vector<double> len;
  len.reserve(3 * std::size_t(m.num_faces()));
  for (Index h = 0; h < 3 * m.num_faces(); ++h)
    if (m.canonical(h) == h) len.push_back((m.position(m.to(h)) - m.position(m.from(h))).norm());
  if (len.empty()) return 0;
  std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
  return len[len.size() / 2];
}

// One 1-to-4 split of `m`; `bary` (per face, its corners in the input face)
// is carried along.
void split_once(const TriMesh& m, std::vector<Vec3>& positions, std::vector<Triangle>& tris,
                std::vector<Index>& parent, std::vector<std::array<Vec3, 3>>& bary, VertexData<double>& u) {
  positions.assign(m.positions().begin(), m.positions().end());
  std::vector<Index> mid(3 * std::size_t(m.num_faces()), kInvalid);
  for (Index h = 0; h < 3 * m.num_faces(); ++h) {
    if (m.canonical(h) != h) continue;
    const Index a = m.from(h), b = m.to(h);
    const Index v = Index(positions.size());
    positions.push_back(0.5 * (m.position(a) + m.position(b)));
    u.push_back(0.5 * (u[a] + u[b]));
    mid[h] = v;
    if (m.twin(h) != kInvalid) mid[m.twin(h)] = v;
  }
  std::vector<Triangle> out;
  std::vector<Index> out_parent;
  std::vector<std::array<Vec3, 3>> out_bary;
  out.reserve(4 * tris.size());
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    // Midpoint of the edge from corner i to corner i + 1.
    const Index m0 = mid[3 * f], m1 = mid[3 * f + 1], m2 = mid[3 * f + 2];
    const std::array<Vec3, 3>& B = bary[f];
    const Vec3 b01 = 0.5 * (B[0] + B[1]), b12 = 0.5 * (B[1] + B[2]), b20 = 0.5 * (B[2] + B[0]);
    const Triangle kids[4] = {{t[0], m0, m2}, {m0, t[1], m1}, {m2, m1, t[2]}, {m0, m1, m2}};
    const std::array<Vec3, 3> kid_bary[4] = {{B[0], b01, b20}, {b01, B[1], b12}, {b20, b12, B[2]}, {b01, b12, b20}};
    for (int k = 0; k < 4; ++k) {
      out.push_back(kids[k]);
      out_parent.push_back(parent[f]);
      out_bary.push_back(kid_bary[k]);
    }
  }
  tris = std::move(out);
  parent = std::move(out_parent);
  bary = std::move(out_bary);
}

}  // namespace

int coarse_input_levels(const TriMesh& m, double h, const CoarseInputOptions& o) {
  if (!(h > 0)) return 0;
  const double e = median_edge_length(m);
  if (!(e > o.coarse_edges * h)) return 0;
  int levels = 0;
  std::size_t faces = m.num_faces();
  while (e / double(1 << levels) > o.target_edges * h && levels < o.max_levels && 4 * faces <= o.max_faces) {
    ++levels;
    faces *= 4;
  }
  return levels;
}

RefinedInput refine_input(const PreparedMesh& input, const VertexData<double>& u, int levels) {
  const TriMesh& m = input.mesh;
  if (u.size() != m.num_vertices()) throw InternalError("refine_input: field has the wrong size");
  RefinedInput r;
  r.u = u;
  std::vector<Index> parent(m.num_faces());
  std::vector<std::array<Vec3, 3>> bary(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    parent[f] = f;
    bary[f] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  }
  TriMesh cur = m;
  for (int l = 0; l < levels; ++l) {
    std::vector<Vec3> positions;
    std::vector<Triangle> tris = cur.triangles();
    split_once(cur, positions, tris, parent, bary, r.u);
    cur = TriMesh::build(std::move(positions), std::move(tris), m.origin());
  }
  r.vertex_corner.assign(cur.num_vertices(), {kInvalid, 0});
  for (Index f = 0; f < cur.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      if (r.vertex_corner[cur.triangle(f)[i]].first == kInvalid) r.vertex_corner[cur.triangle(f)[i]] = {f, i};
  r.prepared.mesh = std::move(cur);
  r.prepared.repairs = input.repairs;
  r.prepared.input_to_mesh = input.input_to_mesh;
  r.prepared.mesh_to_input = input.mesh_to_input;
  r.parent_face = std::move(parent);
  r.corner_bary = std::move(bary);
  return r;
}

SurfacePoint to_input_point(const TriMesh& input, const RefinedInput& refined, const SurfacePoint& p) {
  Index fine_face = kInvalid;
  Vec3 b = Vec3::Zero();
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex: {
      const auto [f, i] = refined.vertex_corner[p.element];
      fine_face = f;
      b[i] = 1;
      break;
    }
    case SurfacePoint::Kind::Edge: {
      fine_face = TriMesh::face_of(p.element);
      const int i = int(p.element % 3);
      b[i] = 1 - p.t;
      b[(i + 1) % 3] = p.t;
      break;
    }
    case SurfacePoint::Kind::Face:
      fine_face = p.element;
      b = p.bary;
      break;
  }
  const std::array<Vec3, 3>& B = refined.corner_bary[fine_face];
  const Vec3 ob = b[0] * B[0] + b[1] * B[1] + b[2] * B[2];
  const Index f = refined.parent_face[fine_face];
  // Corner values are dyadic fractions, so a point on an input edge or at an
  // input vertex has exact zeros here.
  int zeros = 0, zero = -1, one = -1;
  for (int i = 0; i < 3; ++i) {
    if (ob[i] == 0) {
      ++zeros;
      zero = i;
    } else {
      one = i;
    }
  }
  if (zeros >= 2) return SurfacePoint::at_vertex(input.triangle(f)[one]);
  if (zeros == 1) {
    const int a = (zero + 1) % 3, c = (zero + 2) % 3;
    return SurfacePoint::on_edge(input, 3 * f + Index(a), ob[c] / (ob[a] + ob[c]));
  }
  return SurfacePoint::in_face(f, ob);
}

}  // namespace hquad
