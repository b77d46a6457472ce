// Stanford PLY: a text header declaring elements and their properties, then
// an ascii, binary_little_endian or binary_big_endian body. Only `vertex`
// (x, y, z, optionally one scalar) and `face` (vertex_indices) are kept;
// every other element and property is skipped according to its declaration.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "hquad/errors.h"
#include "hquad/io/readers_internal.h"

namespace hquad::io_internal {
namespace {

// A number for a message: whole values as integers where they fit (casting a
// larger double to an integer is undefined behaviour), others as doubles.
std::string number_text(double x) {
  if (x == std::floor(x) && std::abs(x) < 9e15) return std::to_string(static_cast<long long>(x));
  std::ostringstream s;
  s << x;
  return s.str();
}


enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::Uint8:
      return 1;
    case PlyType::Int16:
    case PlyType::Uint16:
      return 2;
    case PlyType::Int32:
    case PlyType::Uint32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool parse_type(std::string_view s, PlyType& t) {
  struct Name {
    const char* name;
    PlyType type;
  };
  static const Name kNames[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::Uint8},
      {"uint8", PlyType::Uint8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::Uint16},  {"uint16", PlyType::Uint16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::Uint32},     {"uint32", PlyType::Uint32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const Name& n : kNames)
    if (s == n.name) {
      t = n.type;
      return true;
    }
  return false;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< value type; for a list, the item type
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;  ///< list length type
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  ///< header line, for messages
};

enum class Encoding { Ascii, BinaryLittle, BinaryBig };

struct PlyHeader {
  Encoding encoding = Encoding::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  ///< first byte after "end_header\n"
  std::size_t end_line = 0;     ///< line number of end_header
};

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> out;
  const char* p = line.data();
  const char* end = p + line.size();
  for (;;) {
    while (p < end && is_blank(*p)) ++p;
    if (p == end) break;
    const char* s = p;
    while (p < end && !is_blank(*p)) ++p;
    out.emplace_back(s, static_cast<std::size_t>(p - s));
  }
  return out;
}

PlyHeader parse_header(std::string_view data, const std::string& name) {
  if (data.empty()) fail_at_line(name, 1, "file is empty");
  LineReader lines(data);
  std::string_view l;
  lines.next(l);
  while (!l.empty() && is_blank(l.back())) l.remove_suffix(1);
  if (l != "ply")
    fail_at_line(name, 1, "not a PLY file: the first line must be 'ply' (found " + quote(l) + ")");

  PlyHeader h;
  bool have_format = false;
  for (;;) {
    if (!lines.next(l))
      fail_at_line(name, lines.line_number(),
                   "the header has no 'end_header' line; the file is truncated or not a PLY file");
    const std::size_t line = lines.line_number();
    const std::vector<std::string_view> t = split_blanks(l);
    if (t.empty()) continue;
    const std::string_view key = t[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      h.body_offset = lines.position();
      h.end_line = line;
      break;
    }
    if (key == "format") {
      if (t.size() < 2) fail_at_line(name, line, "'format' needs a value such as 'ascii 1.0'");
      if (t[1] == "ascii") {
        h.encoding = Encoding::Ascii;
      } else if (t[1] == "binary_little_endian") {
        h.encoding = Encoding::BinaryLittle;
      } else if (t[1] == "binary_big_endian") {
        h.encoding = Encoding::BinaryBig;
      } else {
        fail_at_line(name, line,
                     "unknown PLY format " + quote(t[1]) +
                         "; expected ascii, binary_little_endian or binary_big_endian");
      }
      have_format = true;
    } else if (key == "element") {
      if (t.size() != 3) fail_at_line(name, line, "expected 'element NAME COUNT'");
      PlyElement e;
      e.name = std::string(t[1]);
      e.line = line;
      const auto r = std::from_chars(t[2].data(), t[2].data() + t[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != t[2].data() + t[2].size())
        fail_at_line(name, line,
                     "element " + quote(t[1]) + ": expected a whole-number count, found " + quote(t[2]));
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail_at_line(name, line, "'property' before any 'element' line");
      PlyProperty p;
      if (t.size() >= 2 && t[1] == "list") {
        if (t.size() != 5) fail_at_line(name, line, "expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        if (!parse_type(t[2], p.count_type))
          fail_at_line(name, line, "unknown PLY type " + quote(t[2]) + " for the list length");
        if (!parse_type(t[3], p.type))
          fail_at_line(name, line, "unknown PLY type " + quote(t[3]) + " for the list items");
        p.is_list = true;
        p.name = std::string(t[4]);
      } else {
        if (t.size() != 3) fail_at_line(name, line, "expected 'property TYPE NAME'");
        if (!parse_type(t[1], p.type)) fail_at_line(name, line, "unknown PLY type " + quote(t[1]));
        p.name = std::string(t[2]);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail_at_line(name, line,
                   "unexpected " + quote(key) +
                       " in the PLY header; expected format, element, property, comment or end_header");
    }
  }
  if (!have_format) fail_at_line(name, h.end_line, "the header has no 'format' line");
  return h;
}

// Where the body reader is, for messages: "vertex 5 of 8 (property 'y')".
struct Context {
  const PlyElement* element = nullptr;
  std::size_t index = 0;
  const PlyProperty* property = nullptr;

  std::string describe() const {
    return element->name + " " + std::to_string(index) + " of " + std::to_string(element->count) +
           " (property '" + property->name + "')";
  }
};

// Binary body: values are read with bounds checks and converted exactly to
// double (every PLY type fits a double without rounding).
class BinarySource {
 public:
  BinarySource(std::string_view data, std::size_t pos, bool swap, const std::string& name)
      : data_(reinterpret_cast<const unsigned char*>(data.data())),
        size_(data.size()),
        pos_(pos),
        swap_(swap),
        name_(name) {}

  Context ctx;

  /// Offset of the value last read, for messages about that value.
  std::size_t location() const { return last_; }

  double read(PlyType t) {
    const std::size_t n = type_size(t);
    if (size_ - pos_ < n) truncated();
    const unsigned char* p = data_ + pos_;
    last_ = pos_;
    pos_ += n;
    switch (t) {
      case PlyType::Int8:
        return static_cast<double>(static_cast<std::int8_t>(*p));
      case PlyType::Uint8:
        return static_cast<double>(*p);
      case PlyType::Int16:
        return load_scalar<std::int16_t>(p, swap_);
      case PlyType::Uint16:
        return load_scalar<std::uint16_t>(p, swap_);
      case PlyType::Int32:
        return load_scalar<std::int32_t>(p, swap_);
      case PlyType::Uint32:
        return load_scalar<std::uint32_t>(p, swap_);
      case PlyType::Float32:
        return static_cast<double>(load_scalar<float>(p, swap_));
      case PlyType::Float64:
        return load_scalar<double>(p, swap_);
    }
    return 0.0;
  }

  /// Skips `count` values of type t.
  void skip(PlyType t, double count) {
    const std::size_t n = type_size(t);
    if (count > static_cast<double>((size_ - pos_) / n)) truncated();
    pos_ += n * static_cast<std::size_t>(count);
  }

  [[noreturn]] void fail(std::size_t where, const std::string& problem) const {
    fail_at_byte(name_, where, problem);
  }

 private:
  [[noreturn]] void truncated() const {
    fail_at_byte(name_, size_, "file ends inside " + ctx.describe() + "; the file is truncated");
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_;
  std::size_t last_ = 0;
  bool swap_;
  const std::string& name_;
};

// ASCII body: whitespace-separated numbers; locations are line numbers.
class AsciiSource {
 public:
  AsciiSource(std::string_view body, std::size_t first_line, const std::string& name)
      : tokens_(body, first_line), name_(name) {}

  Context ctx;

  /// Line of the value last read, for messages about that value.
  std::size_t location() const { return tokens_.line(); }

  double read(PlyType) {
    const std::string_view token = tokens_.next();
    if (token.empty())  // reported on the last line with data, not after it
      fail_at_line(name_, tokens_.line(), "file ends inside " + ctx.describe() + "; the file is truncated");
    double v = 0.0;
    if (!token_to_double(token, v))
      fail_at_line(name_, tokens_.line(),
                   "expected a number for " + ctx.describe() + ", found " + quote(token));
    return v;
  }

  void skip(PlyType t, double count) {
    for (double k = 0; k < count; ++k) read(t);
  }

  [[noreturn]] void fail(std::size_t where, const std::string& problem) const {
    fail_at_line(name_, where, problem);
  }

 private:
  TokenReader tokens_;
  const std::string& name_;
};

bool is_whole(double v) { return std::isfinite(v) && v == std::floor(v); }

// Roles of the vertex and face properties hquad keeps.
struct Layout {
  std::size_t vertex = SIZE_MAX, face = SIZE_MAX;  // element indices
  std::size_t xyz[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX};
  std::size_t scalar = SIZE_MAX;
  std::size_t indices = SIZE_MAX;
};

template <class Source>
double read_list_length(Source& src) {
  const double n = src.read(src.ctx.property->count_type);
  if (!is_whole(n) || n < 0)
    src.fail(src.location(), "invalid list length " + std::to_string(n) + " in " + src.ctx.describe());
  return n;
}

template <class Source>
void skip_property(Source& src, const PlyProperty& p) {
  if (p.is_list)
    src.skip(p.type, read_list_length(src));
  else
    src.read(p.type);
}

template <class Source>
void read_body(Source& src, const PlyHeader& h, const Layout& lay, PolyMesh& mesh,
               std::vector<double>* scalar) {
  static const char* const kAxis[3] = {"x", "y", "z"};
  const std::size_t nv = static_cast<std::size_t>(h.elements[lay.vertex].count);
  for (std::size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    // An element without properties occupies no bytes: nothing to read, and
    // looping over a huge declared count would only waste time.
    if (e.properties.empty()) continue;
    src.ctx.element = &e;
    const std::size_t np = e.properties.size();
    if (ei == lay.vertex) {
      for (std::size_t i = 0; i < nv; ++i) {
        src.ctx.index = i;
        double xyz[3] = {0, 0, 0};
        std::size_t where[3] = {0, 0, 0};
        for (std::size_t k = 0; k < np; ++k) {
          const PlyProperty& p = e.properties[k];
          src.ctx.property = &p;
          if (p.is_list) {
            skip_property(src, p);
            continue;
          }
          const double v = src.read(p.type);
          for (int a = 0; a < 3; ++a)
            if (k == lay.xyz[a]) {
              xyz[a] = v;
              where[a] = src.location();
            }
          if (k == lay.scalar) (*scalar)[i] = v;
        }
        for (int a = 0; a < 3; ++a)
          if (!std::isfinite(xyz[a]))
            src.fail(where[a],
                     "vertex " + std::to_string(i) + " has a NaN or infinite " + kAxis[a] + " coordinate");
        mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      }
    } else if (ei == lay.face) {
      for (std::size_t f = 0; f < e.count; ++f) {
        src.ctx.index = f;
        for (std::size_t k = 0; k < np; ++k) {
          const PlyProperty& p = e.properties[k];
          src.ctx.property = &p;
          if (k != lay.indices) {
            skip_property(src, p);
            continue;
          }
          const double n = read_list_length(src);
          const std::size_t where = src.location();
          if (n < 3)
            src.fail(where, "face " + std::to_string(f) + " has " +
                                number_text(n) +
                                " vertices; a face needs at least 3");
          if (n > static_cast<double>(kMaxElements - mesh.face_vertices.size()))
            src.fail(where, "too many face corners (more than " + std::to_string(kMaxElements) + ")");
          const std::size_t count = static_cast<std::size_t>(n);
          for (std::size_t c = 0; c < count; ++c) {
            const double v = src.read(p.type);
            if (!(is_whole(v) && v >= 0 && v < static_cast<double>(nv))) {
              src.fail(src.location(),
                       "face " + std::to_string(f) + " refers to vertex " +
                           number_text(v) +
                           " but the file has " + std::to_string(nv) + " vertices (0 to " +
                           std::to_string(nv - 1) + ")");
            }
            mesh.face_vertices.push_back(static_cast<Index>(v));
          }
          mesh.face_start.push_back(static_cast<Index>(mesh.face_vertices.size()));
        }
      }
    } else {
      for (std::size_t i = 0; i < e.count; ++i) {
        src.ctx.index = i;
        for (const PlyProperty& p : e.properties) {
          src.ctx.property = &p;
          skip_property(src, p);
        }
      }
    }
  }
}

}  // namespace

PolyMesh read_ply(std::string_view data, const std::string& name, std::vector<double>* vertex_scalar,
                  const std::string& scalar_name) {
  const PlyHeader h = parse_header(data, name);

  Layout lay;
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    const PlyElement& e = h.elements[i];
    std::size_t* role = e.name == "vertex" ? &lay.vertex : e.name == "face" ? &lay.face : nullptr;
    if (!role) continue;
    if (*role != SIZE_MAX) fail_at_line(name, e.line, "a second '" + e.name + "' element");
    *role = i;
  }
  if (lay.vertex == SIZE_MAX || h.elements[lay.vertex].count == 0)
    fail_at_line(name, lay.vertex == SIZE_MAX ? h.end_line : h.elements[lay.vertex].line,
                 "file has no vertices (no 'element vertex' with a count above 0)");
  if (lay.face == SIZE_MAX || h.elements[lay.face].count == 0)
    fail_at_line(name, lay.face == SIZE_MAX ? h.end_line : h.elements[lay.face].line,
                 "file has no faces (no 'element face' with a count above 0)");
  const PlyElement& ve = h.elements[lay.vertex];
  const PlyElement& fe = h.elements[lay.face];
  if (ve.count > kMaxElements || fe.count > kMaxElements)
    fail_at_line(name, ve.count > kMaxElements ? ve.line : fe.line,
                 "more elements than hquad supports (" + std::to_string(kMaxElements) + ")");

  static const char* const kAxis[3] = {"x", "y", "z"};
  for (std::size_t k = 0; k < ve.properties.size(); ++k) {
    const PlyProperty& p = ve.properties[k];
    for (int a = 0; a < 3; ++a)
      if (p.name == kAxis[a]) {
        if (p.is_list)
          fail_at_line(name, ve.line, std::string("vertex property '") + kAxis[a] + "' is a list");
        lay.xyz[a] = k;
      }
    if (vertex_scalar && p.name == scalar_name) {
      if (p.is_list)
        fail_at_line(name, ve.line, "vertex property '" + scalar_name + "' is a list, not a scalar");
      lay.scalar = k;
    }
  }
  for (int a = 0; a < 3; ++a)
    if (lay.xyz[a] == SIZE_MAX)
      fail_at_line(name, ve.line, std::string("the vertex element has no '") + kAxis[a] + "' property");
  if (vertex_scalar && lay.scalar == SIZE_MAX)
    fail_at_line(name, ve.line, "the vertex element has no property '" + scalar_name + "'");
  for (std::size_t k = 0; k < fe.properties.size(); ++k) {
    const PlyProperty& p = fe.properties[k];
    if ((p.name == "vertex_indices" || p.name == "vertex_index") && lay.indices == SIZE_MAX) {
      if (!p.is_list) fail_at_line(name, fe.line, "face property '" + p.name + "' must be a list");
      lay.indices = k;
    }
  }
  if (lay.indices == SIZE_MAX)
    fail_at_line(name, fe.line, "the face element has no 'vertex_indices' list property");

  // Never allocate from an untrusted count: every declared entry needs at
  // least a few bytes (binary: its fixed-size values and list lengths; ascii:
  // one character and a separator per value), so the counts must fit the file.
  const bool binary = h.encoding != Encoding::Ascii;
  unsigned long long budget = data.size() - h.body_offset + (binary ? 0 : 1);
  for (const PlyElement& e : h.elements) {
    unsigned long long per = 0;
    for (const PlyProperty& p : e.properties)
      per += binary ? type_size(p.is_list ? p.count_type : p.type) : 2;
    if (per == 0) continue;
    if (e.count > budget / per) {
      const std::string problem = "element '" + e.name + "' (header line " + std::to_string(e.line) +
                                  ") declares " + std::to_string(e.count) + " entries, which need at least " +
                                  std::to_string(per) + " bytes each, but only " +
                                  std::to_string(data.size() - h.body_offset) +
                                  " bytes follow the header; the file is truncated or the count is wrong";
      // Binary data is located by byte: where the file ends.
      if (binary) fail_at_byte(name, data.size(), problem);
      fail_at_line(name, e.line, problem);
    }
    budget -= e.count * per;
  }

  PolyMesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(ve.count));
  mesh.face_start.reserve(static_cast<std::size_t>(fe.count) + 1);
  mesh.face_vertices.reserve(3 * static_cast<std::size_t>(fe.count));
  if (vertex_scalar) vertex_scalar->assign(static_cast<std::size_t>(ve.count), 0.0);
  if (binary) {
    const bool file_little = h.encoding == Encoding::BinaryLittle;
    BinarySource src(data, h.body_offset, file_little != host_is_little_endian(), name);
    read_body(src, h, lay, mesh, vertex_scalar);
  } else {
    AsciiSource src(data.substr(h.body_offset), h.end_line + 1, name);
    read_body(src, h, lay, mesh, vertex_scalar);
  }
  return mesh;
}

}  // namespace hquad::io_internal
