#pragma once
// The whole of `hquad field`: the harmonic field under chosen constraints
// (paper section 4), optionally its gradient, and its critical points with
// the Morse check; optionally the cotan -> mean-value fallback remesh uses.
#include <optional>
#include <string>

#include "hquad/api/constraints.h"
#include "hquad/api/progress.h"
#include "hquad/field/critical_points.h"
#include "hquad/field/gradient.h"
#include "hquad/field/harmonic.h"

namespace hquad::api {

struct FieldOptions {
  /// Laplacian weights (`--weights`). Default cotan.
  LaplacianWeights weights = LaplacianWeights::Cotan;
  /// With cotan weights, solve again with mean-value weights when the field
  /// has extrema at unconstrained vertices (what remesh does). Default false:
  /// `hquad field` reports the field of the weights asked for.
  bool mean_value_fallback = false;
  /// Also compute g1 = grad u and g2 = n x g1 per face. Default false.
  bool gradient = false;
};

struct FieldResult {
  VertexData<double> u;  ///< per prepared-mesh vertex
  LaplacianWeights weights_used = LaplacianWeights::Cotan;
  Index spurious_extrema = 0;  ///< unconstrained extrema of the cotan field (with the fallback only)
  CriticalPoints critical;     ///< of u, with the Morse check (critical.morse_ok)
  std::optional<GradientField> gradient;  ///< when FieldOptions::gradient
  double solve_seconds = 0;
};

/// "cotan" or "mean-value".
const char* weights_name(LaplacianWeights weights);
/// Parses "cotan" / "mean-value"; throws OptionError otherwise.
LaplacianWeights parse_weights(const std::string& text);

/// Solves and classifies. Progress stages "solve", ["gradient",] "classify".
/// Throws ConstraintError / SolverError from the solve.
FieldResult compute_field(const LoadedMesh& mesh, const ChosenConstraints& constraints, const FieldOptions& options = {},
                          const Progress& progress = {});

/// u (one value per prepared-mesh vertex) per vertex of the input as read:
/// welded vertices share their value, vertices preparation dropped
/// (unreferenced) get NaN. What front ends holding the input arrays show.
std::vector<double> field_on_input(const LoadedMesh& mesh, const VertexData<double>& u);

/// The other way: one value per input vertex to one per prepared-mesh vertex
/// (each takes the value of the input vertex it came from), for
/// RemeshRequest::field_values. Throws OptionError when the count is not the
/// input's vertex count.
VertexData<double> field_from_input(const LoadedMesh& mesh, const std::vector<double>& input_values);

/// The input vertices (ascending, as read) of every critical set of `kind`;
/// a plateau (a constraint curve or loop) gives all its vertices.
std::vector<Index> critical_input_vertices(const LoadedMesh& mesh, const CriticalPoints& critical, CriticalKind kind);

/// The prepared mesh with u as PLY vertex property 'u' (the file `--field`
/// reads back), serialised for `path`'s format. Throws InputError for an
/// extension that cannot be written.
std::string field_file_contents(const std::string& path, const LoadedMesh& mesh, const VertexData<double>& u);

/// A spacing per prepared-mesh vertex (#V, e.g. pipeline_sizing) as the
/// sizing file `--sizing` reads (io/read_sizing.h): the input mesh as read,
/// in input vertex order, with the value as PLY vertex property 'h'; an
/// input vertex that preparation dropped (used by no face) gets the mean.
/// Throws OptionError unless `path` ends in .ply, InternalError when `h`
/// does not match the mesh.
std::string sizing_file_contents(const std::string& path, const LoadedMesh& mesh, const VertexData<double>& h);

}  // namespace hquad::api
