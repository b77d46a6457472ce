// The API layer front ends call (src/hquad/api/): loading from arrays,
// choosing constraints, the field, the staged outputs and the multi-value
// runs, which write every file or none.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "hquad/hquad.h"
#include "cli_runner.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace hquad;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Api : public ::testing::Test {
 protected:
  std::vector<std::string> files() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_.path())) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
  test::ScratchDir dir_{"api"};
};

template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "nothing thrown";
}

}  // namespace

TEST_F(Api, ArraysLoadLikeTheFileAndBadArraysNameTheItem) {
  const auto s = shapes::torus(24, 12);
  const fs::path p = dir_ / "t.obj";
  write_mesh(p.string(), s.poly());
  std::vector<std::string> stages;
  api::Progress progress;
  progress.stage = [&](const std::string& name, double seconds, const std::string&) {
    EXPECT_GE(seconds, 0.0);
    stages.push_back(name);
  };
  const api::LoadedMesh from_file = api::load_mesh(p.string(), {}, progress);
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "prepare"}));
  const api::LoadedMesh from_arrays = api::load_mesh(s.xyz(), s.face_lists(), "arrays");
  api::Json a = api::mesh_report(from_file), b = api::mesh_report(from_arrays);
  EXPECT_EQ(b["file"], "arrays");
  a.erase("file");
  b.erase("file");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["genus"], 1);

  std::vector<double> xyz = s.xyz();
  xyz[4] = std::nan("");
  EXPECT_EQ(message_of<InputError>([&] { api::mesh_from_arrays(xyz, s.face_lists(), "m"); }),
            "m: vertex 1 has a NaN or infinite y coordinate");
  auto faces = s.face_lists();
  faces[7][2] = 9999;
  EXPECT_EQ(message_of<InputError>([&] { api::mesh_from_arrays(s.xyz(), faces, "m"); }),
            "m: face 7 refers to vertex 9999 but there are only 288 vertices");
  faces = s.face_lists();
  faces[3].pop_back();
  EXPECT_EQ(message_of<InputError>([&] { api::mesh_from_arrays(s.xyz(), faces, "m"); }),
            "m: face 3 has 2 vertices; a face needs at least 3");
  xyz = s.xyz();
  xyz.pop_back();
  EXPECT_EQ(message_of<InputError>([&] { api::mesh_from_arrays(xyz, s.face_lists(), "m"); }),
            "m: 863 coordinates is not a whole number of vertices (3 per vertex)");
}

TEST_F(Api, RepairReportHasEveryCountOnce) {
  RepairReport r;
  r.welded = 1;
  r.degenerate_faces = 2;
  r.unreferenced = 3;
  r.flipped = 4;
  r.split_vertices = 5;
  r.triangulated_polygons = 6;
  r.edge_splits = 7;
  r.non_manifold_edges_split = 8;
  const api::Json j = api::repairs_report(r);
  EXPECT_EQ(j, api::Json({{"welded", 1},
                          {"degenerate_faces", 2},
                          {"unreferenced", 3},
                          {"non_manifold_edges_split", 8},
                          {"flipped", 4},
                          {"split_vertices", 5},
                          {"triangulated_polygons", 6},
                          {"edge_splits", 7}}));
  EXPECT_EQ(api::repairs_summary(r),
            "1 vertices welded, 2 degenerate faces removed, 7 edges split to close zero-area gaps, 3 unreferenced "
            "vertices dropped, 4 faces flipped, 8 non-manifold edges cut, 5 pinched vertices split, 6 polygons triangulated");
  EXPECT_EQ(api::repairs_summary(RepairReport{}), "no repairs needed");
}

