#pragma once
// A user's sizing field: a target edge length per input vertex (paper
// section 5.3 allows any user-supplied h), read from a PLY of the same mesh
// with a vertex property `h` (what `hquad field --sizing-out` writes) or from
// a text file of one number per input vertex, in input order (as constraint
// indices are).
#include <string>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

/// The sizing field at `path` for `input` (the mesh as read, input vertex
/// numbering): #V values in model units, each finite and > 0.
/// A `.ply` file (any case) must hold the same mesh (vertex count, positions
/// to 1e-9 of the bounding-box diagonal, face count) and a vertex property
/// `h`; any other file is text, one number per line (blank lines and lines
/// starting with '#' are skipped), exactly one per input vertex.
/// Throws OptionError naming the file and the line (text, ASCII PLY) or the
/// vertex (binary PLY) for a value that is not a number, not finite or not
/// > 0, a count that differs from the mesh's, a PLY of another mesh, or a
/// file that cannot be read.
std::vector<double> read_sizing(const std::string& path, const PolyMesh& input);

}  // namespace hquad
