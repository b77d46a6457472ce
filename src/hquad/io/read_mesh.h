#pragma once
// Reading polygon and triangle meshes from OBJ, OFF, PLY, STL and glTF 2.0
// (.gltf, .glb). The readers only parse: polygons stay polygons, STL stays a triangle soup, and nothing
// is welded, oriented or triangulated (that is preparation's job). Bad input
// never crashes: every problem throws InputError with a one-line message of
// the form `NAME:LINE: problem` (text) or `NAME: byte OFFSET: problem`
// (binary data) that says what to fix.
#include <string>
#include <string_view>
#include <vector>

#include "hquad/mesh/poly_mesh.h"

namespace hquad {

/// The mesh file formats hquad knows. STL can be read but not written. Gltf
/// (text, .gltf) and Glb (binary, .glb) read the same: the content decides.
enum class MeshFormat { Obj, Off, Ply, Stl, Gltf, Glb };

/// Format from the file extension (case-insensitive .obj .off .ply .stl
/// .gltf .glb).
/// Throws InputError naming the path for any other extension.
MeshFormat format_from_path(const std::string& path);

/// Lower-case name of a format ("obj", "off", "ply", "stl", "gltf", "glb"),
/// for messages.
const char* format_name(MeshFormat format);

/// Reads the mesh at `path`, format chosen by extension. Polygons are kept as
/// polygons; coordinates are doubles in model units, exactly as stored.
/// Throws InputError for an unknown extension or malformed content, IoError if
/// the file cannot be opened or read.
PolyMesh read_mesh(const std::string& path);

/// As read_mesh(path), and also reads the per-vertex scalar property
/// `scalar_name` into `*vertex_scalar` (#V values). Only PLY files carry such
/// a property; for other formats, or when the PLY vertex element has no
/// property of that name, throws InputError.
PolyMesh read_mesh(const std::string& path, std::vector<double>* vertex_scalar,
                   const std::string& scalar_name);

/// Parses a whole file held in memory. `name_for_errors` is the file name put
/// at the start of every error message. Throws InputError on malformed data.
/// glTF from memory can use only embedded buffers (data URIs, the .glb BIN
/// chunk); read_mesh(path) also reads external buffers next to the file.
PolyMesh read_mesh_from_buffer(std::string_view data, MeshFormat format, const std::string& name_for_errors);

/// As above, also reading the per-vertex scalar `scalar_name` (PLY only; see
/// read_mesh(path, vertex_scalar, scalar_name)). A null `vertex_scalar` reads
/// no scalar.
PolyMesh read_mesh_from_buffer(std::string_view data, MeshFormat format, const std::string& name_for_errors,
                               std::vector<double>* vertex_scalar, const std::string& scalar_name);

/// Reads a whole file into memory. Throws IoError naming the path if it cannot
/// be opened or read (missing, a directory, permission denied).
std::string read_file(const std::string& path);

}  // namespace hquad
