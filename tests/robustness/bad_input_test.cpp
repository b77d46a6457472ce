// Robustness of the hquad program against bad input (issue 6). Every input is
// generated here; every case runs the real CLI under `timeout 60` and checks
// the documented outcome (docs/ERRORS.md):
//   - the exit code (0 ok, 1 usage, 2 bad input file, 3 bad constraints or
//     options incl. unwritable output, 4 internal);
//   - on failure, exactly one line of stderr containing "error:", equal to the
//     whole documented line (prefix, file, line or item, message), and no file
//     (output or temporary) left in the output folder;
//   - never a crash (signal, exit >= 128) and never a hang (timeout: 124).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "cli_runner.h"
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

using test::CmdResult;
using test::slurp;

std::size_t error_lines(const std::string& s) {
  std::size_t n = 0;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (line.find("error:") != std::string::npos) ++n;
  return n;
}

// The (last) stderr line containing "error:", without its newline.
std::string error_line(const std::string& s) {
  std::string found;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (line.find("error:") != std::string::npos) found = line;
  return found;
}

// The line a failure with exit 2 or 3 prints.
std::string err(const std::string& message) { return "hquad: error: " + message; }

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
  void SetUp() override { fs::create_directories(dir_ / "out"); }

  fs::path write(const std::string& name, const std::string& content) const { return dir_.write(name, content); }
  std::string in(const std::string& name) const { return (dir_ / name).string(); }
  std::string out(const std::string& name) const { return (dir_ / "out" / name).string(); }

  // Under a timeout: a hang is exit 124, not a test that never ends.
  CmdResult run(const std::string& args) const {
    test::RunOptions limited;
    limited.timeout_seconds = 60;
    return test::run_hquad(args, dir_.path(), limited);
  }
  std::vector<std::string> out_files() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_ / "out")) v.push_back(e.path().filename().string());
    return v;
  }

  /// Runs `args`, expects failure with `code`, exactly one "error:" line on
  /// stderr, equal to `line` (the whole line), and an empty output folder.
  CmdResult fails(const std::string& args, int code, const std::string& line) const {
    const CmdResult r = run(args);
    const std::string ctx = "command: " + r.command + "\nexit: " + std::to_string(r.code) + "\nstderr:\n" + r.err;
    EXPECT_LT(r.code, 124) << "crash or hang\n" << ctx;
    EXPECT_EQ(r.code, code) << ctx;
    EXPECT_EQ(error_lines(r.err), 1u) << ctx;
    EXPECT_EQ(error_line(r.err), line) << ctx;
    const auto left = out_files();
    EXPECT_TRUE(left.empty()) << "left in the output folder: " << (left.empty() ? "" : left[0]) << "\n" << ctx;
    return r;
  }
  /// Runs `args` (with --json), expects success and returns the JSON on stdout.
  json succeeds(const std::string& args) const {
    const CmdResult r = run(args + " --json");
    EXPECT_EQ(r.code, 0) << "command: " << r.command << "\nstderr:\n" << r.err;
    EXPECT_EQ(error_lines(r.err), 0u) << r.err;
    if (r.code != 0) return json();
    try {
      return json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out;
      return json();
    }
  }

  test::ScratchDir dir_{"rob"};
};

const std::string kTetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";

}  // namespace

// ---------------------------------------------------------------- files

TEST_F(Robustness, EmptyFile) {
  for (const char* ext : {"obj", "off", "ply", "stl"}) {
    write(std::string("empty.") + ext, "");
    fails("info " + in(std::string("empty.") + ext), 2, err(in("empty." + std::string(ext)) + (std::string(ext) == "stl" ? ": byte 0: file is empty" : ":1: file is empty")));
  }
  write("empty.obj", "");
  fails("remesh " + in("empty.obj") + " " + out("o.obj"), 2, err(in("empty.obj") + ":1: file is empty"));
}

