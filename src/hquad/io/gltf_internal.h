#pragma once
// Private to src/hquad/io: glTF 2.0 reading and writing (read_gltf.cpp,
// write_gltf.cpp) and the polygon record they share
// (polygon_from_triangles.cpp).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "hquad/mesh/poly_mesh.h"
#include "hquad/mesh/tri_mesh.h"

namespace hquad::io_internal {

/// Key of the per-polygon corner counts hquad writes into `mesh.extras`. glTF
/// holds only triangles; with this array (one entry per polygon, in order,
/// polygon k owning the next size-2 triangles) a reader rebuilds the polygons.
inline constexpr const char* kGltfFaceSizesKey = "hquad_face_sizes";

/// Reads glTF 2.0, text or binary (told apart by the binary magic 'glTF',
/// not by extension): the triangle primitives of every mesh instance in the
/// default scene (all scenes without one), transformed to world space, as one
/// mesh. `base_dir` is the folder external buffer URIs are read from; null
/// when the data came from memory (external buffers are then refused).
/// Throws InputError naming `name` for anything malformed.
PolyMesh read_gltf(std::string_view data, const std::string& name, const std::string* base_dir);

/// Serialises `mesh` (already checked by the caller) as glTF 2.0: binary
/// .glb (`binary`) or text .gltf with the buffer embedded as a base64 data
/// URI, so either is one self-contained file. Throws InputError if a
/// coordinate does not fit a 32-bit float or a polygon repeats a vertex (its
/// triangles could not give it back).
std::string write_gltf(const PolyMesh& mesh, bool binary);

/// Rebuilds a polygon from its n-2 triangles (a triangulated disk with the
/// polygon's orientation): the boundary cycle, starting at the first corner of
/// the first triangle. False if the triangles do not form one simple cycle of
/// n distinct corners.
bool polygon_from_triangles(const Triangle* triangles, std::size_t n, std::vector<Index>& out);

}  // namespace hquad::io_internal
