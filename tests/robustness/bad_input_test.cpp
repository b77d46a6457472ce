// Robustness of the hquad program against bad input (issue 6). Every input is
// generated here; every case runs the real CLI under `timeout 60` and checks
// the documented outcome (docs/ERRORS.md):
//   - the exit code (0 ok, 1 usage, 2 bad input file, 3 bad constraints or
//     options incl. unwritable output, 4 internal);
//   - on failure, exactly one line of stderr containing "error:", and no file
//     (output or temporary) left in the output folder;
//   - never a crash (signal, exit >= 128) and never a hang (timeout: 124).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/io/write_mesh.h"
#include "shapes.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hquad;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

struct CmdRun {
  int code = -1;  ///< exit code; 128+N for a signal, 124 for the timeout
  std::string out, err;
  std::string cmd;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t error_lines(const std::string& s) {
  std::size_t n = 0;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (line.find("error:") != std::string::npos) ++n;
  return n;
}

std::string obj_of(const std::vector<Vec3>& p, const std::vector<std::vector<int>>& faces_1based) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3& v : p) s << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& f : faces_1based) {
    s << 'f';
    for (int i : f) s << ' ' << i;
    s << '\n';
  }
  return s.str();
}

std::string obj_of(const shapes::Shape& sh, double scale = 1.0, Vec3 offset = Vec3(0, 0, 0), int first = 1) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3& v : sh.positions) {
    const Vec3 q = v * scale + offset;
    s << "v " << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
  }
  for (const Triangle& t : sh.triangles) s << "f " << t[0] + first << ' ' << t[1] + first << ' ' << t[2] + first << '\n';
  return s.str();
}

/// A flat grid with some interior cells cut out (a mesh with holes).
std::string grid_with_holes(int n, int* holes) {
  std::ostringstream s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s << "v " << double(i) / n << ' ' << double(j) / n << " 0\n";
  auto id = [&](int i, int j) { return j * (n + 1) + i + 1; };
  *holes = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // Two 2x2-cell holes, well separated and away from the border.
      const bool hole1 = (i == 3 || i == 4) && (j == 3 || j == 4);
      const bool hole2 = (i == n - 5 || i == n - 4) && (j == n - 5 || j == n - 4);
      if (hole1 || hole2) continue;
      s << "f " << id(i, j) << ' ' << id(i + 1, j) << ' ' << id(i + 1, j + 1) << '\n';
      s << "f " << id(i, j) << ' ' << id(i + 1, j + 1) << ' ' << id(i, j + 1) << '\n';
    }
  *holes = 2;
  return s.str();
}

/// A Moebius band of n quads split into triangles.
std::string moebius(int n) {
  std::vector<Vec3> p;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * pi * i / n;
    const Vec3 c(2 * std::cos(t), 2 * std::sin(t), 0);
    const Vec3 radial(std::cos(t), std::sin(t), 0);
    const Vec3 w = std::cos(t / 2) * radial + std::sin(t / 2) * Vec3(0, 0, 1);
    p.push_back(c + 0.5 * w);  // top i = 2i+1
    p.push_back(c - 0.5 * w);  // bottom i = 2i+2
  }
  std::vector<std::vector<int>> f;
  for (int i = 0; i < n; ++i) {
    const int t0 = 2 * i + 1, b0 = 2 * i + 2;
    int t1 = 2 * (i + 1) + 1, b1 = 2 * (i + 1) + 2;
    if (i == n - 1) {  // the half twist: top meets bottom
      t1 = 2;
      b1 = 1;
    }
    f.push_back({t0, b0, b1});
    f.push_back({t0, b1, t1});
  }
  return obj_of(p, f);
}

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hquad_rob_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string in(const std::string& name) const { return (dir_ / name).string(); }
  std::string out(const std::string& name) const { return (dir_ / "out" / name).string(); }

  CmdRun run(const std::string& args) const {
    const fs::path o = dir_ / "stdout.txt", e = dir_ / "stderr.txt";
    CmdRun r;
    r.cmd = "hquad " + args;
    const std::string cmd =
        "timeout 60 " + std::string(HQUAD_CLI_PATH) + " " + args + " >" + o.string() + " 2>" + e.string();
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
  }
  std::vector<std::string> out_files() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) v.push_back(e.path().filename().string());
    return v;
  }

  /// Runs `args`, expects failure with `code`, one "error:" line containing
  /// every string of `needles`, and an empty output folder.
  CmdRun fails(const std::string& args, int code, std::vector<std::string> needles = {}) const {
    const CmdRun r = run(args);
    const std::string ctx = "command: " + r.cmd + "\nexit: " + std::to_string(r.code) + "\nstderr:\n" + r.err;
    EXPECT_LT(r.code, 124) << "crash or hang\n" << ctx;
    EXPECT_EQ(r.code, code) << ctx;
    EXPECT_EQ(error_lines(r.err), 1u) << ctx;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "'\n" << ctx;
    const auto left = out_files();
    EXPECT_TRUE(left.empty()) << "left in the output folder: " << (left.empty() ? "" : left[0]) << "\n" << ctx;
    return r;
  }
  /// Runs `args` (with --json), expects success and returns the JSON on stdout.
  json succeeds(const std::string& args) const {
    const CmdRun r = run(args + " --json");
    EXPECT_EQ(r.code, 0) << "command: " << r.cmd << "\nstderr:\n" << r.err;
    EXPECT_EQ(error_lines(r.err), 0u) << r.err;
    if (r.code != 0) return json();
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out;
      return json();
    }
  }

  fs::path dir_;
};