TEST_F(Robustness, TruncatedFile) {
  // OFF whose header promises more vertices and faces than the file holds.
  write("t.off", "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n");
  fails("info " + in("t.off"), 2, err(in("t.off") + ":2: header declares 8 vertices and 6 faces, which need at least 59 bytes, but only 18 bytes "
                             "follow; the file is truncated or the counts are wrong"));
  // Binary STL: the header counts 100 triangles, two are present.
  std::string stl(80, ' ');
  const std::uint32_t n = 100;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(2 * 50, '\0');
  write("t.stl", stl);
  fails("info " + in("t.stl"), 2, err(in("t.stl") + ": byte 80: the binary STL header declares 100 triangles, which need 84 + 50 x 100 = 5084 "
                             "bytes, but the file has 184 bytes; the file is truncated or not an STL file"));
  // Binary PLY cut in the middle of the vertex list.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  ply.append(3 * 12 + 5, '\0');
  write("t.ply", ply);
  fails("info " + in("t.ply"), 2, err(in("t.ply") + ": byte 210: element 'vertex' (header line 3) declares 4 entries, which need at least 12 "
                             "bytes each, but only 41 bytes follow the header; the file is truncated or the count is wrong"));
  // OBJ cut in the middle of a face line: "f 1 2" is too short.
  write("t.obj", kTetra.substr(0, kTetra.size() - 4));
  fails("info " + in("t.obj"), 2, err(in("t.obj") + ":8: face has 1 vertices; a face needs at least 3"));
  fails("remesh " + in("t.obj") + " " + out("o.obj"), 2, err(in("t.obj") + ":8: face has 1 vertices; a face needs at least 3"));
}

TEST_F(Robustness, BinaryGarbage) {
  std::mt19937 rng(6);
  std::string bytes(4099, '\0');
  for (char& c : bytes) c = char(rng() & 0xff);
  // The readers quote the first bytes they could not parse, escaped.
  const std::string quoted = "'\\x8a\\xc9\\xe3\\xd4jmOjP>\\x19\\x01KM\\xb9\\x1a\\xef\\xa1\\xecnD\\xa1\\x08\\x82...'";
  const std::map<std::string, std::string> garbage_line = {
      {"obj", err(in("garbage.obj") + ":1: unexpected " + quoted +
                  " at the start of a line; an OBJ file has lines such as 'v x y z' and 'f 1 2 3'")},
      {"off", err(in("garbage.off") + ":1: not an OFF file: it must start with 'OFF' (found " + quoted + ")")},
      {"ply", err(in("garbage.ply") + ":1: not a PLY file: the first line must be 'ply' (found " + quoted + ")")},
      {"stl", err(in("garbage.stl") + ": byte 80: the binary STL header declares 3091932295 triangles, which need 84 "
                  "+ 50 x 3091932295 = 154596614834 bytes, but the file has 4099 bytes; the file is truncated or "
                  "not an STL file")}};
  for (const char* ext : {"obj", "off", "ply", "stl"}) {
    const std::string name = std::string("garbage.") + ext;
    write(name, bytes);
    fails("info " + in(name), 2, garbage_line.at(ext));
  }
  // Garbage after a valid-looking header.
  write("g.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + bytes);
  fails("info " + in("g.ply"), 2, err(in("g.ply") + ":4: unexpected " + quoted + " in the PLY header; expected format, element, property, comment or end_header"));
  write("g.off", "OFF\n" + bytes);
  fails("info " + in("g.off"), 2, err(in("g.off") + ":2: expected the vertex count (a whole number >= 0) in the counts line 'V F E', found " + quoted));
}

TEST_F(Robustness, NonFiniteCoordinates) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    write("nf.obj", "v 0 0 0\nv 1 0 0\nv " + std::string(bad) + " 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n");
    fails("info " + in("nf.obj"), 2, err(in("nf.obj") + ":3: vertex 3 has a NaN or infinite x coordinate '" + std::string(bad) + "'"));
    fails("remesh " + in("nf.obj") + " " + out("o.obj"), 2, err(in("nf.obj") + ":3: vertex 3 has a NaN or infinite x coordinate '" + std::string(bad) + "'"));
  }
  write("nf.off", "OFF\n4 4 0\n0 0 0\n1 0 0\nnan 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n");
  fails("info " + in("nf.off"), 2, err(in("nf.off") + ":5: vertex 2 has a NaN or infinite x coordinate 'nan'"));
}

