#pragma once
// Writing polygon meshes as OBJ, OFF, PLY or glTF 2.0 (.gltf, .glb), and
// atomic file output in general. Each writer builds the whole file in one
// buffer (doubles in their shortest round-trip form, so reading back gives the
// same bits; glTF stores 32-bit floats, its only position type) and writes
// it once through write_file_atomically: a reader of the target path sees
// either the old file or the complete new one, never a partial file.
#include <string>
#include <string_view>
#include <vector>

#include "hquad/io/read_mesh.h"
#include "hquad/mesh/poly_mesh.h"

namespace hquad {

/// Options of write_mesh / write_mesh_to_string.
struct WriteOptions {
  /// Optional per-vertex scalar (#V values), e.g. the harmonic field u.
  /// Written only to PLY, as an extra double vertex property: PLY is the
  /// format for fields. OBJ and OFF have no standard place for it, so it is
  /// ignored there (and in glTF). Null (default): no scalar.
  const std::vector<double>* vertex_scalar = nullptr;
  /// PLY property name of the scalar; a single word other than x, y, z.
  std::string scalar_name = "u";
  /// PLY only: binary_little_endian (true, default; compact and exact) or
  /// ascii (false). Both store doubles exactly.
  bool binary = true;
};

/// Serialises `mesh` in `format` (Obj, Off, Ply, Gltf or Glb). Positions are
/// written as doubles, faces as polygons; PLY uses a uchar face length when
/// every face has at most 255 corners and uint otherwise. glTF (one file:
/// .glb binary, .gltf with the buffer as a base64 data URI) holds float
/// positions and triangles; polygons are triangulated by ear clipping and
/// their corner counts kept in `meshes[0].extras.hquad_face_sizes`, which
/// read_mesh uses to give the polygons back.
/// Throws InputError for MeshFormat::Stl (STL cannot hold polygons), for glTF
/// a coordinate beyond float range or a face that repeats a vertex,
/// OptionError for a bad scalar_name, InternalError if the mesh is broken
/// (offsets, an index out of range, a non-finite position, a scalar of the
/// wrong size).
std::string write_mesh_to_string(const PolyMesh& mesh, MeshFormat format, const WriteOptions& options = {});

/// Writes `mesh` to `path`, format chosen by extension (.obj, .off, .ply,
/// .gltf, .glb).
/// Atomic: see write_file_atomically. Throws InputError for an unknown or
/// .stl extension, IoError naming the path if the file cannot be written, and
/// what write_mesh_to_string throws.
void write_mesh(const std::string& path, const PolyMesh& mesh, const WriteOptions& options = {});

/// Writes `content` (text or binary) to `path` atomically: the bytes go to a
/// temporary file in the same folder, which is flushed to disk and renamed
/// over `path` only when complete. On any failure the temporary is removed,
/// `path` is left as it was, and IoError names the path and the reason.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace hquad
