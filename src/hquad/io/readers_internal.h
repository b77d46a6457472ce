#pragma once
// Private to src/hquad/io: the per-format parsers behind read_mesh and the
// small text/number helpers they share. Not part of the public API.
#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad::io_internal {

/// Largest vertex count and corner count a PolyMesh can index (kInvalid is
/// reserved as "no vertex").
inline constexpr std::size_t kMaxElements = std::size_t{kInvalid} - 1;

// Each parser reads a whole file held in `data`; `name` starts every
// message. All throw InputError on malformed data and nothing else.

/// Wavefront OBJ (read_obj.cpp).
PolyMesh read_obj(std::string_view data, const std::string& name);
/// ASCII OFF and its COFF/NOFF/... variants (read_off.cpp).
PolyMesh read_off(std::string_view data, const std::string& name);
/// PLY, all three encodings (read_ply.cpp). `vertex_scalar` may be null;
/// otherwise the vertex property `scalar_name` is read into it (InputError if
/// missing).
PolyMesh read_ply(std::string_view data, const std::string& name, std::vector<double>* vertex_scalar,
                  const std::string& scalar_name);
/// STL, ASCII or binary, as a triangle soup (read_stl.cpp).
PolyMesh read_stl(std::string_view data, const std::string& name);

/// Throws InputError("NAME:LINE: problem").
[[noreturn]] void fail_at_line(const std::string& name, std::size_t line, const std::string& problem);
/// Throws InputError("NAME: byte OFFSET: problem").
[[noreturn]] void fail_at_byte(const std::string& name, std::size_t offset, const std::string& problem);

/// A token from the file made safe for a one-line message: at most 24
/// characters, non-printable bytes as \xNN, in single quotes.
std::string quote(std::string_view token);

/// Whitespace inside a line (newline excluded: it ends lines).
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

/// True for bytes that never occur in a text mesh file (control characters
/// other than whitespace, DEL): the sign of binary data in a text format.
inline bool is_binary_byte(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u < 0x20 && !is_space(c)) || u == 0x7f;
}

/// Drops a UTF-8 byte order mark, which some editors put before text files.
inline std::string_view skip_bom(std::string_view data) {
  if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) data.remove_prefix(3);
  return data;
}

/// Case-insensitive ASCII comparison of a token with a lower-case keyword.
bool equals_keyword(std::string_view token, std::string_view lower_keyword);

/// The first whitespace-delimited token at `p` (for error messages).
inline std::string_view token_at(const char* p, const char* end) {
  const char* q = p;
  while (q < end && !is_space(*q)) ++q;
  return std::string_view(p, static_cast<std::size_t>(q - p));
}

/// Parses a double at `p` with std::from_chars (optional leading '+'). On
/// success advances `p` past it and returns true; accepts "nan"/"inf" so the
/// caller can name the vertex in the error. Does not check what follows.
inline bool parse_double(const char*& p, const char* end, double& out) {
  const char* s = p;
  // from_chars rejects '+', which some exporters write before exponents-free values.
  if (s < end && *s == '+' && s + 1 < end && *(s + 1) != '-' && *(s + 1) != '+') ++s;
  const auto r = std::from_chars(s, end, out);
  if (r.ec != std::errc()) {
    // Out of range ("1e999", "1e-999"): from_chars leaves `out` unchanged, so
    // treat overflow as infinity (reported as non-finite) and underflow as 0.
    if (r.ec == std::errc::result_out_of_range) {
      const char* e = s;
      while (e < r.ptr && *e != 'e' && *e != 'E') ++e;
      const bool negative_exponent = e + 1 < r.ptr && *(e + 1) == '-';
      out = negative_exponent ? 0.0 : std::numeric_limits<double>::infinity() * (*s == '-' ? -1.0 : 1.0);
      p = r.ptr;
      return true;
    }
    return false;
  }
  p = r.ptr;
  return true;
}

/// Result of parsing an integer token.
enum class IntParse { Ok, NotANumber, TooLarge };

/// Parses a signed decimal integer at `p` (optional leading '+').
inline IntParse parse_int(const char*& p, const char* end, long long& out) {
  const char* s = p;
  if (s < end && *s == '+' && s + 1 < end && *(s + 1) >= '0' && *(s + 1) <= '9') ++s;
  const auto r = std::from_chars(s, end, out);
  if (r.ec == std::errc::result_out_of_range) return IntParse::TooLarge;
  if (r.ec != std::errc()) return IntParse::NotANumber;
  p = r.ptr;
  return IntParse::Ok;
}

/// Splits a buffer into lines ('\n'; a trailing '\r' is dropped, so CRLF
/// files read the same) and counts them for messages.
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}

  /// Next line without its terminator; false at the end of the data.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const char* begin = data_.data() + pos_;
    const std::size_t left = data_.size() - pos_;
    const void* nl = std::memchr(begin, '\n', left);
    std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : left;
    pos_ += len + (nl ? 1 : 0);
    ++line_;
    if (len > 0 && begin[len - 1] == '\r') --len;
    line = std::string_view(begin, len);
    return true;
  }
  /// 1-based number of the line last returned (1 before the first call, so
  /// "file is empty" still has a line to point at).
  std::size_t line_number() const { return line_ == 0 ? 1 : line_; }
  /// Byte offset of the next line.
  std::size_t position() const { return pos_; }
  std::size_t bytes_left() const { return data_.size() - pos_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Whitespace-separated tokens across lines (ASCII PLY bodies, ASCII STL),
/// keeping the line number of each token for messages.
class TokenReader {
 public:
  explicit TokenReader(std::string_view data, std::size_t first_line = 1)
      : data_(data), line_(first_line), token_line_(first_line) {}

  /// Next token; empty at the end of the data (line() then stays on the
  /// last token, the natural place to report a truncated file).
  std::string_view next() {
    skip_space();
    if (pos_ >= data_.size()) return std::string_view();
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    return data_.substr(start, pos_ - start);
  }
  /// Skips the rest of the current line (e.g. an STL solid name).
  void skip_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= data_.size();
  }
  /// Line of the token last returned by next().
  std::size_t line() const { return token_line_; }
  /// Line of the read position (where the next token starts or the file ends).
  std::size_t current_line() const { return line_; }

 private:
  void skip_space() {
    while (pos_ < data_.size() && is_space(data_[pos_])) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_;
  std::size_t token_line_;
};

/// Byte order of this machine, for binary formats that fix theirs.
inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Loads a T stored at `p` (any alignment), reversing its bytes if `swap`.
template <class T>
T load_scalar(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

/// Parses a whole token as a double; false if it is not entirely a number.
inline bool token_to_double(std::string_view token, double& out) {
  const char* p = token.data();
  const char* end = p + token.size();
  return !token.empty() && parse_double(p, end, out) && p == end;
}

}  // namespace hquad::io_internal
