// Inputs the pipeline fuzzer found slow (fuzz/corpus/fuzz_pipeline/slow_*,
// from shared/data/fuzz-findings): replayed through the harness's own
// decoder, the run must finish with the face repair inside its work budget.
// The budget is a count of faces looked at, so this is no timed test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hquad/errors.h"
#include "hquad/field/resolve_constraints.h"
#include "pipeline_input.h"

namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay(const char* name) {
  const fs::path p = fs::path(HQUAD_SOURCE_DIR) / "fuzz" / "corpus" / "fuzz_pipeline" / name;
  const std::vector<std::uint8_t> bytes = read_bytes(p);
  ASSERT_FALSE(bytes.empty()) << p;
  const hquad_fuzz::PipelineInput in = hquad_fuzz::decode_pipeline_input(bytes.data(), bytes.size());
  const hquad::PreparedMesh prepared = hquad::prepare_mesh(in.mesh, in.prepare);
  const hquad::VertexConstraints vc = hquad::diameter_constraints(prepared.mesh);
  hquad::RemeshOptions ro = in.remesh;
  std::size_t repairs = 0, most = 0, budget = 0;
  ro.repair.on_repaired = [&](const hquad::RepairFacesStats& st) {
    ++repairs;
    EXPECT_LE(st.work, st.work_budget + st.work_budget / 10) << "one face's candidates overrun the budget";
    if (st.work > most) {
      most = st.work;
      budget = st.work_budget;
    }
  };
  try {
    (void)hquad::remesh(prepared, vc, ro);
  } catch (const hquad::Error&) {
    // A clean refusal is an outcome the harness accepts; the bound must hold either way.
  }
  EXPECT_GT(repairs, 0u) << "the input no longer reaches the face repair";
  EXPECT_GT(budget, 0u);
  std::cout << name << ": " << repairs << " repairs, at most " << most << " work units of " << budget << "\n";
}

}  // namespace

TEST(FuzzFindings, SlowRepairStaysInItsBudget) { replay("slow_repair"); }
TEST(FuzzFindings, SlowRepair2StaysInItsBudget) { replay("slow_repair_2"); }
