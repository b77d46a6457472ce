// Wavefront OBJ: `v` and `f` lines; everything else (vt, vn, g, usemtl, ...)
// is skipped. Parsed line by line over one buffer with std::from_chars.
#include <cmath>
#include <string>

#include "hquad/errors.h"
#include "hquad/io/readers_internal.h"

namespace hquad::io_internal {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// A keyword we may skip must look like one (letters, digits, '_'), so binary
// junk or another format's content is reported instead of silently ignored.
bool is_identifier(std::string_view k) {
  if (k.empty()) return false;
  const char c0 = k[0];
  if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z') || c0 == '_')) return false;
  for (char c : k)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_')) return false;
  return true;
}

class ObjParser {
 public:
  explicit ObjParser(const std::string& name) : name_(name) {}

  PolyMesh parse(std::string_view data) {
    data = skip_bom(data);
    if (data.empty()) fail_at_line(name_, 1, "file is empty");
    // A rough guess (about 30 bytes per element) avoids most regrowth on big
    // files; it is bounded by the file size, never by a count in the file.
    mesh_.positions.reserve(data.size() / 64);
    mesh_.face_vertices.reserve(data.size() / 16);
    mesh_.face_start.reserve(data.size() / 48);

    LineReader lines(data);
    std::string joined;
    std::string_view raw;
    while (lines.next(raw)) {
      line_ = lines.line_number();
      const char* p = raw.data();
      const char* end = p + raw.size();
      while (p < end && is_blank(*p)) ++p;
      if (p == end || *p == '#') continue;
      std::string_view content(p, static_cast<std::size_t>(end - p));
      if (content.back() == '\\') {
        // A trailing backslash continues the statement on the next line; the
        // joined statement keeps the line number where it started.
        joined.assign(content.data(), content.size() - 1);
        joined += ' ';
        std::string_view more;
        while (lines.next(more)) {
          if (!more.empty() && more.back() == '\\') {
            joined.append(more.data(), more.size() - 1);
            joined += ' ';
            continue;
          }
          joined.append(more.data(), more.size());
          break;
        }
        content = joined;
      }
      parse_statement(content);
    }

    const std::size_t nv = mesh_.positions.size();
    if (has_forward_ && max_forward_ >= nv)
      fail_at_line(name_, forward_line_,
                   "face refers to vertex " + std::to_string(max_forward_ + 1) +
                       " but the file defines only " + std::to_string(nv) + " vertices");
    if (nv == 0) fail_at_line(name_, lines.line_number(), "file has no vertices ('v' lines)");
    if (mesh_.num_faces() == 0)
      fail_at_line(name_, lines.line_number(),
                   "file has no faces ('f' lines); a surface mesh is needed, not only points or lines");
    return std::move(mesh_);
  }

 private:
  void parse_statement(std::string_view content) {
    const char* p = content.data();
    const char* end = p + content.size();
    const char* k = p;
    while (p < end && !is_blank(*p)) ++p;
    const std::string_view keyword(k, static_cast<std::size_t>(p - k));
    // Comments may follow data on the same line.
    if (const void* hash = std::memchr(p, '#', static_cast<std::size_t>(end - p)))
      end = static_cast<const char*>(hash);
    if (keyword == "v") {
      parse_vertex(p, end);
    } else if (keyword == "f" || keyword == "fo") {  // "fo" is the obsolete spelling of "f"
      parse_face(p, end);
    } else if (is_identifier(keyword)) {
      for (const char* q = p; q < end; ++q)
        if (is_binary_byte(*q))
          fail_at_line(name_, line_,
                       "binary data (byte " + quote(std::string_view(q, 1)) +
                           ") in a text OBJ file; is the file damaged or not an OBJ?");
    } else {
      fail_at_line(name_, line_,
                   "unexpected " + quote(keyword) +
                       " at the start of a line; an OBJ file has lines such as 'v x y z' and 'f 1 2 3'");
    }
  }

