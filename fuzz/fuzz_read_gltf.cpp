// libFuzzer harness for the glTF reader (text and binary: the content picks
// the parser). Whatever the bytes, read_mesh_from_buffer must return a mesh or
// throw hquad::Error; never crash, leak, hang or read outside its buffers.
// A mesh that reads is written back as .glb and read again, which must give
// the same polygons (the writer's face-size record round-trips).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  hquad::PolyMesh mesh;
  try {
    mesh = hquad::read_mesh_from_buffer(bytes, hquad::MeshFormat::Gltf, "fuzz");
  } catch (const hquad::Error&) {
    return 0;
  }
  if (mesh.num_faces() > 20000 || mesh.num_vertices() > 20000) return 0;
  std::string again;
  try {
    again = hquad::write_mesh_to_string(mesh, hquad::MeshFormat::Glb);
  } catch (const hquad::InputError&) {
    return 0;  // a face repeating a vertex, or a coordinate beyond float range
  }
  const hquad::PolyMesh back = hquad::read_mesh_from_buffer(again, hquad::MeshFormat::Glb, "fuzz.glb");
  if (back.face_vertices != mesh.face_vertices || back.face_start != mesh.face_start) __builtin_trap();
  return 0;
}
