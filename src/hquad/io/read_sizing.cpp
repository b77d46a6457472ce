#include "hquad/io/read_sizing.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"

namespace hquad {
namespace {

[[noreturn]] void fail(const std::string& what) { throw OptionError("--sizing: " + what); }

std::string number_text(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// "not finite" and "not > 0" are told apart: the first is usually a
// broken export, the second a painted value of zero.
void check_value(double x, const std::string& where) {
  if (!std::isfinite(x)) fail(where + ": h = " + number_text(x) + " is not a finite number");
  if (!(x > 0))
    fail(where + ": h = " + number_text(x) + " is not positive (a target edge length must be > 0)");
}

std::vector<double> read_text(const std::string& path, std::size_t vertices) {
  const std::string data = read_file(path);
  std::vector<double> h;
  std::size_t line = 0, pos = 0;
  while (pos < data.size()) {
    const std::size_t end = std::min(data.find('\n', pos), data.size());
    std::string text = data.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    // Surrounding blanks (and a Windows line end) are no part of the number.
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    text = text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
    const std::string where = path + ":" + std::to_string(line);
    char* stop = nullptr;
    const double x = std::strtod(text.c_str(), &stop);
    if (stop != text.c_str() + text.size()) fail(where + ": '" + text + "' is not one number");
    check_value(x, where);
    if (h.size() == vertices)
      fail(path + ": more values than the mesh has vertices (" + std::to_string(vertices) + ", line " +
           std::to_string(line) + " is value " + std::to_string(h.size() + 1) + ")");
    h.push_back(x);
  }
  if (h.size() != vertices)
    fail(path + ":" + std::to_string(line) + ": " + std::to_string(h.size()) + " values, but the mesh has " +
         std::to_string(vertices) + " vertices (one value per input vertex, in input order)");
  return h;
}

// Lines before the first vertex of an ASCII PLY (the header), so a value can
// be named by its line; 0 for a binary file.
std::size_t ascii_header_lines(const std::string& path) {
  const std::string data = read_file(path);
  if (data.find("format ascii") == std::string::npos) return 0;
  const std::size_t end = data.find("end_header");
  if (end == std::string::npos) return 0;
  return std::size_t(std::count(data.begin(), data.begin() + end, '\n')) + 1;
}

std::vector<double> read_ply(const std::string& path, const PolyMesh& input) {
  std::vector<double> h;
  PolyMesh m;
  try {
    m = read_mesh(path, &h, "h");
  } catch (const InputError& e) {
    fail(e.what());
  }
  auto other = [&](const std::string& what) {
    fail(path + " is not a sizing field of this mesh: " + what +
         " (write one with 'hquad field IN --sizing-out FILE' and edit its property h)");
  };
  if (m.num_vertices() != input.num_vertices())
    other(std::to_string(m.num_vertices()) + " vertices, the input has " +
          std::to_string(input.num_vertices()));
  if (m.num_faces() != input.num_faces())
    other(std::to_string(m.num_faces()) + " faces, the input has " + std::to_string(input.num_faces()));
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : input.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Positions written as doubles come back exactly; 1e-9 of the diagonal
  // allows a tool that rewrote them in decimal.
  const double tol = input.positions.empty() ? 0.0 : 1e-9 * (hi - lo).norm();
  for (std::size_t v = 0; v < input.positions.size(); ++v)
    if (!((m.positions[v] - input.positions[v]).norm() <= tol))
      other("vertex " + std::to_string(v) + " is elsewhere");
  const std::size_t header = ascii_header_lines(path);
  for (std::size_t v = 0; v < h.size(); ++v)
    check_value(h[v], path + (header ? ":" + std::to_string(header + v + 1) : std::string()) + ": vertex " +
                          std::to_string(v));
  return h;
}

bool is_ply(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".ply";
}

}  // namespace

std::vector<double> read_sizing(const std::string& path, const PolyMesh& input) {
  // A sizing file is an option's value: one that cannot be read is a bad
  // option (exit 3), as a --field file is, not a bad input mesh.
  try {
    return is_ply(path) ? read_ply(path, input) : read_text(path, input.num_vertices());
  } catch (const IoError& e) {
    fail(e.what());
  }
}

}  // namespace hquad
