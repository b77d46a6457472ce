// libFuzzer harness for one mesh reader (format chosen at compile time by
// HQUAD_FUZZ_FORMAT: Obj, Off, Ply or Stl). Whatever the bytes, the reader
// must return a mesh or throw hquad::Error; never crash, leak or hang. A
// small mesh that reads is also put through prepare_mesh, which must do the
// same.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/mesh/prepare.h"

#ifndef HQUAD_FUZZ_FORMAT
#error "define HQUAD_FUZZ_FORMAT (Obj, Off, Ply or Stl)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  hquad::PolyMesh mesh;
  try {
    mesh = hquad::read_mesh_from_buffer(bytes, hquad::MeshFormat::HQUAD_FUZZ_FORMAT, "fuzz");
  } catch (const hquad::Error&) {
    return 0;
  }
  if (mesh.num_faces() > 20000 || mesh.num_vertices() > 20000) return 0;
  try {
    (void)hquad::prepare_mesh(mesh);
  } catch (const hquad::Error&) {
  }
  return 0;
}
