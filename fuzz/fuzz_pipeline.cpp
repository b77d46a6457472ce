// libFuzzer harness for the whole pipeline on small meshes (the bytes are
// decoded by pipeline_input.h). The result goes through prepare_mesh,
// diameter_constraints and remesh with a small target. Every step must
// succeed or throw hquad::Error; never crash, leak or hang.
#include <cstddef>
#include <cstdint>

#include "hquad/errors.h"
#include "hquad/field/resolve_constraints.h"
#include "pipeline_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const hquad_fuzz::PipelineInput in = hquad_fuzz::decode_pipeline_input(data, size);
  try {
    const hquad::PreparedMesh prepared = hquad::prepare_mesh(in.mesh, in.prepare);
    const hquad::VertexConstraints vc = hquad::diameter_constraints(prepared.mesh);
    (void)hquad::remesh(prepared, vc, in.remesh);
  } catch (const hquad::Error&) {
  }
  return 0;
}
