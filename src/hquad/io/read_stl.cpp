// STL, ASCII and binary. Every facet adds its own three vertices: the result
// is a triangle soup, and welding equal positions is preparation's job.
#include <cmath>
#include <cstdint>
#include <string>

#include "hquad/errors.h"
#include "hquad/io/readers_internal.h"

namespace hquad::io_internal {
namespace {

constexpr std::size_t kHeaderBytes = 84;  // 80-byte comment + uint32 triangle count
constexpr std::size_t kFacetBytes = 50;   // normal, 3 vertices (12 floats), uint16 attribute

PolyMesh read_binary(std::string_view data, std::uint32_t n, const std::string& name) {
  if (n == 0) fail_at_byte(name, 80, "file has no faces (the binary STL header declares 0 triangles)");
  if (3ull * n > kMaxElements)
    fail_at_byte(name, 80, "more triangles than hquad supports (" + std::to_string(kMaxElements / 3) + ")");
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const bool swap = !host_is_little_endian();  // binary STL is little-endian
  PolyMesh mesh;
  // The count is trusted only because the caller checked 84 + 50 n == size.
  mesh.positions.reserve(3ull * n);
  mesh.face_vertices.reserve(3ull * n);
  mesh.face_start.reserve(n + 1ull);
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t base = kHeaderBytes + kFacetBytes * t + 12;  // skip the stored normal
    for (std::size_t c = 0; c < 3; ++c) {
      double xyz[3];
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t at = base + 12 * c + 4 * k;
        xyz[k] = static_cast<double>(load_scalar<float>(bytes + at, swap));
        if (!std::isfinite(xyz[k]))
          fail_at_byte(name, at, "facet " + std::to_string(t) + " has a NaN or infinite vertex coordinate");
      }
      mesh.face_vertices.push_back(static_cast<Index>(mesh.positions.size()));
      mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    mesh.face_start.push_back(static_cast<Index>(mesh.face_vertices.size()));
  }
  return mesh;
}

class AsciiStlParser {
 public:
  AsciiStlParser(std::string_view data, const std::string& name) : tokens_(data), name_(name) {}

  PolyMesh parse() {
    tokens_.next();       // "solid", checked by the caller
    tokens_.skip_line();  // the solid's name
    for (;;) {
      const std::string_view t = tokens_.next();
      if (t.empty()) break;  // a missing final "endsolid" is tolerated
      if (equals_keyword(t, "endsolid") || equals_keyword(t, "solid")) {
        tokens_.skip_line();  // several solids in one file are read as one soup
      } else if (equals_keyword(t, "facet")) {
        parse_facet();
      } else {
        fail_at_line(name_, tokens_.line(), "expected 'facet' or 'endsolid', found " + quote(t));
      }
    }
    if (mesh_.num_faces() == 0)
      fail_at_line(name_, tokens_.current_line(), "file has no faces (no 'facet' in this ASCII STL)");
    return std::move(mesh_);
  }

 private:
  void expect(const char* keyword) {
    const std::string_view t = tokens_.next();
    if (t.empty())
      fail_at_line(name_, tokens_.line(),
                   "file ends inside facet " + std::to_string(facet_) + " (expected '" + keyword +
                       "'); the file is truncated");
    if (!equals_keyword(t, keyword))
      fail_at_line(name_, tokens_.line(), std::string("expected '") + keyword + "', found " + quote(t));
  }

  double number(const char* what) {
    const std::string_view t = tokens_.next();
    if (t.empty())
      fail_at_line(name_, tokens_.line(),
                   "file ends inside facet " + std::to_string(facet_) + "; the file is truncated");
    double v = 0.0;
    if (!token_to_double(t, v))
      fail_at_line(name_, tokens_.line(),
                   std::string("expected a number for the ") + what + ", found " + quote(t));
    return v;
  }