const std::string kTetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

}  // namespace

// ---------------------------------------------------------------- files

TEST_F(Robustness, EmptyFile) {
  for (const char* ext : {"obj", "off", "ply", "stl"}) {
    write(std::string("empty.") + ext, "");
    fails("info " + in(std::string("empty.") + ext), 2, {"empty." + std::string(ext)});
  }
  write("empty.obj", "");
  fails("remesh " + in("empty.obj") + " " + out("o.obj"), 2);
}

TEST_F(Robustness, TruncatedFile) {
  // OFF whose header promises more vertices and faces than the file holds.
  write("t.off", "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n");
  fails("info " + in("t.off"), 2, {"t.off"});
  // Binary STL: the header counts 100 triangles, two are present.
  std::string stl(80, ' ');
  const std::uint32_t n = 100;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(2 * 50, '\0');
  write("t.stl", stl);
  fails("info " + in("t.stl"), 2, {"t.stl"});
  // Binary PLY cut in the middle of the vertex list.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  ply.append(3 * 12 + 5, '\0');
  write("t.ply", ply);
  fails("info " + in("t.ply"), 2, {"t.ply", "byte"});
  // OBJ cut in the middle of a face line: "f 1 2" is too short.
  write("t.obj", kTetra.substr(0, kTetra.size() - 4));
  fails("info " + in("t.obj"), 2, {"t.obj:8"});
  fails("remesh " + in("t.obj") + " " + out("o.obj"), 2);
}

TEST_F(Robustness, BinaryGarbage) {
  std::mt19937 rng(6);
  std::string bytes(4099, '\0');
  for (char& c : bytes) c = char(rng() & 0xff);
  for (const char* ext : {"obj", "off", "ply", "stl"}) {
    const std::string name = std::string("garbage.") + ext;
    write(name, bytes);
    fails("info " + in(name), 2, {name});
  }
  // Garbage after a valid-looking header.
  write("g.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + bytes);
  fails("info " + in("g.ply"), 2, {"g.ply"});
  write("g.off", "OFF\n" + bytes);
  fails("info " + in("g.off"), 2, {"g.off"});
}

TEST_F(Robustness, NonFiniteCoordinates) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    write("nf.obj", "v 0 0 0\nv 1 0 0\nv " + std::string(bad) + " 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
    fails("info " + in("nf.obj"), 2, {"nf.obj:3"});
    fails("remesh " + in("nf.obj") + " " + out("o.obj"), 2);
  }
  write("nf.off", "OFF\n4 4 0\n0 0 0\n1 0 0\nnan 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n");
  fails("info " + in("nf.off"), 2, {"nf.off"});
}

