#include "hquad/symmetry/symmetry_plane.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hquad/errors.h"

namespace hquad {

Vec3 SymmetryPlane::project(const Vec3& p) const {
  Vec3 q = p;
  if (axis >= 0)
    q[axis] = offset;  // exactly the plane's value, not a difference rounded back
  else
    q -= signed_distance(p) * normal;
  return q;
}

Vec3 SymmetryPlane::mirror(const Vec3& p) const {
  Vec3 q = p;
  if (axis >= 0)
    q[axis] = 2.0 * offset - p[axis];
  else
    q -= 2.0 * signed_distance(p) * normal;
  return q;
}

std::string SymmetryPlane::describe() const {
  char buf[160];
  if (axis >= 0)
    std::snprintf(buf, sizeof buf, "%c = %.17g (%s side kept)", "xyz"[axis], offset, side > 0 ? "+" : "-");
  else
    std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g) . p = %.17g", normal.x(), normal.y(), normal.z(), offset);
  return buf;
}

std::vector<int> parse_symmetry_axes(const std::string& axes) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= axes.size()) {
    const std::size_t end = std::min(axes.find(',', start), axes.size());
    const std::string word = axes.substr(start, end - start);
    int a = -1;
    if (word == "x" || word == "X") a = 0;
    if (word == "y" || word == "Y") a = 1;
    if (word == "z" || word == "Z") a = 2;
    if (a < 0) throw OptionError("--symmetry takes x, y or z (several as x,y), not '" + word + "'");
    for (int b : out)
      if (b == a) throw OptionError("--symmetry names the axis " + word + " twice");
    out.push_back(a);
    start = end + 1;
  }
  return out;
}

void check_symmetry_options(const SymmetryOptions& options) {
  if (!options.enabled()) return;
  if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance))
    throw OptionError("--symmetry-tolerance must be a finite number >= 0");
  if (options.has_plane && !options.axes.empty())
    throw OptionError("give --symmetry or --symmetry-plane, not both");
  if (!options.axes.empty()) parse_symmetry_axes(options.axes);
  if (options.has_plane) {
    const double len = options.plane_normal.norm();
    if (!std::isfinite(len) || !(len > 0) || !std::isfinite(options.plane_offset))
      throw OptionError("--symmetry-plane needs a finite non-zero normal nx,ny,nz and a finite offset d");
  }
}

void parse_symmetry_plane(const std::string& text, SymmetryOptions& options) {
  double v[4];
  std::size_t start = 0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string word = text.substr(start, end - start);
    std::size_t used = 0;
    try {
      v[k] = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (word.empty() || used != word.size() || (k < 3) != (end < text.size()))
      throw OptionError("--symmetry-plane takes nx,ny,nz,d (the plane nx x + ny y + nz z = d), not '" + text + "'");
    start = end + 1;
  }
  options.has_plane = true;
  options.plane_normal = Vec3(v[0], v[1], v[2]);
  options.plane_offset = v[3];
  check_symmetry_options(options);
}

std::vector<SymmetryPlane> symmetry_planes(const SymmetryOptions& options, const Vec3& box_min, const Vec3& box_max) {
  std::vector<SymmetryPlane> planes;
  if (!options.enabled()) return planes;
  check_symmetry_options(options);
  if (!options.axes.empty()) {
    for (int a : parse_symmetry_axes(options.axes)) {
      SymmetryPlane p;
      p.axis = a;
      p.normal = Vec3::Unit(a);
      p.offset = 0.5 * (box_min[a] + box_max[a]);
      planes.push_back(p);
    }
    return planes;
  }
  const Vec3& n = options.plane_normal;
  const double len = n.norm();
  SymmetryPlane p;
  p.normal = n / len;
  p.offset = options.plane_offset / len;
  // A normal along an axis is that axis plane, so its arithmetic is exact.
  for (int a = 0; a < 3; ++a)
    if (n[a] != 0 && n[(a + 1) % 3] == 0 && n[(a + 2) % 3] == 0) {
      p.axis = a;
      p.offset = options.plane_offset / n[a];
      p.side = n[a] > 0 ? 1.0 : -1.0;
      p.normal = Vec3::Unit(a) * p.side;
    }
  planes.push_back(p);
  return planes;
}

}  // namespace hquad
