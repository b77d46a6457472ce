#include "hquad/api/outputs.h"

#include <unistd.h>

#include <filesystem>

#include "hquad/io/read_mesh.h"

namespace hquad::api {

void check_output_path(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw OutputError("cannot write '" + path + "': '" + dir.string() + "' is a file, not a folder");
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputError("cannot write '" + path + "': the folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("cannot write '" + path + "': the folder '" + dir.string() + "' is not writable");
  if (std::filesystem::is_directory(p, ec)) throw OutputError("cannot write '" + path + "': it is a folder");
}

void check_mesh_output_path(const std::string& path) {
  try {
    format_from_path(path);
  } catch (const InputError& e) {
    throw OutputError(e.what());
  }
  if (format_from_path(path) == MeshFormat::Stl)
    throw OutputError("'" + path + "': writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb");
  check_output_path(path);
}

std::string fill_placeholder(const std::string& pattern, const std::string& value) {
  std::string out = pattern;
  const auto pos = out.find("{}");
  if (pos != std::string::npos) out.replace(pos, 2, value);
  return out;
}

}  // namespace hquad::api