TEST_F(Robustness, FaceIndexOutOfRange) {
  write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  fails("info " + in("r.obj"), 2, {"r.obj:4", "99"});
  write("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  fails("info " + in("r.off"), 2, {"r.off"});
  write("r.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n");
  fails("info " + in("r.ply"), 2, {"r.ply"});
}

TEST_F(Robustness, ObjIndexZero) {
  write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  fails("info " + in("z.obj"), 2, {"z.obj:4"});
}

TEST_F(Robustness, ObjNegativeIndices) {
  // Reaching before the first vertex is an error...
  write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  fails("info " + in("n.obj"), 2, {"n.obj:4"});
  // ... a valid relative index works, relative to the vertices read so far.
  write("ok.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf 2 -1 3\n");
  const json j = succeeds("info " + in("ok.obj"));
  EXPECT_EQ(j.value("faces", -1), 2);
  EXPECT_EQ(j.value("vertices", -1), 4);
  EXPECT_EQ(j.value("boundary_loops", -1), 1);
}

TEST_F(Robustness, FaceWithFewerThanThreeVertices) {
  write("s.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
  fails("info " + in("s.obj"), 2, {"s.obj:4"});
  write("s1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1\n");
  fails("info " + in("s1.obj"), 2, {"s1.obj:4"});
  write("s.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  fails("info " + in("s.off"), 2, {"s.off"});
}

// ---------------------------------------------------------------- topology

TEST_F(Robustness, NonManifoldEdgeIsCut) {
  // Three faces on one edge: the two that continue each other flat stay one
  // sheet, the third becomes a component of its own (strict mode refuses:
  // PrepareOptions::strict, tests/mesh/prepare_test.cpp).
  write("nm.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const json j = succeeds("info " + in("nm.obj"));
  EXPECT_EQ(j.value("components", -1), 2);
  EXPECT_EQ(j.value("vertices", -1), 7);
}

TEST_F(Robustness, BowtieVertexIsSplit) {
  // Two tetrahedra sharing one vertex (vertex 1).
  write("bow.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv -1 0 0\nv 0 -1 0\nv 0 0 -1\n"
        "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
        "f 1 6 5\nf 1 5 7\nf 5 6 7\nf 6 1 7\n");
  const json j = succeeds("info " + in("bow.obj"));
  EXPECT_GE(j["repairs"].value("split_vertices", 0), 1);
  EXPECT_EQ(j.value("components", -1), 2);
  EXPECT_EQ(j.value("vertices", -1), 8);
  EXPECT_EQ(j.value("genus", -1), 0);
}

TEST_F(Robustness, MoebiusStripIsRefused) {
  write("m.obj", moebius(24));
  fails("info " + in("m.obj"), 2, {"orient"});
  fails("remesh " + in("m.obj") + " " + out("o.obj"), 2);
}

TEST_F(Robustness, DuplicatedVerticesAreWelded) {
  const auto s = shapes::icosphere(2);
  std::vector<Vec3> p;
  std::vector<std::vector<int>> f;
  for (const Triangle& t : s.triangles) {
    const int b = int(p.size()) + 1;
    for (int k = 0; k < 3; ++k) p.push_back(s.positions[t[k]]);
    f.push_back({b, b + 1, b + 2});
  }
  write("soup.obj", obj_of(p, f));
  const json j = succeeds("info " + in("soup.obj"));
  EXPECT_EQ(j.value("vertices", -1), int(s.positions.size()));
  EXPECT_EQ(j["repairs"].value("welded", 0), int(p.size() - s.positions.size()));
  EXPECT_EQ(j.value("genus", -1), 0);
  EXPECT_EQ(j.value("boundary_loops", -1), 0);
}

TEST_F(Robustness, ZeroAreaFacesAreRepaired) {
  // A (1), B (2), M (3) = midpoint of AB, C (4) above, D (5) below. The face
  // B A M has zero area; the upper triangle A B C must be split at M.
  write("za.obj",
        "v 0 0 0\nv 2 0 0\nv 1 0 0\nv 1 1 0\nv 1 -1 0\n"
        "f 1 2 4\nf 2 1 3\nf 1 5 3\nf 3 5 2\n");
  const json j = succeeds("info " + in("za.obj"));
  EXPECT_GE(j["repairs"].value("degenerate_faces", 0), 1);
  EXPECT_EQ(j.value("faces", -1), 4);
  EXPECT_EQ(j.value("vertices", -1), 5);
  EXPECT_EQ(j.value("boundary_loops", -1), 1);
  EXPECT_EQ(j.value("euler_characteristic", -99), 1);
  // Repeated index: also a degenerate face, removed.
  write("rep.obj", kTetra + "f 1 1 2\n");
  const json k = succeeds("info " + in("rep.obj"));
  EXPECT_GE(k["repairs"].value("degenerate_faces", 0), 1);
  EXPECT_EQ(k.value("faces", -1), 4);
}

TEST_F(Robustness, IsolatedVerticesAreDropped) {
  const auto t = shapes::torus(24, 12);
  write("iso.obj", obj_of(t) + "v 10 10 10\nv -10 3 3\nv 5 5 -5\n");
  const json j = succeeds("info " + in("iso.obj"));
  EXPECT_EQ(j["repairs"].value("unreferenced", 0), 3);
  EXPECT_EQ(j.value("vertices", -1), int(t.positions.size()));
  EXPECT_EQ(j.value("genus", -1), 1);
}

// ---------------------------------------------------------------- remeshing edge cases

TEST_F(Robustness, ComponentsOfVeryDifferentSize) {
  const auto big = shapes::icosphere(3);
  const auto small = shapes::icosphere(2);
  const std::string text = obj_of(big) + obj_of(small, 1e-3, Vec3(5, 0, 0), int(big.positions.size()) + 1);
  write("two.obj", text);
  const json i = succeeds("info " + in("two.obj"));
  EXPECT_EQ(i.value("components", -1), 2);
  const json j = succeeds("remesh " + in("two.obj") + " " + out("two_q.obj") + " --target-vertices 800 -q");
  EXPECT_TRUE(fs::exists(out("two_q.obj")));
  if (!j.is_null()) {
    EXPECT_EQ(j.value("closed", false), true);
    EXPECT_EQ(j.value("manifold", false), true);
    EXPECT_EQ(j.value("euler_characteristic", -99), 4);  // two spheres
  }
  EXPECT_EQ(out_files().size(), 1u);
}

TEST_F(Robustness, SingleTriangle) {
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const json i = succeeds("info " + in("tri.obj"));
  EXPECT_EQ(i.value("faces", -1), 1);
  EXPECT_EQ(i.value("boundary_loops", -1), 1);
  const json j = succeeds("remesh " + in("tri.obj") + " " + out("tri_q.obj") + " --target-vertices 50 -q");
  EXPECT_TRUE(fs::exists(out("tri_q.obj")));
  if (!j.is_null()) {
    EXPECT_EQ(j.value("boundary_loops", -1), 1);
    EXPECT_EQ(j.value("euler_characteristic", -99), 1);
  }
}

TEST_F(Robustness, MeshWithHoles) {
  int holes = 0;
  write("holes.obj", grid_with_holes(16, &holes));
  const json i = succeeds("info " + in("holes.obj"));
  EXPECT_EQ(i.value("boundary_loops", -1), holes + 1);
  const json j = succeeds("remesh " + in("holes.obj") + " " + out("holes_q.obj") + " --target-vertices 400 -q");
  EXPECT_TRUE(fs::exists(out("holes_q.obj")));
  if (!j.is_null()) {
    EXPECT_EQ(j.value("boundary_loops", -1), holes + 1);
    EXPECT_EQ(j.value("euler_characteristic", -99), 1 - holes);
  }
}

// Decision (docs/ERRORS.md): all tolerances are relative, so a model scaled by
// 1e30 or 1e-30 is a valid input and must give the same result up to scale.
TEST_F(Robustness, ExtremeScales) {
  const auto t = shapes::torus(32, 12);
  write("unit.obj", obj_of(t));
  const json ref = succeeds("info " + in("unit.obj"));
  const json ref_r = succeeds("remesh " + in("unit.obj") + " " + out("unit_q.obj") + " --target-vertices 500 -q");
  for (double scale : {1e30, 1e-30}) {
    SCOPED_TRACE("scale " + std::to_string(std::log10(scale)));
    write("s.obj", obj_of(t, scale));
    const json j = succeeds("info " + in("s.obj"));
    if (j.is_null() || ref.is_null()) continue;
    EXPECT_EQ(j["vertices"], ref["vertices"]);
    EXPECT_EQ(j["faces"], ref["faces"]);
    EXPECT_EQ(j["genus"], ref["genus"]);
    EXPECT_EQ(j["repairs"]["welded"], 0);
    EXPECT_EQ(j["repairs"]["degenerate_faces"], 0);
    const json r = succeeds("remesh " + in("s.obj") + " " + out("s_q.obj") + " --target-vertices 500 -q");
    if (r.is_null() || ref_r.is_null()) continue;
    EXPECT_EQ(r["euler_characteristic"], 0);
    EXPECT_EQ(r["closed"], true);
    EXPECT_EQ(r["manifold"], true);
    // The target is met as for the unit model (h itself may differ a little:
    // the correction loop sees different rounding).
    EXPECT_NEAR(double(r["vertices"]), 500.0, 50.0);
    EXPECT_NEAR(double(ref_r["vertices"]), 500.0, 50.0);
    EXPECT_NEAR(double(r["spacing"]) / scale, double(ref_r["spacing"]), 0.3 * double(ref_r["spacing"]));
    fs::remove(out("s_q.obj"));
  }
}

// ---------------------------------------------------------------- constraints

TEST_F(Robustness, ConstraintNamingMissingVertex) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, {"points[1]", "99999"});
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, {"points[1]", "99999"});
  write("neg.json", R"({"points": [{"vertex": -1, "value": "min"}, {"vertex": 2, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("neg.json"), 3, {"points[0]"});
}

// README: "Errors name the item, e.g. `c.json: points[1]: vertex 99999 does
// not exist ...`": the message starts with the constraint file's name.
TEST_F(Robustness, ConstraintErrorNamesTheFile) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, {"c.json: points[1]: vertex 99999 does not exist"});
}

