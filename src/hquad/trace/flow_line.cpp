#include "hquad/trace/flow_line.h"

namespace hquad {

double FlowLine::length(const TriMesh& m) const {
  double l = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) l += (points[i + 1].position(m) - points[i].position(m)).norm();
  return l;
}

}  // namespace hquad
