#include "hquad/trace/surface_point.h"

#include "hquad/errors.h"

namespace hquad {

SurfacePoint SurfacePoint::on_edge(const TriMesh& m, Index h, double t) {
  const Index c = m.canonical(h);
  return {Kind::Edge, c, c == h ? t : 1.0 - t, Vec3::Zero()};
}

Vec3 SurfacePoint::position(const TriMesh& m) const {
  switch (kind) {
    case Kind::Vertex:
      return m.position(element);
    case Kind::Edge:
      return (1.0 - t) * m.position(m.from(element)) + t * m.position(m.to(element));
    case Kind::Face: {
      const Triangle& tri = m.triangle(element);
      return bary[0] * m.position(tri[0]) + bary[1] * m.position(tri[1]) + bary[2] * m.position(tri[2]);
    }
  }
  return Vec3::Zero();
}

double SurfacePoint::interpolate(const TriMesh& m, const VertexData<double>& v) const {
  switch (kind) {
    case Kind::Vertex:
      return v[element];
    case Kind::Edge:
      return (1.0 - t) * v[m.from(element)] + t * v[m.to(element)];
    case Kind::Face: {
      const Triangle& tri = m.triangle(element);
      return bary[0] * v[tri[0]] + bary[1] * v[tri[1]] + bary[2] * v[tri[2]];
    }
  }
  return 0.0;
}

Vec3 SurfacePoint::bary_in(const TriMesh& m, Index f) const {
  const Triangle& tri = m.triangle(f);
  Vec3 b = Vec3::Zero();
  switch (kind) {
    case Kind::Vertex:
      for (int i = 0; i < 3; ++i)
        if (tri[i] == element) b[i] = 1.0;
      break;
    case Kind::Edge: {
      const Index a = m.from(element), c = m.to(element);
      for (int i = 0; i < 3; ++i) {
        if (tri[i] == a) b[i] = 1.0 - t;
        if (tri[i] == c) b[i] = t;
      }
      break;
    }
    case Kind::Face:
      b = bary;
      break;
  }
  return b;
}

void SurfacePoint::validate(const TriMesh& m) const {
  switch (kind) {
    case Kind::Vertex:
      HQUAD_ASSERT(element < m.num_vertices(), "surface point: vertex out of range");
      break;
    case Kind::Edge:
      HQUAD_ASSERT(element < m.num_halfedges() && t >= 0.0 && t <= 1.0, "surface point: bad edge point");
      break;
    case Kind::Face:
      HQUAD_ASSERT(element < m.num_faces() && bary.minCoeff() >= -1e-12 && std::abs(bary.sum() - 1.0) < 1e-9,
                   "surface point: bad face point");
      break;
  }
}

Index component_of(const TriMesh& m, const SurfacePoint& p) {
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex:
      return m.vertex_component(p.element);
    case SurfacePoint::Kind::Edge:
      return m.face_component(TriMesh::face_of(p.element));
    case SurfacePoint::Kind::Face:
      return m.face_component(p.element);
  }
  return kInvalid;
}

Vec3 surface_normal(const TriMesh& m, const SurfacePoint& p) {
  Vec3 n = Vec3::Zero();
  switch (p.kind) {
    case SurfacePoint::Kind::Vertex:
      m.for_each_outgoing(p.element, [&](Index h) { n += m.face_vector_area(TriMesh::face_of(h)); });
      break;
    case SurfacePoint::Kind::Edge:
      n = m.face_normal(TriMesh::face_of(p.element));
      if (!m.is_boundary_halfedge(p.element)) n += m.face_normal(TriMesh::face_of(m.twin(p.element)));
      break;
    case SurfacePoint::Kind::Face:
      n = m.face_normal(p.element);
      break;
  }
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

}  // namespace hquad