TEST_F(Robustness, SingleConstraint) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 3, "value": "min"}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, {"distinct constraint values"});
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, {"distinct constraint values"});
}

TEST_F(Robustness, AllConstraintsOneValue) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 3, "value": 0.5}, {"vertex": 100, "value": 0.5}],
                      "curves": [{"vertices": [10, 11, 12], "value": 0.5}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, {"distinct constraint values"});
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, {"distinct constraint values"});
  // An empty object is a valid file without constraints: the diameter default.
  write("e.json", "{}");
  EXPECT_FALSE(succeeds("field " + in("t.obj") + " -c " + in("e.json")).is_null());
  write("bad.json", "{\"points\": [");
  fails("field " + in("t.obj") + " -c " + in("bad.json"), 3, {"bad.json"});
}

// ---------------------------------------------------------------- options

TEST_F(Robustness, BadSpacing) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  for (const char* h : {"0", "-1", "-0.5", "nan", "NaN", "inf"}) {
    SCOPED_TRACE(h);
    fails("remesh " + in("t.obj") + " " + out("o.obj") + " --spacing " + h, 3, {"--spacing"});
  }
}

// Decision (docs/ERRORS.md): a spacing larger than the model (its bounding-box
// diagonal) cannot give a net of lines on it: exit 3 with a message that says
// so and gives the diagonal. A spacing below the diagonal but larger than the
// model's thickness still remeshes.
TEST_F(Robustness, SpacingLargerThanModel) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  fails("remesh " + in("t.obj") + " " + out("big.obj") + " --spacing 100", 3, {"spacing", "larger than the model"});
  const json j = succeeds("remesh " + in("t.obj") + " " + out("coarse.obj") + " --spacing 2 -q");
  EXPECT_TRUE(fs::exists(out("coarse.obj")));
  if (!j.is_null()) {
    EXPECT_EQ(j.value("euler_characteristic", -99), 0);
    EXPECT_EQ(j.value("closed", false), true);
  }
}