TEST_F(Api, ConstraintChoices) {
  const auto s = shapes::cylinder(12, 30, 1.0, 8.0);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "cyl");
  std::vector<std::string> notes;
  api::Progress progress;
  progress.note = [&](const std::string& t) { notes.push_back(t); };
  // An empty spec `{}` is no constraints: automatic, as without a file.
  api::ConstraintRequest empty;
  api::parse_constraint_json(empty, "{}", "e.json");
  const api::ChosenConstraints a = api::choose_constraints(empty, l, api::field_cluster_radius(l.prepared), progress);
  EXPECT_EQ(a.method, api::ConstraintMethod::Auto);
  EXPECT_EQ(std::string(api::method_name(a.method)), "auto");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("automatic constraints: ", 0), 0u) << notes[0];
  EXPECT_EQ(a.automatic.seeds.size(), 1u);
  EXPECT_GE(a.automatic.maxima.size(), 1u);
  EXPECT_EQ(api::auto_constraints_report(a.automatic)["raw_maxima"], a.automatic.raw_maxima);
  // The editable spec of those constraints resolves back to the same vertices.
  api::ConstraintRequest again;
  again.spec = api::constraints_as_spec(a, l);
  const api::ChosenConstraints b = api::choose_constraints(again, l, 0);
  EXPECT_EQ(b.method, api::ConstraintMethod::File);
  auto pairs = [](const VertexConstraints& c) {  // resolving orders them by vertex
    std::map<Index, double> m;
    for (std::size_t k = 0; k < c.vertices.size(); ++k) m[c.vertices[k]] = c.values[k];
    return m;
  };
  EXPECT_EQ(pairs(b.vertex), pairs(a.vertex));
  EXPECT_EQ(pairs(a.vertex).size(), a.vertex.vertices.size());
  // Diameter; and a spec error names the spec.
  api::ConstraintRequest d;
  d.diameter = true;
  EXPECT_EQ(api::choose_constraints(d, l, 0).vertex.vertices.size(), 2u);
  api::ConstraintRequest bad;
  api::parse_constraint_json(bad, R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})",
                             "c.json");
  EXPECT_EQ(message_of<ConstraintError>([&] { api::choose_constraints(bad, l, 0); })
                .rfind("c.json: points[1]: vertex 99999 does not exist", 0),
            0u);
  bad.diameter = true;
  EXPECT_EQ(message_of<OptionError>([&] { api::choose_constraints(bad, l, 0); }),
            "give a constraint file or --auto / --diameter, not both");
}

