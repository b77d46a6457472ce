// Writers: bit-exact round trips through every format and encoding, the
// vertex scalar in PLY, precondition errors, and atomic file replacement.
#include "hquad/io/write_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "cli_runner.h"

namespace hquad {
namespace {

namespace fs = std::filesystem;

// Coordinates chosen to need all 17 significant digits, signed zero,
// subnormals and extremes, so any lossy formatting shows.
PolyMesh quad_cube() {
  PolyMesh m;
  const double a = 1.0 / 3.0, b = std::acos(-1.0), c = 0.1;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back((i & 1 ? b : -0.0) + c, (i & 2 ? a : 1e-300), (i & 4 ? -2.5e17 : 4.9e-324));
  m.add_face({0, 2, 3, 1});
  m.add_face({4, 5, 7, 6});
  m.add_face({0, 1, 5, 4});
  m.add_face({2, 6, 7, 3});
  m.add_face({0, 4, 6, 2});
  m.add_face({1, 3, 7, 5});
  return m;
}

PolyMesh triangles() {
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                 Vec3(0.2, 0.3, std::numeric_limits<double>::max()),
                 Vec3(-1e-9, 123456789.123456789, std::numeric_limits<double>::min())};
  m.add_face({0, 1, 2});
  m.add_face({0, 1, 3});
  m.add_face({1, 2, 3});
  m.add_face({2, 0, 4});
  return m;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void expect_identical(const PolyMesh& a, const PolyMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  for (std::size_t i = 0; i < a.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(same_bits(a.positions[i][k], b.positions[i][k]))
          << "vertex " << i << " axis " << k << ": " << a.positions[i][k] << " vs " << b.positions[i][k];
  EXPECT_EQ(a.face_start, b.face_start);
  EXPECT_EQ(a.face_vertices, b.face_vertices);
}

struct Variant {
  MeshFormat format;
  bool binary;
  const char* ext;
};
const Variant kVariants[] = {{MeshFormat::Obj, false, ".obj"},
                             {MeshFormat::Off, false, ".off"},
                             {MeshFormat::Ply, false, ".ply"},
                             {MeshFormat::Ply, true, ".ply"}};

TEST(WriteMesh, StringRoundTripIsBitExact) {
  for (const PolyMesh& m : {quad_cube(), triangles()})
    for (const Variant& v : kVariants) {
      SCOPED_TRACE(std::string(v.ext) + (v.binary ? " binary" : " text"));
      WriteOptions o;
      o.binary = v.binary;
      const std::string s = write_mesh_to_string(m, v.format, o);
      expect_identical(m, read_mesh_from_buffer(s, v.format, "round"));
    }
}

TEST(WriteMesh, PlyHeaders) {
  WriteOptions o;
  EXPECT_EQ(write_mesh_to_string(triangles(), MeshFormat::Ply, o)
                .rfind("ply\nformat binary_little_endian 1.0\n", 0),
            0u);
  o.binary = false;
  const std::string ascii = write_mesh_to_string(triangles(), MeshFormat::Ply, o);
  EXPECT_EQ(ascii.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(ascii.find("property list uchar uint vertex_indices\n"), std::string::npos);

  // A polygon with more than 255 corners needs a wider list length.
  PolyMesh big;
  std::vector<Index> ring;
  for (int i = 0; i < 300; ++i) {
    big.positions.emplace_back(std::cos(i * 0.02), std::sin(i * 0.02), 0);
    ring.push_back(static_cast<Index>(i));
  }
  big.add_face(ring);
  for (bool binary : {true, false}) {
    o.binary = binary;
    const std::string s = write_mesh_to_string(big, MeshFormat::Ply, o);
    EXPECT_NE(s.find("property list uint uint vertex_indices\n"), std::string::npos);
    expect_identical(big, read_mesh_from_buffer(s, MeshFormat::Ply, "big"));
  }
}

TEST(WriteMesh, PlyScalarRoundTrips) {
  const PolyMesh m = quad_cube();
  std::vector<double> u;
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    u.push_back(std::sqrt(2.0) * static_cast<double>(i) - 1e-20);
  for (bool binary : {true, false}) {
    WriteOptions o;
    o.vertex_scalar = &u;
    o.scalar_name = "field_u";
    o.binary = binary;
    const std::string s = write_mesh_to_string(m, MeshFormat::Ply, o);
    EXPECT_NE(s.find("property double field_u\n"), std::string::npos);
    std::vector<double> back;
    expect_identical(m, read_mesh_from_buffer(s, MeshFormat::Ply, "s", &back, "field_u"));
    ASSERT_EQ(back.size(), u.size());
    for (std::size_t i = 0; i < u.size(); ++i) EXPECT_TRUE(same_bits(u[i], back[i])) << i;
  }
  // OBJ and OFF have no place for a field: it is left out.
  WriteOptions o;
  o.vertex_scalar = &u;
  EXPECT_EQ(write_mesh_to_string(m, MeshFormat::Obj, o), write_mesh_to_string(m, MeshFormat::Obj));
  EXPECT_EQ(write_mesh_to_string(m, MeshFormat::Off, o), write_mesh_to_string(m, MeshFormat::Off));
}

TEST(WriteMesh, RejectsStlBadOptionsAndBrokenMeshes) {
  EXPECT_THROW(write_mesh_to_string(triangles(), MeshFormat::Stl), InputError);
  std::vector<double> u(3, 0.0);
  WriteOptions o;
  o.vertex_scalar = &u;
  EXPECT_THROW(write_mesh_to_string(triangles(), MeshFormat::Ply, o), InternalError);  // wrong size
  u.resize(triangles().num_vertices());
  for (const char* name : {"", "two words", "x"}) {
    o.scalar_name = name;
    EXPECT_THROW(write_mesh_to_string(triangles(), MeshFormat::Ply, o), OptionError) << name;
  }
  PolyMesh bad = triangles();
  bad.face_vertices[2] = 99;
  EXPECT_THROW(write_mesh_to_string(bad, MeshFormat::Obj), InternalError);
  bad = triangles();
  bad.positions[1].y() = std::nan("");
  EXPECT_THROW(write_mesh_to_string(bad, MeshFormat::Off), InternalError);
  bad = triangles();
  bad.face_start.push_back(bad.face_start.back() + 1);
  EXPECT_THROW(write_mesh_to_string(bad, MeshFormat::Ply), InternalError);
}

class WriteMeshFile : public ::testing::Test {
 protected:

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_.path())) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  test::ScratchDir dir_{"write_test"};
};

TEST_F(WriteMeshFile, FileRoundTripLeavesNoTemporary) {
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.ext);
    const std::string path = (dir_ / (std::string("mesh") + v.ext)).string();
    WriteOptions o;
    o.binary = v.binary;
    write_mesh(path, quad_cube(), o);
    expect_identical(quad_cube(), read_mesh(path));
    EXPECT_EQ(listing(), std::vector<std::string>{std::string("mesh") + v.ext});
    fs::remove(path);
  }
  // Overwriting replaces the old content completely.
  const std::string path = (dir_ / "m.obj").string();
  write_file_atomically(path, std::string(100000, 'x'));
  write_mesh(path, triangles());
  expect_identical(triangles(), read_mesh(path));
  EXPECT_EQ(listing(), std::vector<std::string>{"m.obj"});
}

