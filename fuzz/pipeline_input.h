#pragma once
// Decodes the bytes of a fuzz_pipeline input into the mesh and the options it
// runs with: the bytes pick a base shape (grid, closed box-sphere or torus of
// a few cells), move its vertices, and apply a few edits (delete, flip or
// pinch faces, merge or duplicate vertices). Shared by the harness and by the
// tests that replay its findings, so both see the same mesh.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/prepare.h"
#include "hquad/remesh.h"

namespace hquad_fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  std::uint8_t next() { return i_ < n_ ? d_[i_++] : 0; }
  bool done() const { return i_ >= n_; }
  int range(int lo, int hi) { return lo + next() % (hi - lo + 1); }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
};

using hquad::Index;
using hquad::PolyMesh;
using hquad::Vec3;

// Grid of (nx+1) x (ny+1) vertices on the plane; if `wrap_x` / `wrap_y` the
// grid is closed into a cylinder / torus embedded in 3D.
inline PolyMesh torus_like(int nx, int ny, bool wrap_x, bool wrap_y) {
  PolyMesh m;
  const int vx = wrap_x ? nx : nx + 1, vy = wrap_y ? ny : ny + 1;
  const double pi = std::acos(-1.0);
  for (int j = 0; j < vy; ++j)
    for (int i = 0; i < vx; ++i) {
      const double a = 2 * pi * i / nx, b = 2 * pi * j / ny;
      if (wrap_x && wrap_y)
        m.positions.emplace_back((2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b));
      else if (wrap_x)
        m.positions.emplace_back(std::cos(a), std::sin(a), double(j) / ny * 2);
      else
        m.positions.emplace_back(double(i) / nx, double(j) / ny, 0.0);
    }
  auto id = [&](int i, int j) { return Index((j % vy) * vx + (i % vx)); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

// A closed cube of n x n quads per side projected towards a sphere.
inline PolyMesh box_sphere(int n) {
  PolyMesh m;
  std::vector<std::vector<Index>> faces;
  auto add = [&](Vec3 p) {
    for (Index k = 0; k < m.positions.size(); ++k)
      if ((m.positions[k] - p).norm() < 1e-9) return k;
    m.positions.push_back(p);
    return Index(m.positions.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          Index q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            const double u = -1 + 2.0 * (i + di[c]) / n, v = -1 + 2.0 * (j + dj[c]) / n;
            Vec3 p;
            p[axis] = side;
            p[(axis + 1) % 3] = u;
            p[(axis + 2) % 3] = v;
            q[c] = add(p.normalized() * 0.5 + p * 0.5);
          }
          if (side < 0) std::swap(q[1], q[3]);
          m.add_face(q, 4);
        }
  return m;
}

struct PipelineInput {
  PolyMesh mesh;
  hquad::PrepareOptions prepare;
  hquad::RemeshOptions remesh;
};

inline PipelineInput decode_pipeline_input(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  PolyMesh m;
  const int kind = b.range(0, 3);
  const int nx = b.range(1, 6), ny = b.range(1, 6);
  if (kind == 0) m = torus_like(nx, ny, false, false);
  else if (kind == 1) m = torus_like(std::max(nx, 3), ny, true, false);
  else if (kind == 2) m = torus_like(std::max(nx, 3), std::max(ny, 3), true, true);
  else m = box_sphere(nx);
  const double amp = b.next() / 255.0 * 0.5;
  for (Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] += amp * (b.next() / 255.0 - 0.5);
  const double scale = std::pow(10.0, b.range(-8, 8));
  for (Vec3& p : m.positions) p *= scale;

  // Edits.
  const int edits = b.range(0, 4);
  for (int e = 0; e < edits && m.num_faces() > 0; ++e) {
    const int op = b.range(0, 4);
    const std::size_t f = b.next() % m.num_faces();
    std::vector<Index> corners(m.face(f), m.face(f) + m.face_size(f));
    const Index from = Index(b.next() % m.num_vertices()), to = corners[0];  // for op 4
    PolyMesh n;
    n.positions = m.positions;
    for (std::size_t g = 0; g < m.num_faces(); ++g) {
      std::vector<Index> c(m.face(g), m.face(g) + m.face_size(g));
      if (g == f) {
        if (op == 0) continue;                            // delete a face
        if (op == 1) std::reverse(c.begin(), c.end());    // flip it
        if (op == 2) c[1] = c[0];                         // repeat a corner
        if (op == 3) {                                    // detach a corner (duplicate vertex)
          n.positions.push_back(n.positions[c[0]]);
          c[0] = Index(n.positions.size() - 1);
        }
      }
      if (op == 4) {  // merge two vertices everywhere
        for (Index& v : c)
          if (v == from) v = to;
      }
      n.add_face(c);
    }
    if (b.next() & 1) n.positions.push_back(Vec3(b.next(), b.next(), b.next()) * scale);  // isolated vertex
    m = std::move(n);
  }

  PipelineInput in;
  in.mesh = std::move(m);
  in.prepare.weld_tolerance = (b.next() & 3) == 0 ? 0.0 : 1e-7;
  in.remesh.target_vertices = std::size_t(b.range(8, 100));
  if (b.next() & 1) in.remesh.weights = hquad::LaplacianWeights::MeanValue;
  return in;
}

}  // namespace hquad_fuzz
