#include "hquad/io/write_mesh.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "hquad/errors.h"
#include "hquad/io/gltf_internal.h"
#include "hquad/io/staged_output.h"

namespace hquad {
namespace {

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// std::to_chars without a precision gives the shortest text that parses back
// to the same double, so text formats round-trip bit-exactly.
void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

template <class T>
void append_le(std::string& out, T v, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// The writers index positions by face_vertices: a broken mesh would make
// them read out of bounds or write a file no reader accepts. Such a mesh can
// only come from a bug in hquad, hence InternalError.
void check_mesh(const PolyMesh& mesh, const WriteOptions& options) {
  const std::size_t nv = mesh.num_vertices();
  HQUAD_ASSERT(!mesh.face_start.empty() && mesh.face_start.front() == 0 &&
                   mesh.face_start.back() == mesh.face_vertices.size(),
               "writing a mesh whose face offsets do not match its index array");
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    HQUAD_ASSERT(mesh.face_start[f + 1] >= mesh.face_start[f] + 3,
                 "writing a mesh whose face " + std::to_string(f) + " has fewer than 3 corners");
  for (const Index v : mesh.face_vertices)
    HQUAD_ASSERT(v < nv,
                 "writing a mesh with vertex index " + std::to_string(v) + " >= " + std::to_string(nv));
  for (std::size_t i = 0; i < nv; ++i)
    HQUAD_ASSERT(mesh.positions[i].allFinite(),
                 "writing a mesh whose vertex " + std::to_string(i) + " has a non-finite coordinate");
  if (options.vertex_scalar)
    HQUAD_ASSERT(options.vertex_scalar->size() == nv,
                 "vertex scalar has " + std::to_string(options.vertex_scalar->size()) +
                     " values but the mesh has " + std::to_string(nv) + " vertices");
}

std::string write_obj(const PolyMesh& mesh) {
  std::string out;
  out.reserve(mesh.num_vertices() * 64 + mesh.face_vertices.size() * 9 + mesh.num_faces() * 3 + 64);
  out += "# written by hquad: ";
  append_uint(out, mesh.num_vertices());
  out += " vertices, ";
  append_uint(out, mesh.num_faces());
  out += " faces\n";
  for (const Vec3& p : mesh.positions) {
    out += "v ";
    append_double(out, p.x());
    out += ' ';
    append_double(out, p.y());
    out += ' ';
    append_double(out, p.z());
    out += '\n';
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    out += 'f';
    const Index* c = mesh.face(f);
    for (Index k = 0; k < mesh.face_size(f); ++k) {
      out += ' ';
      append_uint(out, std::uint64_t{c[k]} + 1);  // OBJ counts from 1
    }
    out += '\n';
  }
  return out;
}

std::string write_off(const PolyMesh& mesh) {
  std::string out;
  out.reserve(mesh.num_vertices() * 64 + mesh.face_vertices.size() * 9 + mesh.num_faces() * 4 + 64);
  out += "OFF\n";
  append_uint(out, mesh.num_vertices());
  out += ' ';
  append_uint(out, mesh.num_faces());
  out += " 0\n";
  for (const Vec3& p : mesh.positions) {
    append_double(out, p.x());
    out += ' ';
    append_double(out, p.y());
    out += ' ';
    append_double(out, p.z());
    out += '\n';
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    append_uint(out, mesh.face_size(f));
    const Index* c = mesh.face(f);
    for (Index k = 0; k < mesh.face_size(f); ++k) {
      out += ' ';
      append_uint(out, c[k]);
    }
    out += '\n';
  }
  return out;
}

void check_scalar_name(const std::string& name) {
  bool ok = !name.empty() && name != "x" && name != "y" && name != "z";
  for (const char c : name)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) ok = false;
  if (!ok)
    throw OptionError("PLY scalar property name '" + name +
                      "' must be a single word without spaces, other than x, y and z");
}

std::string write_ply(const PolyMesh& mesh, const WriteOptions& options) {
  const std::vector<double>* scalar = options.vertex_scalar;
  if (scalar) check_scalar_name(options.scalar_name);
  std::size_t max_face = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    max_face = std::max<std::size_t>(max_face, mesh.face_size(f));
  // uchar lengths are what most tools expect; larger polygons need uint.
  const bool small_faces = max_face <= 255;

  std::string out;
  out += "ply\nformat ";
  out += options.binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by hquad\nelement vertex ";
  append_uint(out, mesh.num_vertices());
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (scalar) out += "property double " + options.scalar_name + "\n";
  out += "element face ";
  append_uint(out, mesh.num_faces());
  out += small_faces ? "\nproperty list uchar uint vertex_indices\n"
                     : "\nproperty list uint uint vertex_indices\n";
  out += "end_header\n";

  if (options.binary) {
    const bool swap = !host_little_endian();
    out.reserve(out.size() + mesh.num_vertices() * (scalar ? 32 : 24) + mesh.face_vertices.size() * 4 +
                mesh.num_faces() * 4);
    for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
      const Vec3& p = mesh.positions[i];
      append_le(out, p.x(), swap);
      append_le(out, p.y(), swap);
      append_le(out, p.z(), swap);
      if (scalar) append_le(out, (*scalar)[i], swap);
    }
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const Index n = mesh.face_size(f);
      if (small_faces)
        append_le(out, static_cast<std::uint8_t>(n), swap);
      else
        append_le(out, static_cast<std::uint32_t>(n), swap);
      const Index* c = mesh.face(f);
      for (Index k = 0; k < n; ++k) append_le(out, static_cast<std::uint32_t>(c[k]), swap);
    }
  } else {
    out.reserve(out.size() + mesh.num_vertices() * (scalar ? 80 : 60) + mesh.face_vertices.size() * 9 +
                mesh.num_faces() * 4);
    for (std::size_t i = 0; i < mesh.num_vertices(); ++i) {
      const Vec3& p = mesh.positions[i];
      append_double(out, p.x());
      out += ' ';
      append_double(out, p.y());
      out += ' ';
      append_double(out, p.z());
      if (scalar) {
        out += ' ';
        append_double(out, (*scalar)[i]);
      }
      out += '\n';
    }
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      append_uint(out, mesh.face_size(f));
      const Index* c = mesh.face(f);
      for (Index k = 0; k < mesh.face_size(f); ++k) {
        out += ' ';
        append_uint(out, c[k]);
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace

std::string write_mesh_to_string(const PolyMesh& mesh, MeshFormat format, const WriteOptions& options) {
  if (format == MeshFormat::Stl)
    throw InputError("writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb");
  check_mesh(mesh, options);
  switch (format) {
    case MeshFormat::Obj:
      return write_obj(mesh);
    case MeshFormat::Off:
      return write_off(mesh);
    case MeshFormat::Ply:
      return write_ply(mesh, options);
    case MeshFormat::Gltf:
      return io_internal::write_gltf(mesh, false);
    case MeshFormat::Glb:
      return io_internal::write_gltf(mesh, true);
    case MeshFormat::Stl:
      break;
  }
  throw InternalError("write_mesh_to_string: unknown format");
}

void write_mesh(const std::string& path, const PolyMesh& mesh, const WriteOptions& options) {
  const MeshFormat format = format_from_path(path);
  if (format == MeshFormat::Stl)
    throw InputError("'" + path +
                     "': writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb");
  // The whole file is built before anything touches the disk.
  write_file_atomically(path, write_mesh_to_string(mesh, format, options));
}

void write_file_atomically(const std::string& path, std::string_view content) {
  // One file staged alone: the same temporary, flush and rename as a run's
  // several outputs (io/staged_output.h).
  StagedOutput out;
  out.add(path, content);
  out.commit();
}

}  // namespace hquad
