// Object File Format: a header (OFF, COFF, NOFF, ...), the counts `V F E`,
// V vertex lines and F face lines `n i0 .. i(n-1) [colour]`. Parsed line by
// line; '#' starts a comment anywhere, blank lines are skipped.
#include <cmath>
#include <string>

#include "hquad/errors.h"
#include "hquad/io/readers_internal.h"

namespace hquad::io_internal {
namespace {

class OffParser {
 public:
  OffParser(std::string_view data, const std::string& name) : lines_(data), name_(name) {}

  PolyMesh parse() {
    std::string_view l;
    if (!next_content(l)) fail_at_line(name_, lines_.line_number(), "file is empty");

    const char* p = l.data();
    const char* end = p + l.size();
    const std::string_view keyword = token_at(p, end);
    std::string_view counts;
    if (!keyword.empty() && keyword.find_first_not_of("0123456789") == std::string_view::npos) {
      counts = l;  // tolerated: counts without the OFF keyword
    } else {
      check_keyword(keyword);
      p += keyword.size();
      while (p < end && is_blank(*p)) ++p;
      const std::string_view next = token_at(p, end);
      if (equals_keyword(next, "binary"))
        fail_at_line(name_, lines_.line_number(),
                     "binary OFF is not supported; convert it to ASCII OFF or to PLY");
      counts = std::string_view(p, static_cast<std::size_t>(end - p));
      if (counts.empty() && !next_content(counts))
        fail_at_line(name_, lines_.line_number(),
                     "file ends after the OFF keyword; expected the counts 'V F E'");
    }
    const std::size_t counts_line = lines_.line_number();
    const std::size_t nv = parse_count(counts, 0, "vertex");
    const std::size_t nf = parse_count(counts, 1, "face");
    if (nv == 0) fail_at_line(name_, counts_line, "file has no vertices (the header declares 0)");
    if (nf == 0) fail_at_line(name_, counts_line, "file has no faces (the header declares 0)");
    // Never allocate from an untrusted count: the shortest vertex line is
    // "0 0 0" plus a newline; a face line takes at least 2 bytes (a shorter
    // bound than a valid face's, so an invalid face gets its own message).
    const unsigned long long need = 6ull * nv + 2ull * nf - 1;
    if (need > lines_.bytes_left())
      fail_at_line(name_, counts_line,
                   "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                       " faces, which need at least " + std::to_string(need) + " bytes, but only " +
                       std::to_string(lines_.bytes_left()) +
                       " bytes follow; the file is truncated or the counts are wrong");

    PolyMesh mesh;
    mesh.positions.reserve(nv);
    mesh.face_start.reserve(nf + 1);
    mesh.face_vertices.reserve(3 * nf);
    for (std::size_t i = 0; i < nv; ++i) {
      if (!next_content(l))
        fail_at_line(name_, lines_.line_number(),
                     "file ends after " + std::to_string(i) + " of the " + std::to_string(nv) +
                         " vertices the header declares; the file is truncated");
      mesh.positions.push_back(parse_vertex(l, i));
    }
    for (std::size_t f = 0; f < nf; ++f) {
      if (!next_content(l))
        fail_at_line(name_, lines_.line_number(),
                     "file ends after " + std::to_string(f) + " of the " + std::to_string(nf) +
                         " faces the header declares; the file is truncated");
      parse_face(l, f, nv, mesh);
    }
    // Whatever follows the faces (edges, trailing junk) is not part of the surface.
    return mesh;
  }

 private:
  // Next line with comments removed and text left after trimming; false at EOF.
  bool next_content(std::string_view& out) {
    std::string_view raw;
    while (lines_.next(raw)) {
      const char* p = raw.data();
      const char* end = p + raw.size();
      if (const void* hash = std::memchr(p, '#', raw.size())) end = static_cast<const char*>(hash);
      while (p < end && is_blank(*p)) ++p;
      while (end > p && is_blank(*(end - 1))) --end;
      if (p < end) {
        out = std::string_view(p, static_cast<std::size_t>(end - p));
        return true;
      }
    }
    return false;
  }

  void check_keyword(std::string_view keyword) {
    const std::size_t line = lines_.line_number();
    if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF") {
      const std::string_view prefix = keyword.substr(0, keyword.size() - 3);
      // ST (texture), C (colour), N (normal) only add per-vertex columns,
      // which are ignored; 4 and n change the dimension.
      if (prefix.find_first_of("4n") != std::string_view::npos)
        fail_at_line(name_, line,
                     quote(keyword) + " (4D or n-dimensional OFF) is not supported; only 3D OFF");
      if (prefix.find_first_not_of("STCN") == std::string_view::npos) return;
    }
    fail_at_line(name_, line, "not an OFF file: it must start with 'OFF' (found " + quote(keyword) + ")");
  }