TEST_F(WriteMeshFile, FailuresLeaveNothingBehind) {
  const std::string missing = (dir_ / "no_such_dir" / "out.obj").string();
  try {
    write_mesh(missing, triangles());
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_TRUE(listing().empty());

  // The target is a folder: the rename fails after the temporary was written.
  const fs::path folder = dir_ / "taken.ply";
  fs::create_directories(folder);
  EXPECT_THROW(write_mesh(folder.string(), triangles()), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.ply"});
  EXPECT_TRUE(fs::is_empty(folder));

  // Unsupported formats fail before touching the disk.
  EXPECT_THROW(write_mesh((dir_ / "out.stl").string(), triangles()), InputError);
  EXPECT_THROW(write_mesh((dir_ / "out.txt").string(), triangles()), InputError);
  EXPECT_THROW(write_file_atomically((dir_ / "").string(), "x"), IoError);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.ply"});
}

TEST_F(WriteMeshFile, AtomicWriteKeepsBinaryContent) {
  const std::string content("a\0b\r\n\xff", 6);
  const fs::path path = dir_ / "report.bin";
  write_file_atomically(path.string(), content);
  EXPECT_EQ(slurp(path), content);
  write_file_atomically(path.string(), "");
  EXPECT_EQ(slurp(path), "");
  EXPECT_EQ(listing(), std::vector<std::string>{"report.bin"});
}

}  // namespace
}  // namespace hquad