TEST_F(Robustness, FaceIndexOutOfRange) {
  write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  fails("info " + in("r.obj"), 2, err(in("r.obj") + ":4: face refers to vertex 99 but the file defines only 3 vertices"));
  write("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  fails("info " + in("r.off"), 2, err(in("r.off") + ":6: face 0 refers to vertex 3 but the file has 3 vertices (0 to 2)"));
  write("r.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n");
  fails("info " + in("r.ply"), 2, err(in("r.ply") + ":13: face 0 refers to vertex -1 but the file has 3 vertices (0 to 2)"));
}

TEST_F(Robustness, ObjIndexZero) {
  write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  fails("info " + in("z.obj"), 2, err(in("z.obj") + ":4: vertex index 0 is invalid; OBJ counts vertices from 1 (or backwards from -1)"));
}

TEST_F(Robustness, ObjNegativeIndices) {
  // Reaching before the first vertex is an error...
  write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  fails("info " + in("n.obj"), 2, err(in("n.obj") + ":4: relative vertex index -4 reaches before the first vertex (only 3 vertices are defined above this line)"));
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
  fails("info " + in("s.obj"), 2, err(in("s.obj") + ":4: face has 2 vertices; a face needs at least 3"));
  write("s1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1\n");
  fails("info " + in("s1.obj"), 2, err(in("s1.obj") + ":4: face has 1 vertices; a face needs at least 3"));
  write("s.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  fails("info " + in("s.off"), 2, err(in("s.off") + ":6: face 0 has 2 vertices; a face needs at least 3"));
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
  EXPECT_EQ(j["repairs"].value("non_manifold_edges_split", -1), 1);
  fails("remesh " + in("nm.obj") + " " + out("o.obj") + " --strict", 2,
        err("non-manifold edge between vertices 0 and 1 (0-based): 3 faces share it"));
}

TEST_F(Robustness, NonManifoldEdgeIsRefusedWhenStrict) {
  write("nm.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  fails("info " + in("nm.obj") + " --strict", 2, err("non-manifold edge between vertices 0 and 1 (0-based): 3 faces share it"));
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
  const std::string moebius_line =
      err("the component containing input face 46 is not orientable (a Moebius-like band), detected at the edge "
          "between vertices 0 and 46 (0-based)");
  fails("info " + in("m.obj"), 2, moebius_line);
  fails("remesh " + in("m.obj") + " " + out("o.obj"), 2, moebius_line);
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
  const std::string missing_vertex =
      err(in("c.json") + ": points[1]: vertex 99999 does not exist (the input has 288 vertices, numbered from 0)");
  write("c.json", R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, missing_vertex);
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, missing_vertex);
  write("neg.json", R"({"points": [{"vertex": -1, "value": "min"}, {"vertex": 2, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("neg.json"), 3, err(in("neg.json") + ": points[0].vertex: a vertex index must be a non-negative integer (0-based), got -1"));
}

// README: "Errors name the item, e.g. `c.json: points[1]: vertex 99999 does
// not exist ...`": the message starts with the constraint file's name.
TEST_F(Robustness, ConstraintErrorNamesTheFile) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 0, "value": "min"}, {"vertex": 99999, "value": "max"}]})");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, err(in("c.json") + ": points[1]: vertex 99999 does not exist (the input has 288 vertices, numbered from 0)"));
}

TEST_F(Robustness, SingleConstraint) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 3, "value": "min"}]})");
  const std::string single = err(
      "component 0 (288 vertices, e.g. vertex 0) has fewer than two distinct constraint values (all 1 are 0); a "
      "harmonic field needs at least two");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, single);
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, single);
}

TEST_F(Robustness, AllConstraintsOneValue) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("c.json", R"({"points": [{"vertex": 3, "value": 0.5}, {"vertex": 100, "value": 0.5}],
                      "curves": [{"vertices": [10, 11, 12], "value": 0.5}]})");
  const std::string one_value = err(
      "component 0 (288 vertices, e.g. vertex 0) has fewer than two distinct constraint values (all 5 are 0.5); a "
      "harmonic field needs at least two");
  fails("field " + in("t.obj") + " -c " + in("c.json"), 3, one_value);
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " -c " + in("c.json"), 3, one_value);
  // An empty object is a valid file without constraints: as without -c,
  // automatic constraints (or the diameter's ends with --diameter).
  write("e.json", "{}");
  const json e = succeeds("field " + in("t.obj") + " -c " + in("e.json"));
  EXPECT_EQ(e.value("constraint_method", ""), "auto");
  EXPECT_TRUE(e.contains("auto_constraints"));
  const json d = succeeds("field " + in("t.obj") + " -c " + in("e.json") + " --diameter");
  EXPECT_EQ(d.value("constraint_method", ""), "diameter");
  EXPECT_EQ(d.value("constrained_vertices", 0), 2);
  write("bad.json", "{\"points\": [");
  fails("field " + in("t.obj") + " -c " + in("bad.json"), 3, err(in("bad.json") + ": not valid JSON (byte 13): parse error at line 1, column 13: syntax error while parsing "
                             "value - unexpected end of input; expected '[', '{', or a literal"));
}

// ---------------------------------------------------------------- options

TEST_F(Robustness, BadSpacing) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  for (const char* h : {"0", "-1", "-0.5", "nan", "NaN", "inf"}) {
    SCOPED_TRACE(h);
    fails("remesh " + in("t.obj") + " " + out("o.obj") + " --spacing " + h, 3, err("--spacing takes positive numbers, not '" + std::string(h) + "'"));
  }
}

