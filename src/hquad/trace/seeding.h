#pragma once
// Evenly spaced placement of both flow-line families (paper section 5.2,
// after Jobard and Lefer): seeds at extrema, saddles and extremal flat sets,
// then seeds on both sides of every traced line at the local spacing measured
// along the orthogonal flow, taken from a priority queue (largest spacing
// first). A line stops within tau * h of a line of its own family.
#include <vector>

#include "hquad/trace/flow_line.h"

namespace hquad {

/// Where the field's critical structure is, in mesh vertex ids.
struct CriticalSeeds {
  std::vector<Index> minima, maxima;                ///< point extrema
  std::vector<Index> saddles;                       ///< saddle vertices (any multiplicity)
  std::vector<std::vector<Index>> flat_extrema;     ///< vertices of extremal plateaus (constraint curves, loops)
  std::vector<Index> corners;                       ///< feature corners: each gets a line of both families first
};

struct PlacementOptions {
  double tau = 0.5;          ///< stop a line closer than tau * h to a line of its family (paper: 0.5)
  double seed_factor = 0.9;  ///< a seed closer than seed_factor * h to a line of its family is dropped
  double seed_step = 0.5;    ///< seeds are placed every seed_step * h along a line
  double min_length = 1.0;   ///< lines shorter than min_length * h are dropped (unless anchored at both ends)
  bool coverage_pass = true; ///< after the queue empties, seed any face centroid farther than h from every line
  /// Where h grows along a line (a sizing field coarser ahead than at the
  /// line's seed), the stop factor rises from tau to this, reached where h
  /// is 1.5 times the seed's: with tau alone a line running into a coarser
  /// region goes on until its neighbours are tau * h away, so the spacing
  /// there lags at about tau * h. 0 (default) = tau everywhere.
  double growing_tau = 0;
};

struct FlowNet {
  std::vector<FlowLine> gradient;  ///< integral lines of g1, each ordered by increasing u
  std::vector<FlowLine> isolines;  ///< level sets of u
};

struct PlacementStats {
  std::size_t seeds_popped[2] = {0, 0}, seeds_rejected[2] = {0, 0}, lines_dropped[2] = {0, 0};
};

/// Places both families. h1 (gradient-line spacing) and h2 (isoline spacing)
/// are per-vertex, in mesh units.
FlowNet place_flow_lines(const TriMesh& mesh, const VertexData<double>& u, const FaceData<Vec3>& g1,
                         const VertexData<double>& h1, const VertexData<double>& h2, const CriticalSeeds& critical,
                         const PlacementOptions& options = {}, PlacementStats* stats = nullptr);

}  // namespace hquad
