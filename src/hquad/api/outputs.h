#pragma once
// Output paths: checked before any work, so an unwritable output fails at
// once; written through StagedOutput, so a run writes all its files or none.
#include <string>

#include "hquad/errors.h"

namespace hquad::api {

/// An output file cannot be written (missing or unwritable folder, a folder
/// in its place, an extension no writer has): the user's path is at fault,
/// not the input, so front ends report it with the option errors (exit 3),
/// where an IoError on reading is a bad input (exit 2).
class OutputError : public Error {
 public:
  using Error::Error;
};

/// Throws OutputError when `path` could not be written: its folder is missing
/// or not writable, or the path is a folder. An empty path passes.
void check_output_path(const std::string& path);

/// check_output_path, and the extension must be one a mesh writer has
/// (.obj, .off, .ply, .gltf, .glb). Throws OutputError.
void check_mesh_output_path(const std::string& path);

/// `pattern` with its first "{}" replaced by `value` (unchanged without one).
std::string fill_placeholder(const std::string& pattern, const std::string& value);

}  // namespace hquad::api
