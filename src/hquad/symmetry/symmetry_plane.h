#pragma once
// The mirror planes of a symmetric remesh: which planes the options name
// (axis planes through the centre of the bounding box, or one plane given as
// n.p = d), and the three operations every piece of the symmetric pipeline
// shares: signed distance, projection onto the plane and mirror image.
#include <string>
#include <vector>

#include "hquad/types.h"

namespace hquad {

struct SymmetryOptions {
  /// Axis planes through the centre of the input's bounding box: any of
  /// 'x', 'y', 'z', each at most once, comma-separated ("x", "x,y").
  /// Default empty (no symmetry).
  std::string axes;
  /// Or one plane normal . p = offset in model units (the normal need not be
  /// unit length; an axis normal makes it an axis plane). Used when
  /// `has_plane` is set; not together with `axes`. Default off.
  bool has_plane = false;
  Vec3 plane_normal = Vec3::UnitX();
  double plane_offset = 0;
  /// An input whose mirror image strays farther than this fraction of the
  /// bounding-box diagonal from the surface is not symmetric: a warning (the
  /// output is symmetric all the same). Default 1e-3.
  double tolerance = 1e-3;

  bool enabled() const { return has_plane || !axes.empty(); }
};

/// A plane n . p = offset with unit normal n. Axis planes (axis 0, 1, 2) do
/// their arithmetic on that coordinate alone, so a point projected onto the
/// plane has exactly the plane's value there and mirroring moves nothing else.
struct SymmetryPlane {
  Vec3 normal = Vec3::UnitX();
  double offset = 0;
  int axis = -1;  ///< 0, 1 or 2 for an axis plane, -1 otherwise
  /// For an axis plane: +1 when the normal points along +axis, -1 against it
  /// (the side kept is the one the normal points to).
  double side = 1;

  /// Positive on the side the normal points to (the side kept).
  double signed_distance(const Vec3& p) const {
    return axis >= 0 ? side * (p[axis] - offset) : normal.dot(p) - offset;
  }
  Vec3 project(const Vec3& p) const;
  Vec3 mirror(const Vec3& p) const;
  /// "x = 0.25" or "(0.6, 0.8, 0) . p = 1.5", for messages.
  std::string describe() const;
};

/// The planes the options ask for, in the order they cut: axis planes
/// through the centre of the box [box_min, box_max] (model units).
/// Throws OptionError for an unknown or repeated axis, a zero or non-finite
/// normal, or both `axes` and a plane. Empty when symmetry is off.
std::vector<SymmetryPlane> symmetry_planes(const SymmetryOptions& options, const Vec3& box_min, const Vec3& box_max);

/// Checks the options as symmetry_planes does, before any mesh is known.
/// Throws OptionError.
void check_symmetry_options(const SymmetryOptions& options);

/// Sets options.has_plane, plane_normal and plane_offset from "nx,ny,nz,d"
/// (`--symmetry-plane`). Throws OptionError naming the text.
void parse_symmetry_plane(const std::string& text, SymmetryOptions& options);

/// Parses "x", "x,y", ... as SymmetryOptions::axes takes it (checked as
/// symmetry_planes checks it). Throws OptionError.
std::vector<int> parse_symmetry_axes(const std::string& axes);

}  // namespace hquad
