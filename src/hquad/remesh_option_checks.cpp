#include "hquad/remesh_option_checks.h"

#include <cmath>
#include <string>

#include "hquad/errors.h"

namespace hquad::remesh_detail {

void check_cancelled(const RemeshOptions& o) {
  if (o.cancelled && o.cancelled()) throw Cancelled("the remesh was cancelled");
}

void check_options(const RemeshOptions& o) {
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing))
    throw OptionError("spacing must be a positive number in model units (got " + std::to_string(o.spacing) + ")");
  if (!o.sizing.empty() && o.spacing > 0)
    throw OptionError("give a sizing field or a spacing, not both (scale the field instead)");
  if (o.spacing == 0 && !(!o.sizing.empty() && o.target_vertices == 0) &&
      (o.target_vertices < 4 || o.target_vertices > 100000000))
    throw OptionError("target vertex count must be between 4 and 100000000 (got " + std::to_string(o.target_vertices) +
                      ")");
  if (!(o.alpha >= 0) || !std::isfinite(o.alpha)) throw OptionError("alpha must be a finite number >= 0");
  if (!(o.tau > 0 && o.tau <= 1.5)) throw OptionError("tau must be in (0, 1.5]");
  if (!(o.critical_factor > 0 && o.critical_factor <= 1)) throw OptionError("critical factor must be in (0, 1]");
  if (!(o.feature_angle_deg >= 0 && o.feature_angle_deg < 180))
    throw OptionError("feature angle must be in [0, 180) degrees (got " + std::to_string(o.feature_angle_deg) + ")");
  if (!(o.feature_min_chain >= 0) || !std::isfinite(o.feature_min_chain))
    throw OptionError("feature minimum chain length must be a finite number >= 0");
  if (o.quads_only && o.triangulate)
    throw OptionError("--quads-only and --triangulate contradict each other (every face a quad, or every face a "
                      "triangle): give one of them");
}

void check_sizing(const TriMesh& m, const RemeshOptions& o) {
  if (o.sizing.empty()) return;
  if (o.sizing.size() != m.num_vertices())
    throw OptionError("the sizing field has " + std::to_string(o.sizing.size()) + " values but the mesh has " +
                      std::to_string(m.num_vertices()) + " vertices");
  for (std::size_t v = 0; v < o.sizing.size(); ++v)
    if (!std::isfinite(o.sizing[v]) || !(o.sizing[v] > 0))
      throw OptionError("the sizing field at vertex " + std::to_string(v) + " is " + std::to_string(o.sizing[v]) +
                        ": every value must be a finite length > 0");
}

}  // namespace hquad::remesh_detail