// Decision (docs/ERRORS.md): a spacing larger than the model (its bounding-box
// diagonal) cannot give a net of lines on it: exit 3 with a message that says
// so and gives the diagonal. A spacing below the diagonal but larger than the
// model's thickness still remeshes.
TEST_F(Robustness, SpacingLargerThanModel) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  fails("remesh " + in("t.obj") + " " + out("big.obj") + " --spacing 100", 3, err("spacing 100.000000 is larger than the model (bounding-box diagonal 7.764020)"));
  const json j = succeeds("remesh " + in("t.obj") + " " + out("coarse.obj") + " --spacing 2 -q");
  EXPECT_TRUE(fs::exists(out("coarse.obj")));
  if (!j.is_null()) {
    EXPECT_EQ(j.value("euler_characteristic", -99), 0);
    EXPECT_EQ(j.value("closed", false), true);
  }
}

TEST_F(Robustness, BadFeatureAngle) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  for (const char* deg : {"200", "-1", "180"}) {
    SCOPED_TRACE(deg);
    fails("remesh " + in("t.obj") + " " + out("o.obj") + " --feature-angle " + deg, 3,
          err("feature angle must be in [0, 180) degrees (got " + std::to_string(std::stod(deg)) + ")"));
  }
}

TEST_F(Robustness, BadTargetVertices) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  for (const char* n : {"0", "1000000000", "-5"}) {
    SCOPED_TRACE(n);
    fails("remesh " + in("t.obj") + " " + out("o.obj") + " --target-vertices " + n, 3, err("--target-vertices must be whole numbers between 4 and 100000000, not '" + std::string(n) + "'"));
  }
}

TEST_F(Robustness, UnwritableOutputPath) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  write("out_blocker", "a file where a folder is expected");
  const fs::path no_dir = dir_ / "no" / "such" / "dir", blocker = dir_ / "out_blocker", nope = dir_ / "nope";
  fails("remesh " + in("t.obj") + " " + (dir_ / "no" / "such" / "dir" / "o.obj").string(), 3, err("cannot write '" + no_dir.string() + "/o.obj': the folder '" + no_dir.string() + "' does not exist"));
  fails("remesh " + in("t.obj") + " " + (dir_ / "out_blocker" / "o.obj").string(), 3, err("cannot write '" + blocker.string() + "/o.obj': '" + blocker.string() + "' is a file, not a folder"));
  fails("remesh " + in("t.obj") + " " + (dir_ / "out").string(), 3, err("'" + (dir_ / "out").string() + "': unknown mesh format (no file extension); use a file ending in .obj, .off, .ply, .stl, .gltf or .glb"));  // a folder
  fails("remesh " + in("t.obj") + " " + out("o.stl"), 3, err("'" + out("o.stl") + "': writing STL is not supported (it cannot hold polygons); use .obj, .off, .ply, .gltf or .glb"));  // STL cannot be written
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --report " + (dir_ / "nope" / "r.json").string(), 3, err("cannot write '" + nope.string() + "/r.json': the folder '" + nope.string() + "' does not exist"));
  fails("field " + in("t.obj") + " -o " + (dir_ / "nope" / "f.ply").string(), 3, err("cannot write '" + nope.string() + "/f.ply': the folder '" + nope.string() + "' does not exist"));
  // The input itself missing is a bad input file.
  fails("info " + in("missing.obj"), 2, err("cannot open '" + in("missing.obj") + "': No such file or directory"));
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
  fails("info " + p.string(), 2, err(p.string() + ":" + std::to_string(lines) + ": expected a vertex index, found 'x3'"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, kSanitized ? 30.0 : 3.0) << "reading 1M faces to the bad last line took " << s << " s";
  fails("remesh " + p.string() + " " + out("o.obj"), 2, err(p.string() + ":" + std::to_string(lines) + ": expected a vertex index, found 'x3'"));
}

// ---------------------------------------------------------------- usage, all-or-nothing, internal

// docs/ERRORS.md: a value that is not a number is a usage error (exit 1),
// also as an item of a --spacing or --target-vertices list; a number out of
// range is a bad option (exit 3, BadSpacing, BadTargetVertices).
TEST_F(Robustness, NonNumericValuesAreUsageErrors) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  const std::string usage = " (run 'hquad --help' for usage)";
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --spacing abc", 1,
        err("--spacing: 'abc' is not a number" + usage));
  fails("remesh " + in("t.obj") + " " + out("o_{}.obj") + " --spacing 0.1,,0.2", 1,
        err("--spacing: '' is not a number" + usage));
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --target-vertices 5k", 1,
        err("--target-vertices: '5k' is not a number" + usage));
}

