#pragma once
// Choose constraints: a constraint spec (from a file or in-memory JSON),
// automatic constraints (paper 7.1) or the diameter default, resolved to
// vertices of the prepared mesh; and a field file read back and checked
// against the mesh it must belong to.
#include <string>
#include <vector>

#include "hquad/api/load.h"
#include "hquad/api/progress.h"
#include "hquad/field/constraint_spec.h"
#include "hquad/field/harmonic.h"

namespace hquad::api {

enum class ConstraintMethod {
  File,      ///< a constraint spec (file or JSON text)
  Auto,      ///< automatic: Poisson-field maxima and a seed (paper 7.1)
  Diameter,  ///< a minimum and a maximum at the ends of each component's diameter
  FieldFile,   ///< no constraints: the field was read from a file
  FieldValues  ///< no constraints: the field was given in memory (RemeshRequest::field_values)
};
/// The name reports give the method: "file", "auto", "diameter", "field file",
/// "field values".
const char* method_name(ConstraintMethod method);

/// What the caller asks for. With a non-empty `spec` the spec is used; an
/// empty spec (no file, or a file `{}`) means automatic constraints unless
/// `diameter` is set.
struct ConstraintRequest {
  ConstraintSpec spec;
  /// The file (or name) the spec came from; errors in it are prefixed with
  /// it ("c.json: points[1]: ..."). Empty: none.
  std::string spec_name;
  bool auto_mode = false;  ///< `--auto` given explicitly (refused with a spec or `diameter`)
  bool diameter = false;   ///< `--diameter`
  /// `--auto-seed`: an input vertex index ("12") or a position "x,y,z", the
  /// seed (minimum) of its component. Empty: the end of a diameter sweep.
  std::string auto_seed;
  /// Maxima of the Poisson field closer than this (model units) merge;
  /// 0 = the caller's default (see choose_constraints). Default 0.
  double cluster_radius = 0;
};

/// The input vertex index `--auto-seed` names when `text` is a whole
/// non-negative decimal number (not x,y,z); false otherwise. Whether the
/// vertex exists is the caller's check.
bool parse_seed_index(const std::string& text, std::size_t& index);

/// Reads the constraint file `path` into request.spec and spec_name.
/// Throws ConstraintError naming the file (a missing or malformed file is a
/// bad option, not a bad input mesh). An empty path leaves the request as is.
void read_constraint_file(ConstraintRequest& request, const std::string& path);
/// Parses in-memory JSON (the constraint file format) into request.spec;
/// `name` stands for the file in messages. Throws ConstraintError.
void parse_constraint_json(ConstraintRequest& request, std::string_view json_text, const std::string& name);

/// What automatic constraints chose, in input vertex numbering (as reports
/// give it).
struct AutoConstraintSummary {
  std::vector<Index> seeds;  ///< input vertex of each component's seed (value 0)
  std::vector<std::pair<Index, double>> maxima;  ///< input vertex and value of each kept maximum
  std::size_t raw_maxima = 0;  ///< Poisson-field maxima before clustering
  double cluster_radius = 0;   ///< the radius used (model units)
};

struct ChosenConstraints {
  VertexConstraints vertex;  ///< prepared-mesh vertices and their values
  ConstraintMethod method = ConstraintMethod::File;
  AutoConstraintSummary automatic;  ///< filled for ConstraintMethod::Auto
  /// Wall-clock seconds choose_constraints took (stage "constraints"); 0
  /// when the field was given or read instead.
  double seconds = 0;
};

/// Default cluster radius of `hquad field` and `hquad constraints`: 5% of the
/// bounding-box diagonal.
double field_cluster_radius(const PreparedMesh& mesh);

/// Resolves the request on `mesh`. `default_cluster_radius` is used when the
/// request gives none (field_cluster_radius, or 5 h for remesh). Progress:
/// a note on the method chosen and stage "constraints". Throws OptionError for
/// contradictory or malformed options, ConstraintError for constraints that
/// do not fit the mesh (prefixed with spec_name).
ChosenConstraints choose_constraints(const ConstraintRequest& request, const LoadedMesh& mesh,
                                     double default_cluster_radius, const Progress& progress = {});

/// The chosen constraints as an editable constraint spec in input vertex
/// numbering (what `hquad constraints` writes): value 0 is written "min".
ConstraintSpec constraints_as_spec(const ChosenConstraints& chosen, const LoadedMesh& mesh);

/// Reads a field written by `hquad field -o` and checks that it belongs to
/// `mesh`: the same prepared vertices (to 1e-9 of the diagonal) and faces,
/// and a finite 'u' per vertex. Throws OptionError ("--field: ...") naming
/// the file and the first difference.
VertexData<double> read_field_for(const std::string& path, const PreparedMesh& mesh);

}  // namespace hquad::api
