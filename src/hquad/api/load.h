#pragma once
// Load and prepare: a mesh file (or arrays) in, the prepared triangle mesh
// and what preparation repaired out.
#include <string>
#include <string_view>
#include <vector>

#include "hquad/api/progress.h"
#include "hquad/mesh/prepare.h"

namespace hquad::api {

struct LoadOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are
  /// merged; 0 turns welding off. Default 1e-7 (`--weld`).
  double weld = 1e-7;
  /// Refuse non-manifold edges (TopologyError) instead of cutting them into
  /// manifold sheets. Default off (`--strict`).
  bool strict = false;
};

struct LoadedMesh {
  std::string source;   ///< the path read, or the name given to the arrays
  PolyMesh input;       ///< as read (model units, input vertex numbering)
  PreparedMesh prepared;  ///< welded, repaired, oriented triangle mesh with its repair report
  /// Wall-clock seconds of the stages "read" (parsing the file, or checking
  /// the arrays) and "prepare", which the remesh report lists with the others.
  double read_seconds = 0;
  double prepare_seconds = 0;
};

/// Reads `path` (.obj, .off, .ply, .stl, .gltf, .glb) and prepares it. Progress stages
/// "read" and "prepare". Throws InputError / IoError for the file,
/// TopologyError when it cannot be made a manifold, OptionError for a bad weld.
LoadedMesh load_mesh(const std::string& path, const LoadOptions& options = {}, const Progress& progress = {});

/// Reads a whole mesh file held in memory (an upload); `name` is the file's
/// name: its extension picks the format and it stands for the file in
/// messages and reports. glTF can use only embedded buffers. Throws as
/// load_mesh(path), InputError for an extension no reader has.
LoadedMesh load_mesh_from_buffer(std::string_view data, const std::string& name, const LoadOptions& options = {},
                                 const Progress& progress = {});

/// Prepares a mesh given as arrays: `xyz` holds 3 coordinates per vertex,
/// each face is a list of at least 3 vertex indices (0-based; polygons are
/// triangulated). `name` stands for the file in messages and reports.
/// Throws InputError naming `name` and the item for a non-finite coordinate,
/// an index out of range or a face of fewer than 3 vertices; otherwise as
/// load_mesh.
LoadedMesh load_mesh(const std::vector<double>& xyz, const std::vector<std::vector<Index>>& faces,
                     const std::string& name, const LoadOptions& options = {}, const Progress& progress = {});

/// The PolyMesh of those arrays, checked as load_mesh checks them.
PolyMesh mesh_from_arrays(const std::vector<double>& xyz, const std::vector<std::vector<Index>>& faces,
                          const std::string& name);

}  // namespace hquad::api
