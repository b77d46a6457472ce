#pragma once
// The page's files: where they are found, and which request path may name
// which file (only files inside the page's folder, whatever the path says).
#include <optional>
#include <string>

namespace hquad_cli::server {

/// The folder holding index.html: `web_dir` when given (even if it has no
/// index.html, so a typo shows as "no page"), else `<exe dir>/web`, else
/// `<exe dir>/../share/hquad/web`. Empty when none has an index.html.
std::string find_web_dir(const std::string& web_dir, const std::string& exe_path);

/// What a request path names.
struct StaticFile {
  int status = 200;      ///< 200, or 400 (a malformed or escaping path) / 404 (no such file)
  std::string path;      ///< the file, when 200
  std::string mime;      ///< its Content-Type
  std::string error;     ///< the reason, when not 200
};

/// The file `request_path` (already percent-decoded, starting with '/')
/// names under `root`: "/" is index.html; a path with a ".." or "."
/// segment, a backslash, a NUL or a control character is 400; one that does
/// not resolve (after symlinks) to a regular file inside `root` is 404.
StaticFile resolve_static(const std::string& root, const std::string& request_path);

/// The Content-Type of a file name's extension (text/html, application/javascript, ...).
std::string mime_type(const std::string& path);

}  // namespace hquad_cli::server