TEST_F(Robustness, BadAutoSeed) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  fails("constraints " + in("t.obj") + " -o " + out("c.json") + " --auto-seed abc", 3,
        err("--auto-seed: 'abc' is not a vertex index or x,y,z"));
  fails("constraints " + in("t.obj") + " -o " + out("c.json") + " --auto-seed 1,2", 3,
        err("--auto-seed: '1,2' is not a vertex index or x,y,z"));
  fails("field " + in("t.obj") + " --auto-seed 288", 3,
        err("--auto-seed: vertex 288 does not exist (the input has 288 vertices, numbered from 0)"));
}

// docs/ERRORS.md: a run with several values writes every output and report
// or none. The second spacing is larger than the model, so the run fails
// after the first value was remeshed: nothing of it may be left.
TEST_F(Robustness, MultiValueRunIsAllOrNothing) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  const std::string big = "spacing 100.000000 is larger than the model (bounding-box diagonal 7.764020)";
  fails("remesh " + in("t.obj") + " " + out("o_{}.obj") + " --spacing 0.5,100 --report " + out("r.json") + " -q", 3,
        err(big));
  fails("remesh " + in("t.obj") + " " + out("o_{}.obj") + " --spacing 0.5,100 --report " + out("r_{}.json") + " -q",
        3, err(big));
  // The same values without the bad one write both outputs and the report.
  const json j = succeeds("remesh " + in("t.obj") + " " + out("o_{}.obj") + " --spacing 0.5,0.7 --report " +
                          out("r.json") + " -q");
  EXPECT_EQ(j["runs"].size(), 2u);
  auto names = out_files();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"o_0.5.obj", "o_0.7.obj", "r.json"}));
  // Files already there survive a failed run with their bytes.
  const std::string before = slurp(out("o_0.5.obj")), report = slurp(out("r.json"));
  const CmdResult r = run("remesh " + in("t.obj") + " " + out("o_{}.obj") + " --spacing 0.5,100 --report " +
                       out("r.json") + " -q");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(error_line(r.err), err(big));
  EXPECT_EQ(slurp(out("o_0.5.obj")), before);
  EXPECT_EQ(slurp(out("r.json")), report);
  names = out_files();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"o_0.5.obj", "o_0.7.obj", "r.json"}));
}

TEST_F(Robustness, FailedRunKeepsAnExistingOutput) {
  write("t.obj", obj_of(shapes::torus(24, 12)));
  std::ofstream(out("o.obj")) << "old output";
  std::ofstream(out("r.json")) << "old report";
  const CmdResult r = run("remesh " + in("t.obj") + " " + out("o.obj") + " --spacing 100 --report " + out("r.json"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(error_line(r.err),
            err("spacing 100.000000 is larger than the model (bounding-box diagonal 7.764020)"));
  EXPECT_EQ(slurp(out("o.obj")), "old output");
  EXPECT_EQ(slurp(out("r.json")), "old report");
  EXPECT_EQ(out_files().size(), 2u);
}

// docs/ERRORS.md, exit 4: a field file whose u is noise has a critical point
// at nearly every vertex; no net of its lines cuts the surface into disks,
// whatever spacing the retries try. A real input that reaches the library's
// own failure (InternalError), mapped to "internal error" and exit 4.
TEST_F(Robustness, NoiseFieldIsAnInternalError) {
  write("t.obj", obj_of(shapes::torus(48, 16)));
  const CmdResult f = run("field " + in("t.obj") + " -o " + in("f.ply") + " -q");
  ASSERT_EQ(f.code, 0) << f.err;
  std::vector<double> u;
  PolyMesh m = read_mesh(in("f.ply"), &u, "u");
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  for (double& x : u) x = noise(rng);
  WriteOptions wo;
  wo.vertex_scalar = &u;
  write_mesh(in("noise.ply"), m, wo);
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --field " + in("noise.ply") + " --target-vertices 300 -q", 4,
        "hquad: internal error: no valid output mesh could be built (the flow-line net does not cut the surface "
        "into disks); try a smaller spacing");
  // A constant u has no gradient to trace: refused as a bad option.
  for (double& x : u) x = 0.5;
  write_mesh(in("const.ply"), m, wo);
  fails("remesh " + in("t.obj") + " " + out("o.obj") + " --field " + in("const.ply") + " -q", 3,
        err("the field is constant (u = 0.500000 at every vertex): it has no gradient lines to trace"));
}
