// The page's files.
#include "static_files.h"

#include <filesystem>
#include <map>

namespace hquad_cli::server {
namespace {

namespace fs = std::filesystem;

bool has_index(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "index.html", ec);
}

// Whether `p` is `root` or below it, comparing whole path elements (so
// /a/web2 is not inside /a/web).
bool inside(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

}  // namespace

std::string find_web_dir(const std::string& web_dir, const std::string& exe_path) {
  if (!web_dir.empty()) return has_index(web_dir) ? fs::absolute(web_dir).lexically_normal().string() : "";
  const fs::path exe_dir = fs::path(exe_path).parent_path();
  for (const fs::path& d : {exe_dir / "web", exe_dir / ".." / "share" / "hquad" / "web"})
    if (has_index(d)) return fs::absolute(d).lexically_normal().string();
  return "";
}

StaticFile resolve_static(const std::string& root, const std::string& request_path) {
  StaticFile out;
  const auto bad = [&out](int status, const std::string& why) {
    out.status = status;
    out.error = why;
    return out;
  };
  if (request_path.empty() || request_path[0] != '/') return bad(400, "the path must start with '/'");
  for (const char c : request_path)
    if (c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return bad(400, "the path holds a backslash or a control character");
  std::string rel = request_path.substr(1);
  // Every element is checked, so "a/../../x" and an encoded "%2e%2e" (the
  // path arrives decoded) never leave the folder.
  std::size_t start = 0;
  while (start <= rel.size()) {
    const std::size_t end = std::min(rel.find('/', start), rel.size());
    const std::string part = rel.substr(start, end - start);
    if (part == ".." || part == ".") return bad(400, "the path may not contain '.' or '..' elements");
    start = end + 1;
  }
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  std::error_code ec;
  const fs::path root_real = fs::canonical(root, ec);
  if (ec) return bad(404, "the page's folder is gone");
  const fs::path file = fs::weakly_canonical(root_real / rel, ec);
  if (ec || !inside(file, root_real)) return bad(404, "no such file: " + request_path);
  if (!fs::is_regular_file(file, ec)) return bad(404, "no such file: " + request_path);
  out.path = file.string();
  out.mime = mime_type(out.path);
  return out;
}

std::string mime_type(const std::string& path) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "application/javascript; charset=utf-8"},
      {".mjs", "application/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
      {".map", "application/json"}, {".json", "application/json"}, {".png", "image/png"},
      {".svg", "image/svg+xml"}, {".ico", "image/x-icon"}, {".wasm", "application/wasm"},
      {".txt", "text/plain; charset=utf-8"}};
  const auto it = types.find(fs::path(path).extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace hquad_cli::server