  std::size_t parse_count(std::string_view counts, int which, const char* what) {
    const char* p = counts.data();
    const char* end = p + counts.size();
    for (int k = 0;; ++k) {
      while (p < end && is_blank(*p)) ++p;
      const char* start = p;
      long long value = 0;
      const IntParse r = parse_int(p, end, value);
      const bool too_large = r == IntParse::TooLarge &&
                             token_at(start, end).find_first_not_of("+0123456789") == std::string_view::npos;
      if (!too_large && (r != IntParse::Ok || value < 0 || (p < end && !is_blank(*p))))
        fail_at_line(name_, lines_.line_number(),
                     std::string("expected the ") + what +
                         " count (a whole number >= 0) in the counts line 'V F E', found " +
                         (start == end ? std::string("nothing") : quote(token_at(start, end))));
      if (too_large) p += token_at(start, end).size();
      if (k == which) {
        if (too_large || static_cast<unsigned long long>(value) > kMaxElements)
          fail_at_line(name_, lines_.line_number(),
                       std::string("the ") + what + " count " + quote(token_at(start, end)) +
                           " is larger than hquad supports (" + std::to_string(kMaxElements) + ")");
        return static_cast<std::size_t>(value);
      }
    }
  }

  Vec3 parse_vertex(std::string_view l, std::size_t i) {
    static const char* const kAxis[3] = {"x", "y", "z"};
    const char* p = l.data();
    const char* end = p + l.size();
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end)
        fail_at_line(name_, lines_.line_number(),
                     "vertex " + std::to_string(i) + " has " + std::to_string(k) +
                         " coordinates; a vertex line needs three numbers x y z");
      const char* start = p;
      if (!parse_double(p, end, xyz[k]) || (p < end && !is_blank(*p)))
        fail_at_line(name_, lines_.line_number(),
                     "vertex " + std::to_string(i) + ": expected a number for the " + kAxis[k] +
                         " coordinate, found " + quote(token_at(start, end)));
      if (!std::isfinite(xyz[k]))
        fail_at_line(name_, lines_.line_number(),
                     "vertex " + std::to_string(i) + " has a NaN or infinite " + kAxis[k] + " coordinate " +
                         quote(token_at(start, end)));
    }
    return Vec3(xyz[0], xyz[1], xyz[2]);  // colour or normal columns after x y z are ignored
  }

  void parse_face(std::string_view l, std::size_t f, std::size_t nv, PolyMesh& mesh) {
    const std::size_t line = lines_.line_number();
    const char* p = l.data();
    const char* end = p + l.size();
    long long n = 0;
    const char* start = p;
    if (parse_int(p, end, n) != IntParse::Ok || (p < end && !is_blank(*p)))
      fail_at_line(name_, line,
                   "face " + std::to_string(f) + ": expected the number of vertices, found " +
                       quote(token_at(start, end)));
    if (n < 3)
      fail_at_line(
          name_, line,
          "face " + std::to_string(f) + " has " + std::to_string(n) + " vertices; a face needs at least 3");
    for (long long k = 0; k < n; ++k) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end)
        fail_at_line(name_, line,
                     "face " + std::to_string(f) + " declares " + std::to_string(n) +
                         " vertices but lists only " + std::to_string(k));
      start = p;
      long long v = 0;
      const IntParse r = parse_int(p, end, v);
      if (r == IntParse::NotANumber || (r == IntParse::Ok && p < end && !is_blank(*p)))
        fail_at_line(
            name_, line,
            "face " + std::to_string(f) + ": expected a vertex index, found " + quote(token_at(start, end)));
      if (r == IntParse::TooLarge || v < 0 || static_cast<unsigned long long>(v) >= nv)
        fail_at_line(name_, line,
                     "face " + std::to_string(f) + " refers to vertex " +
                         (r == IntParse::Ok ? std::to_string(v) : quote(token_at(start, end))) +
                         " but the file has " + std::to_string(nv) + " vertices (0 to " +
                         std::to_string(nv - 1) + ")");
      if (mesh.face_vertices.size() >= kMaxElements)
        fail_at_line(name_, line, "too many face corners (more than " + std::to_string(kMaxElements) + ")");
      mesh.face_vertices.push_back(static_cast<Index>(v));
    }
    mesh.face_start.push_back(static_cast<Index>(mesh.face_vertices.size()));
  }

  LineReader lines_;
  const std::string& name_;
};

}  // namespace

PolyMesh read_off(std::string_view data, const std::string& name) {
  return OffParser(skip_bom(data), name).parse();
}

}  // namespace hquad::io_internal