TEST_F(Robustness, BadTargetVertices) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  for (const char* n : {"0", "1000000000", "-5"}) {
    SCOPED_TRACE(n);
    fails("remesh " + in("t.obj") + " " + out("o.obj") + " --target-vertices " + n, 3, {"--target-vertices"});
  }
}

TEST_F(Robustness, UnwritableOutputPath) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("out_blocker", "a file where a folder is expected");
  fails("remesh " + in("t.obj") + " " + (dir_ / "no" / "such" / "dir" / "o.obj").string(), 3);
  fails("remesh " + in("t.obj") + " " + (dir_ / "out_blocker" / "o.obj").string(), 3);
  fails("remesh " + in("t.obj") + " " + (dir_ / "out").string(), 3);  // a folder
  fails("remesh " + in("t.obj") + " " + out("o.stl"), 3);  // STL cannot be written
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --report " + (dir_ / "nope" / "r.json").string(), 3);
  fails("field " + in("t.obj") + " -o " + (dir_ / "nope" / "f.ply").string(), 3);
  // The input itself missing is a bad input file.
  fails("info " + in("missing.obj"), 2, {"missing.obj"});
}

// ---------------------------------------------------------------- large file

TEST_F(Robustness, MillionFaceObjWithOneBadLineAtTheEnd) {
  const int n = 707;  // (n+1)^2 = 499849 vertices, 2 n^2 = 999698 faces
  const fs::path p = dir_ / "big.obj";
  long long lines = 0;
  {
    std::string buf;
    buf.reserve(40u << 20);
    char tmp[96];
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        buf.append(tmp, std::snprintf(tmp, sizeof tmp, "v %d %d 0\n", i, j));
        ++lines;
      }
    auto id = [&](int i, int j) { return j * (n + 1) + i + 1; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        buf.append(tmp, std::snprintf(tmp, sizeof tmp, "f %d %d %d\nf %d %d %d\n", id(i, j), id(i + 1, j),
                                      id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)));
        lines += 2;
      }
    buf += "f 1 2 x3\n";
    ++lines;
    std::ofstream(p, std::ios::binary) << buf;
  }
  ASSERT_GE(lines, 1000000);
  const auto t0 = std::chrono::steady_clock::now();
  fails("info " + p.string(), 2, {"big.obj:" + std::to_string(lines)});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, kSanitized ? 30.0 : 3.0) << "reading 1M faces to the bad last line took " << s << " s";
  fails("remesh " + p.string() + " " + out("o.obj"), 2, {"big.obj:" + std::to_string(lines)});
}
