#pragma once
// The JSON constraint file (format documented in README.md):
// {"points": [{"vertex": 12, "value": "min"}, {"position": [x, y, z], "value": 0.7}],
//  "curves": [{"vertices": [1, 2, 3], "value": 0.25}, {"positions": [[..], ..], "value": "max"}],
//  "loops":  [{"vertices": [5, 6, 7, 8], "value": 1.0}]}
#include <string>
#include <string_view>

#include "hquad/field/constraint_spec.h"

namespace hquad {

/// Parses constraint JSON text. Every key is optional. Throws ConstraintError
/// naming the file, the item (e.g. "points[2]") and what is wrong.
ConstraintSpec parse_constraints(std::string_view json_text, const std::string& name_for_errors);

/// Reads and parses a constraint file; IoError if it cannot be read.
ConstraintSpec read_constraints(const std::string& path);

/// The same structure as JSON text (used to write editable constraint files).
std::string constraints_to_json(const ConstraintSpec& spec);

}  // namespace hquad
