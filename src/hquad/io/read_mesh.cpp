#include "hquad/io/read_mesh.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "hquad/errors.h"
#include "hquad/io/gltf_internal.h"
#include "hquad/io/readers_internal.h"

namespace hquad {

namespace io_internal {

void fail_at_line(const std::string& name, std::size_t line, const std::string& problem) {
  throw InputError(name + ":" + std::to_string(line) + ": " + problem);
}

void fail_at_byte(const std::string& name, std::size_t offset, const std::string& problem) {
  throw InputError(name + ": byte " + std::to_string(offset) + ": " + problem);
}

std::string quote(std::string_view token) {
  // Tokens come from untrusted files: keep messages one short printable line.
  constexpr std::size_t kMaxShown = 24;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'') {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

bool equals_keyword(std::string_view token, std::string_view lower_keyword) {
  if (token.size() != lower_keyword.size()) return false;
  for (std::size_t i = 0; i < token.size(); ++i) {
    char c = token[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != lower_keyword[i]) return false;
  }
  return true;
}

}  // namespace io_internal

namespace {

std::string lower_ascii(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

[[noreturn]] void throw_io(const std::string& what, const std::string& path, int err) {
  throw IoError("cannot " + what + " '" + path + "': " + std::generic_category().message(err));
}

}  // namespace

MeshFormat format_from_path(const std::string& path) {
  // Look only at the file name, so a dot in a folder name is not an extension.
  const std::size_t slash = path.find_last_of('/');
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = file.find_last_of('.');
  const std::string ext = dot == std::string::npos ? std::string() : lower_ascii(file.substr(dot));
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext == ".gltf") return MeshFormat::Gltf;
  if (ext == ".glb") return MeshFormat::Glb;
  throw InputError("'" + path + "': unknown mesh format" +
                   (ext.empty() ? std::string(" (no file extension)") : " '" + ext + "'") +
                   "; use a file ending in .obj, .off, .ply, .stl, .gltf or .glb");
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::Obj:
      return "obj";
    case MeshFormat::Off:
      return "off";
    case MeshFormat::Ply:
      return "ply";
    case MeshFormat::Stl:
      return "stl";
    case MeshFormat::Gltf:
      return "gltf";
    case MeshFormat::Glb:
      return "glb";
  }
  return "unknown";
}

std::string read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_io("open", path, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw_io("read", path, err);
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw_io("read", path, EISDIR);
  }
  std::string data;
  // The size is only a hint (pipes report 0; a file may grow): reading until
  // EOF decides. One spare byte lets the final zero-length read happen
  // without doubling the buffer of a file whose size was right.
  if (S_ISREG(st.st_mode) && st.st_size > 0) data.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t used = 0;
  for (;;) {
    if (used == data.size()) data.resize(data.empty() ? 65536 : data.size() * 2);
    const ssize_t n = ::read(fd, data.data() + used, data.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw_io("read", path, err);
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  data.resize(used);
  return data;
}

namespace {

PolyMesh read_any(std::string_view data, MeshFormat format, const std::string& name_for_errors,
                  std::vector<double>* vertex_scalar, const std::string& scalar_name, const std::string* gltf_dir) {
  if (vertex_scalar && format != MeshFormat::Ply)
    throw InputError(name_for_errors + ": a vertex scalar ('" + scalar_name +
                     "') can only be read from a PLY file, not from " + format_name(format));
  switch (format) {
    case MeshFormat::Obj:
      return io_internal::read_obj(data, name_for_errors);
    case MeshFormat::Off:
      return io_internal::read_off(data, name_for_errors);
    case MeshFormat::Ply:
      return io_internal::read_ply(data, name_for_errors, vertex_scalar, scalar_name);
    case MeshFormat::Stl:
      return io_internal::read_stl(data, name_for_errors);
    case MeshFormat::Gltf:
    case MeshFormat::Glb:
      return io_internal::read_gltf(data, name_for_errors, gltf_dir);
  }
  throw InternalError("read_mesh_from_buffer: unknown format");
}

}  // namespace

PolyMesh read_mesh_from_buffer(std::string_view data, MeshFormat format, const std::string& name_for_errors,
                               std::vector<double>* vertex_scalar, const std::string& scalar_name) {
  return read_any(data, format, name_for_errors, vertex_scalar, scalar_name, nullptr);
}

PolyMesh read_mesh_from_buffer(std::string_view data, MeshFormat format, const std::string& name_for_errors) {
  return read_mesh_from_buffer(data, format, name_for_errors, nullptr, std::string());
}

PolyMesh read_mesh(const std::string& path, std::vector<double>* vertex_scalar,
                   const std::string& scalar_name) {
  // Decide the format first: an unsupported extension fails before any I/O.
  const MeshFormat format = format_from_path(path);
  const std::string data = read_file(path);
  // glTF's external buffers are read from the file's own folder.
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
  return read_any(data, format, path, vertex_scalar, scalar_name, &dir);
}

PolyMesh read_mesh(const std::string& path) { return read_mesh(path, nullptr, std::string()); }

}  // namespace hquad
