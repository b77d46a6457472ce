#pragma once
// Semi-automatic constraints (paper section 7.1): a Poisson field
// Delta f = -|Delta x| with one constrained vertex per component, whose local
// maxima, clustered by surface distance, become the maxima of the harmonic
// field (with their f values) and the seed its minimum.
#include <vector>

#include "hquad/field/harmonic.h"

namespace hquad {

struct AutoConstraintOptions {
  /// One seed (mesh vertex) per component to constrain the Poisson field;
  /// components without one get an automatic seed: the end of a diameter
  /// sweep, which lies on the tip of a protrusion. Default: none given.
  std::vector<Index> seeds;
  /// Maxima closer than this (edge-graph distance, model units) to a higher
  /// maximum are merged into it. 0 = 5% of the bounding-box diagonal.
  double cluster_radius = 0;
  /// Weights of the Poisson solve. Cotan (default) is symmetric and fast
  /// (multigrid CG); mean-value weights are positive, so the seed is provably
  /// the only minimum, but their system is solved directly and is slower.
  LaplacianWeights weights = LaplacianWeights::Cotan;
  /// The iterated Poisson solve (multigrid CG, at 20,000 free vertices and
  /// more; the direct solve below is exact) runs to a relative residual of
  /// 1e-7, but stops at this one (dimensionless, in [0, 1); 0 = never) when
  /// f has exactly one strict maximum on every component there: a single
  /// maximum's value is 1 whatever the accuracy, and only its place is used.
  /// Otherwise the result is bit for bit that of the full solve. Default
  /// 1e-3 (the 1M torus: 11 iterations instead of 18, 0.8 s of CPU less,
  /// the same maximum).
  double single_maximum_tolerance = 1e-3;
};

struct AutoConstraints {
  VertexConstraints constraints;  ///< seeds at 0, kept maxima at their Poisson values
  std::vector<Index> seeds;       ///< one per component
  std::vector<Index> maxima;      ///< the kept maxima
  std::size_t raw_maxima = 0;     ///< local maxima of f before clustering
  int poisson_iterations = 0;     ///< of the iterated Poisson solve (0 when solved directly)
  bool poisson_stopped_early = false;  ///< at single_maximum_tolerance (one maximum per component)
  VertexData<double> poisson;     ///< f, normalised to [0, 1] per component
};

/// Computes the constraints (see AutoConstraintOptions for the weights).
/// Throws ConstraintError for a seed out of range or two seeds in one component,
/// OptionError for a single_maximum_tolerance outside [0, 1).
AutoConstraints auto_constraints(const TriMesh& mesh, const AutoConstraintOptions& options = {});

}  // namespace hquad
