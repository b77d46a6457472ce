// hquad info: read and prepare a mesh; report its topology and repairs.
#include <iostream>
#include <memory>

#include "cli.h"

namespace hquad_cli {
namespace {

int run_info(const CommonArgs& a) {
  const hquad::api::LoadOptions lo = load_options(a);
  const hquad::api::LoadedMesh l = hquad::api::load_mesh(a.input, lo, stderr_progress(a.quiet || a.json));
  const hquad::api::Json j = hquad::api::mesh_report(l);
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::cout << "file:                 " << a.input << "\n"
            << "input:                " << l.input.num_vertices() << " vertices, " << l.input.num_faces()
            << " faces\n"
            << "prepared:             " << j["vertices"] << " vertices, " << j["faces"] << " triangles, "
            << j["edges"] << " edges\n"
            << "components:           " << j["components"] << "\n"
            << "boundary loops:       " << j["boundary_loops"] << "\n"
            << "Euler characteristic: " << j["euler_characteristic"] << "\n"
            << "genus:                " << j["genus"] << "\n"
            << "bbox diagonal:        " << j["bbox_diagonal"] << "\n"
            << "repairs:              " << hquad::api::repairs_summary(l.prepared.repairs) << "\n";
  int k = 0;
  for (const auto& c : j["per_component"])
    std::cout << "  component " << k++ << ": " << c["vertices"] << " vertices, " << c["faces"]
              << " faces, chi " << c["euler_characteristic"] << ", genus " << c["genus"] << ", "
              << c["boundary_loops"] << " boundary loops\n";
  return kOk;
}

}  // namespace

Subcommand add_info(CLI::App& app) {
  auto args = std::make_shared<CommonArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Read and prepare a mesh; report its topology and repairs");
  add_common(cmd, *args);
  return {cmd, [args] { return run_info(*args); }};
}

}  // namespace hquad_cli