TEST_F(Api, FieldFileRoundTripAndMismatch) {
  const auto s = shapes::torus(40, 16);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus");
  api::ConstraintRequest d;
  d.diameter = true;
  const api::ChosenConstraints c = api::choose_constraints(d, l, 0);
  api::FieldOptions fo;
  fo.gradient = true;
  const api::FieldResult f = api::compute_field(l, c, fo);
  ASSERT_TRUE(f.gradient.has_value());
  EXPECT_EQ(f.gradient->g1.size(), l.prepared.mesh.num_faces());
  EXPECT_TRUE(f.critical.morse_ok);
  const fs::path p = dir_ / "f.ply";
  write_file_atomically(p.string(), api::field_file_contents(p.string(), l, f.u));
  EXPECT_EQ(api::read_field_for(p.string(), l.prepared), f.u);
  const auto other = shapes::torus(30, 12);
  const api::LoadedMesh lo = api::load_mesh(other.xyz(), other.face_lists(), "other");
  const std::string m = message_of<OptionError>([&] { api::read_field_for(p.string(), lo.prepared); });
  EXPECT_NE(m.find("does not belong to this mesh: 640 vertices, the prepared mesh has 360"), std::string::npos) << m;
  // The report of the field has the keys `hquad field --json` prints.
  const api::Json j = api::field_report(l, c, fo, f, p.string());
  for (const char* k : {"minima", "maxima", "saddles", "morse_ok", "solve_seconds", "constraint_method", "weights",
                        "constrained_vertices", "output", "repairs", "per_component"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_FALSE(j.contains("weights_used"));  // only with the mean-value fallback
}

TEST_F(Api, StagedOutputWritesAllOrNothing) {
  const fs::path a = dir_ / "a.txt", b = dir_ / "b.txt";
  std::ofstream(a) << "old";
  {
    StagedOutput out;
    out.add(a.string(), "new a");
    out.add(b.string(), "new b");
    EXPECT_EQ(out.size(), 2u);
    EXPECT_EQ(slurp(a), "old");  // nothing in place before commit
  }  // dropped: a later step failed
  EXPECT_EQ(files(), (std::vector<std::string>{"a.txt"}));
  EXPECT_EQ(slurp(a), "old");
  {
    StagedOutput out;
    out.add(a.string(), "new a");
    EXPECT_THROW(out.add((dir_ / "no" / "c.txt").string(), "c"), IoError);
    EXPECT_EQ(out.size(), 0u);  // a failed add discards what was staged
  }
  EXPECT_EQ(files(), (std::vector<std::string>{"a.txt"}));
  StagedOutput out;
  out.add(a.string(), "new a");
  out.add(b.string(), "new b");
  out.commit();
  EXPECT_EQ(slurp(a), "new a");
  EXPECT_EQ(slurp(b), "new b");
  EXPECT_EQ(files(), (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(Api, MultiValueRunsWriteEveryOutputOrNone) {
  const auto s = shapes::torus(60, 24);
  const api::LoadedMesh l = api::load_mesh(s.xyz(), s.face_lists(), "torus");
  api::RemeshRequest req;
  req.output = (dir_ / "m_{}.obj").string();
  req.report = (dir_ / "m.json").string();
  req.vary = api::RunParameter::TargetVertices;
  req.values = {{300, "300"}, {600, "600"}};
  req.constraints.diameter = true;
  const std::vector<api::PlannedRun> plan = api::plan_runs(req);
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[1].output, (dir_ / "m_600.obj").string());
  EXPECT_TRUE(plan[1].report.empty());  // one combined report
  const api::RemeshRunsResult r = api::remesh_runs(l, req, plan);
  EXPECT_EQ(files(), (std::vector<std::string>{"m.json", "m_300.obj", "m_600.obj"}));
  const api::Json rep = api::Json::parse(slurp(dir_ / "m.json"));
  ASSERT_EQ(rep["runs"].size(), 2u);
  EXPECT_EQ(rep["runs"][1]["output"], plan[1].output);
  EXPECT_EQ(rep["runs"][1]["options"]["target_vertices"], 600);
  EXPECT_EQ(rep["runs"][0]["constraint_method"], "diameter");
  EXPECT_EQ(api::remesh_reports(l, req, r)["runs"].size(), 2u);

  // The second value fails (a spacing larger than the model): nothing of the
  // first is written, and the files already there keep their bytes.
  const std::string before = slurp(dir_ / "m_300.obj");
  api::RemeshRequest bad = req;
  bad.vary = api::RunParameter::Spacing;
  bad.values = {{0.4, "0.4"}, {1000, "1000"}};
  bad.output = (dir_ / "m_{}.obj").string();
  std::ofstream(dir_ / "m_0.4.obj") << "old";
  const std::vector<api::PlannedRun> bad_plan = api::plan_runs(bad);
  EXPECT_THROW(api::remesh_runs(l, bad, bad_plan), OptionError);
  EXPECT_EQ(files(), (std::vector<std::string>{"m.json", "m_0.4.obj", "m_300.obj", "m_600.obj"}));
  EXPECT_EQ(slurp(dir_ / "m_0.4.obj"), "old");
  EXPECT_EQ(slurp(dir_ / "m_300.obj"), before);
  EXPECT_EQ(api::Json::parse(slurp(dir_ / "m.json"))["runs"].size(), 2u);
}

TEST_F(Api, PlanRunsChecksBeforeAnyWork) {
  api::RemeshRequest req;
  req.output = (dir_ / "o.obj").string();
  req.vary = api::RunParameter::Spacing;
  req.values = {{0.1, "0.1"}, {0.2, "0.2"}};
  EXPECT_EQ(message_of<OptionError>([&] { api::plan_runs(req); }),
            "several values of --spacing/--target-vertices need a {} in OUT for the value");
  req.values = {{0, "0"}};
  EXPECT_EQ(message_of<OptionError>([&] { api::plan_runs(req); }), "--spacing takes positive numbers, not '0'");
  req.vary = api::RunParameter::TargetVertices;
  for (double n : {0.0, -5.0, 2.5, 1e9}) {
    req.values = {{n, "n"}};
    EXPECT_EQ(message_of<OptionError>([&] { api::plan_runs(req); }),
              "--target-vertices must be whole numbers between 4 and 100000000, not 'n'");
  }
  req.values = {};
  req.output = (dir_ / "o.stl").string();
  EXPECT_EQ(message_of<api::OutputError>([&] { api::plan_runs(req); }),
            "'" + req.output + "': writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb");
  req.output = (dir_ / "o.obj").string();
  req.field_file = "f.ply";
  req.constraints.diameter = true;
  EXPECT_EQ(message_of<OptionError>([&] { api::plan_runs(req); }),
            "--field gives the field; constraints options cannot change it");
  EXPECT_TRUE(files().empty());
}
