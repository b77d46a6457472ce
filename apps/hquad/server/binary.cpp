// Binary arrays of the viewer's API.
#include "binary.h"

#include <cstdint>
#include <cstring>

namespace hquad_cli::server {
namespace {

// Appends little-endian words. Every target of hquad (x86-64, arm64) is
// little-endian, which the static_assert below holds us to, so the bytes of
// the native value are the wire format.
class Writer {
 public:
  explicit Writer(std::size_t bytes) { out_.reserve(bytes); }
  void u32(std::uint32_t v) { append(&v, 4); }
  void f32(double v) {
    const float f = static_cast<float>(v);
    append(&f, 4);
  }
  void vec3(const hquad::Vec3& p) {
    f32(p.x());
    f32(p.y());
    f32(p.z());
  }
  std::string take() { return std::move(out_); }

 private:
  void append(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the viewer's binary arrays are little-endian");

}  // namespace

std::string encode_prepared_mesh(const hquad::api::LoadedMesh& mesh) {
  const hquad::TriMesh& m = mesh.prepared.mesh;
  const std::size_t nv = m.num_vertices(), nt = m.num_faces();
  Writer w(8 + 4 * (3 * nv + 3 * nt + nv));
  w.u32(static_cast<std::uint32_t>(nv));
  w.u32(static_cast<std::uint32_t>(nt));
  for (hquad::Index v = 0; v < nv; ++v) w.vec3(m.position(v) + m.origin());
  for (hquad::Index f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) w.u32(m.triangle(f)[k]);
  for (hquad::Index v = 0; v < nv; ++v) w.u32(mesh.prepared.mesh_to_input[v]);
  return w.take();
}

std::string encode_values(const std::vector<double>& values) {
  Writer w(4 * values.size());
  for (double x : values) w.f32(x);
  return w.take();
}

std::string encode_poly_mesh(const hquad::PolyMesh& mesh) {
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  Writer w(8 + 4 * (3 * nv + nf + mesh.face_vertices.size()));
  w.u32(static_cast<std::uint32_t>(nv));
  w.u32(static_cast<std::uint32_t>(nf));
  for (const hquad::Vec3& p : mesh.positions) w.vec3(p);
  for (std::size_t f = 0; f < nf; ++f) w.u32(mesh.face_size(f));
  for (hquad::Index v : mesh.face_vertices) w.u32(v);
  return w.take();
}

std::string encode_lines(const std::vector<hquad::TracedLine>& lines) {
  std::size_t points = 0;
  for (const hquad::TracedLine& l : lines) points += l.points.size();
  Writer w(4 + 8 * lines.size() + 12 * points);
  w.u32(static_cast<std::uint32_t>(lines.size()));
  for (const hquad::TracedLine& l : lines) {
    w.u32(static_cast<std::uint32_t>(l.family));
    w.u32(static_cast<std::uint32_t>(l.points.size()));
    for (const hquad::Vec3& p : l.points) w.vec3(p);
  }
  return w.take();
}

}  // namespace hquad_cli::server