  void parse_vertex(const char* p, const char* end) {
    static const char* const kAxis[3] = {"x", "y", "z"};
    double xyz[3];
    const char* token[3];
    for (int k = 0; k < 3; ++k) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end)
        fail_at_line(
            name_, line_,
            "vertex has " + std::to_string(k) + " coordinates; a 'v' line needs three numbers x y z");
      token[k] = p;
      if (!parse_double(p, end, xyz[k]) || (p < end && !is_blank(*p)))
        fail_at_line(name_, line_,
                     std::string("expected a number for the ") + kAxis[k] + " coordinate, found " +
                         quote(token_at(token[k], end)));
    }
    // Anything after x y z (w, or r g b colours) is deliberately ignored.
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(xyz[k]))
        fail_at_line(name_, line_,
                     "vertex " + std::to_string(mesh_.positions.size() + 1) + " has a NaN or infinite " +
                         kAxis[k] + " coordinate " + quote(token_at(token[k], end)));
    if (mesh_.positions.size() >= kMaxElements)
      fail_at_line(name_, line_, "too many vertices (more than " + std::to_string(kMaxElements) + ")");
    mesh_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
  }

  void parse_face(const char* p, const char* end) {
    const std::size_t first = mesh_.face_vertices.size();
    const long long nv = static_cast<long long>(mesh_.positions.size());
    for (;;) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end) break;
      const char* start = p;
      long long i = 0;
      const IntParse r = parse_int(p, end, i);
      if (r == IntParse::NotANumber)
        fail_at_line(name_, line_, "expected a vertex index, found " + quote(token_at(start, end)));
      if (r == IntParse::TooLarge)
        fail_at_line(name_, line_, "vertex index " + quote(token_at(start, end)) + " is too large");
      // The texture and normal parts of i/t, i//n and i/t/n are skipped.
      if (p < end && *p == '/') {
        for (; p < end && !is_blank(*p); ++p)
          if (!(*p == '/' || *p == '-' || *p == '+' || is_digit(*p)))
            fail_at_line(
                name_, line_,
                "bad face corner " + quote(token_at(start, end)) + "; expected i, i/t, i//n or i/t/n");
      } else if (p < end && !is_blank(*p)) {
        fail_at_line(name_, line_,
                     "bad face corner " + quote(token_at(start, end)) + "; expected i, i/t, i//n or i/t/n");
      }
      Index v = 0;
      if (i > 0) {
        if (static_cast<unsigned long long>(i) > kMaxElements)
          fail_at_line(name_, line_,
                       "face refers to vertex " + std::to_string(i) + " but only " + std::to_string(nv) +
                           " vertices are defined");
        v = static_cast<Index>(i - 1);
        // OBJ defines vertices before faces, but tolerate forward references
        // and check them once all vertices are known.
        if (i > nv && (!has_forward_ || v > max_forward_)) {
          has_forward_ = true;
          max_forward_ = v;
          forward_line_ = line_;
        }
      } else if (i < 0) {
        if (i < -nv)
          fail_at_line(name_, line_,
                       "relative vertex index " + std::to_string(i) +
                           " reaches before the first vertex (only " + std::to_string(nv) +
                           " vertices are defined above this line)");
        v = static_cast<Index>(nv + i);
      } else {
        fail_at_line(name_, line_,
                     "vertex index 0 is invalid; OBJ counts vertices from 1 (or backwards from -1)");
      }
      if (mesh_.face_vertices.size() >= kMaxElements)
        fail_at_line(name_, line_, "too many face corners (more than " + std::to_string(kMaxElements) + ")");
      mesh_.face_vertices.push_back(v);
    }
    const std::size_t n = mesh_.face_vertices.size() - first;
    if (n < 3)
      fail_at_line(name_, line_, "face has " + std::to_string(n) + " vertices; a face needs at least 3");
    mesh_.face_start.push_back(static_cast<Index>(mesh_.face_vertices.size()));
  }

  const std::string& name_;
  PolyMesh mesh_;
  std::size_t line_ = 1;
  bool has_forward_ = false;
  Index max_forward_ = 0;
  std::size_t forward_line_ = 0;
};

}  // namespace

PolyMesh read_obj(std::string_view data, const std::string& name) { return ObjParser(name).parse(data); }

}  // namespace hquad::io_internal
