// compute_runs (remesh into memory, for the Python module) and the field
// mappings between input and prepared vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "hquad/hquad.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

TEST(MemoryRuns, SameMeshAsTheWrittenRunAndNoFile) {
  const auto s = shapes::torus(60, 24);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus");
  const fs::path dir = fs::temp_directory_path() / ("hquad_memory_runs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  api::RemeshRequest file_req;
  file_req.output = (dir / "m.obj").string();
  file_req.options.target_vertices = 400;
  const api::RemeshRunsResult written = api::remesh_runs(l, file_req, api::plan_runs(file_req));

  api::RemeshRequest mem_req;
  mem_req.options.target_vertices = 400;
  std::vector<std::string> stages;
  api::Progress progress;
  progress.stage = [&](const std::string& name, double, const std::string&) { stages.push_back(name); };
  const api::RemeshRunsResult mem = api::compute_runs(l, mem_req, api::plan_memory_runs(mem_req), progress);
  ASSERT_EQ(mem.runs.size(), 1u);
  EXPECT_EQ(write_mesh_to_string(mem.runs[0].result.mesh, MeshFormat::Obj),
            write_mesh_to_string(written.runs[0].result.mesh, MeshFormat::Obj));
  EXPECT_TRUE(std::find(stages.begin(), stages.end(), "write") == stages.end());
  EXPECT_TRUE(std::find(stages.begin(), stages.end(), "tracing") != stages.end());
  EXPECT_TRUE(api::remesh_report(l, mem_req, mem, 0)["output"].is_null());
  EXPECT_EQ(api::remesh_report(l, file_req, written, 0)["output"], file_req.output);
  fs::remove_all(dir);

  // Paths have no place in a run kept in memory.
  api::RemeshRequest with_path = mem_req;
  with_path.output = "x.obj";
  EXPECT_THROW(api::plan_memory_runs(with_path), OptionError);
}

TEST(MemoryRuns, GivenFieldIsUsedAndChecked) {
  const auto s = shapes::torus(60, 24);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus");
  api::ConstraintRequest creq;
  creq.diameter = true;
  const api::ChosenConstraints chosen = api::choose_constraints(creq, l, 0);
  RemeshOptions ro;
  const RemeshField field = solve_remesh_field(l.prepared, chosen.vertex, ro);

  api::RemeshRequest req;
  req.options.target_vertices = 400;
  req.constraints.diameter = true;
  const api::RemeshRunsResult solved = api::compute_runs(l, req, api::plan_memory_runs(req));

  api::RemeshRequest given;
  given.options.target_vertices = 400;
  given.field_values = field.u;
  const api::RemeshRunsResult from_values = api::compute_runs(l, given, api::plan_memory_runs(given));
  EXPECT_EQ(from_values.constraints.method, api::ConstraintMethod::FieldValues);
  EXPECT_EQ(std::string(api::method_name(from_values.constraints.method)), "field values");
  EXPECT_EQ(write_mesh_to_string(from_values.runs[0].result.mesh, MeshFormat::Obj),
            write_mesh_to_string(solved.runs[0].result.mesh, MeshFormat::Obj));

  api::RemeshRequest short_field = given;
  short_field.field_values.pop_back();
  EXPECT_THROW(api::compute_runs(l, short_field, api::plan_memory_runs(short_field)), OptionError);
  api::RemeshRequest nan_field = given;
  nan_field.field_values[3] = std::nan("");
  EXPECT_THROW(api::compute_runs(l, nan_field, api::plan_memory_runs(nan_field)), OptionError);
  api::RemeshRequest both = given;
  both.constraints.diameter = true;
  EXPECT_THROW(api::plan_memory_runs(both), OptionError);
}

TEST(MemoryRuns, FieldMapsBetweenInputAndPreparedVertices) {
  // Two triangles whose shared edge is given twice (vertices 4 and 5 repeat
  // 1 and 2), and one unused vertex 6: welding and dropping change the count.
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  const std::vector<std::vector<Index>> faces = {{0, 1, 2}, {4, 3, 5}};
  const api::LoadedMesh l = api::load_mesh(xyz, faces, "quad");
  ASSERT_EQ(l.prepared.mesh.num_vertices(), 4u);
  VertexData<double> u(4);
  for (Index v = 0; v < 4; ++v) u[v] = 10.0 + v;
  const std::vector<double> on_input = api::field_on_input(l, u);
  ASSERT_EQ(on_input.size(), 7u);
  EXPECT_EQ(on_input[1], on_input[4]);
  EXPECT_EQ(on_input[2], on_input[5]);
  EXPECT_TRUE(std::isnan(on_input[6]));
  EXPECT_EQ(api::field_from_input(l, on_input), u);
  EXPECT_THROW(api::field_from_input(l, std::vector<double>(6, 0.0)), OptionError);

  CriticalPoints cp;
  CriticalSet set;
  set.kind = CriticalKind::Minimum;
  set.vertices = {l.prepared.input_to_mesh[4], l.prepared.input_to_mesh[0]};
  cp.sets.push_back(set);
  EXPECT_EQ(api::critical_input_vertices(l, cp, CriticalKind::Minimum), (std::vector<Index>{0, 1}));
  EXPECT_TRUE(api::critical_input_vertices(l, cp, CriticalKind::Saddle).empty());
}