  void parse_facet() {
    expect("normal");
    for (int k = 0; k < 3; ++k) number("facet normal");  // recomputed later; even NaN is harmless
    expect("outer");
    expect("loop");
    const std::size_t first = mesh_.face_vertices.size();
    for (;;) {
      const std::string_view t = tokens_.next();
      if (t.empty())  // reported on the last line with data, not after it
        fail_at_line(name_, tokens_.line(),
                     "file ends inside facet " + std::to_string(facet_) + "; the file is truncated");
      if (equals_keyword(t, "endloop")) break;
      if (!equals_keyword(t, "vertex"))
        fail_at_line(name_, tokens_.line(), "expected 'vertex' or 'endloop', found " + quote(t));
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        xyz[k] = number("vertex coordinate");
        if (!std::isfinite(xyz[k]))
          fail_at_line(name_, tokens_.line(),
                       "facet " + std::to_string(facet_) + " has a NaN or infinite vertex coordinate");
      }
      if (mesh_.positions.size() >= kMaxElements)
        fail_at_line(name_, tokens_.line(),
                     "too many vertices (more than " + std::to_string(kMaxElements) + ")");
      mesh_.face_vertices.push_back(static_cast<Index>(mesh_.positions.size()));
      mesh_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    // Triangles are the norm; a planar polygon loop is kept as a polygon.
    const std::size_t n = mesh_.face_vertices.size() - first;
    if (n < 3)
      fail_at_line(name_, tokens_.line(),
                   "facet " + std::to_string(facet_) + " has " + std::to_string(n) +
                       " vertices; a facet needs at least 3");
    expect("endfacet");
    mesh_.face_start.push_back(static_cast<Index>(mesh_.face_vertices.size()));
    ++facet_;
  }

  TokenReader tokens_;
  const std::string& name_;
  PolyMesh mesh_;
  std::size_t facet_ = 0;
};

bool starts_with_solid(std::string_view data) {
  std::size_t i = 0;
  while (i < data.size() && is_space(data[i])) ++i;
  return data.size() - i >= 5 && equals_keyword(data.substr(i, 5), "solid") &&
         (data.size() - i == 5 || is_space(data[i + 5]));
}

}  // namespace

PolyMesh read_stl(std::string_view data, const std::string& name) {
  if (data.empty()) fail_at_byte(name, 0, "file is empty");
  std::uint32_t n = 0;
  if (data.size() >= kHeaderBytes) {
    n = load_scalar<std::uint32_t>(reinterpret_cast<const unsigned char*>(data.data()) + 80,
                                   !host_is_little_endian());
    // Binary files often begin with "solid" too, so the size decides.
    if (kHeaderBytes + kFacetBytes * static_cast<unsigned long long>(n) == data.size())
      return read_binary(data, n, name);
  }
  const std::string_view text = skip_bom(data);
  const std::string size_problem =
      "the binary STL header declares " + std::to_string(n) + " triangles, which need 84 + 50 x " +
      std::to_string(n) + " = " +
      std::to_string(kHeaderBytes + kFacetBytes * static_cast<unsigned long long>(n)) +
      " bytes, but the file has " + std::to_string(data.size()) + " bytes";
  if (starts_with_solid(text)) {
    // ASCII STL is plain text; control bytes mean a binary STL whose size is wrong.
    if (data.size() >= kHeaderBytes)
      for (char c : text)
        if (is_binary_byte(c))
          fail_at_byte(name, 80,
                       size_problem +
                           "; it starts with 'solid' but holds binary data, so it is "
                           "a truncated or damaged binary STL");
    return AsciiStlParser(text, name).parse();
  }
  if (data.size() < kHeaderBytes)
    fail_at_byte(name, data.size(),
                 "file is too short for a binary STL (84-byte header) and does not start with 'solid' "
                 "as an ASCII STL does");
  fail_at_byte(name, 80, size_problem + "; the file is truncated or not an STL file");
}

}  // namespace hquad::io_internal
