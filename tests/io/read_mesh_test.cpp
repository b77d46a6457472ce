// Readers: each format on hand-written valid buffers (every tolerated
// variant), each malformed case throwing InputError with a one-line message
// that names the file and the line or byte, and a mutation sweep checking
// that damaged input only ever throws InputError.
#include "hquad/io/read_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hquad/errors.h"
#include "cli_runner.h"

namespace hquad {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<Index>> faces_of(const PolyMesh& m) {
  std::vector<std::vector<Index>> out;
  for (std::size_t f = 0; f < m.num_faces(); ++f) out.emplace_back(m.face(f), m.face(f) + m.face_size(f));
  return out;
}

// Expects InputError whose message is one line starting with the file name
// and containing `location` (e.g. "bad.obj:3: " or ": byte 150: ") and `words`.
void expect_input_error(std::string_view data, MeshFormat format, const std::string& location,
                        const std::string& words, std::vector<double>* scalar = nullptr) {
  const std::string name = std::string("bad.") + format_name(format);
  try {
    if (scalar)
      read_mesh_from_buffer(data, format, name, scalar, "u");
    else
      read_mesh_from_buffer(data, format, name);
    ADD_FAILURE() << "no InputError; expected one containing '" << location << "' and '" << words << "'";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(name, 0), 0u) << m;
    EXPECT_NE(m.find(location), std::string::npos) << "location '" << location << "' missing in: " << m;
    EXPECT_NE(m.find(words), std::string::npos) << "words '" << words << "' missing in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

#define EXPECT_INPUT_ERROR(...)      \
  do {                               \
    SCOPED_TRACE(#__VA_ARGS__);      \
    expect_input_error(__VA_ARGS__); \
  } while (0)

// Little helper to hand-write binary files in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  Bytes& text(const std::string& s) {
    data += s;
    return *this;
  }
  template <class T>
  Bytes& put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    const bool host_little = first == 1;
    if (big_ == host_little)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    data.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  std::string data;

 private:
  bool big_;
};

// ---------------------------------------------------------------- format_from_path

TEST(FormatFromPath, ExtensionsCaseInsensitive) {
  EXPECT_EQ(format_from_path("a.obj"), MeshFormat::Obj);
  EXPECT_EQ(format_from_path("dir.v2/A.OFF"), MeshFormat::Off);
  EXPECT_EQ(format_from_path("x/y.Ply"), MeshFormat::Ply);
  EXPECT_EQ(format_from_path("z.stl"), MeshFormat::Stl);
  for (const char* bad : {"mesh.txt", "mesh", "obj", "dir.obj/mesh", "mesh.obj.gz"}) {
    try {
      format_from_path(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------- OBJ

TEST(ReadObj, KeywordsCornerFormsAndRelativeIndices) {
  const std::string obj =
      "# a comment\n"
      "mtllib a.mtl\n"
      "o square\n"
      "v 0 0 0\n"
      "v 1 0 0 0.5 0.25 1\n"  // colour values are ignored
      "  v 1 1 0   \n"
      "v +0 1e0 -0.0 # trailing comment\n"
      "vt 0 0\nvn 0 0 1\nvp 0.5\n"
      "g group\nusemtl red\ns off\ncstype bspline\n"
      "f 1 2 3 4\n"
      "l 1 2\n"
      "f 1/1 2/1 3/1\n"
      "f 1//1 3//1 4//1\n"
      "f 1/1/1 2/1/1 4/1/1 # comment\n"
      "f -4 -3 -2\n"
      "fo 4 3 2\n";
  const PolyMesh m = read_mesh_from_buffer(obj, MeshFormat::Obj, "ok.obj");
  ASSERT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(m.positions[2], Vec3(1, 1, 0));
  EXPECT_EQ(m.positions[3], Vec3(0, 1, 0));
  EXPECT_TRUE(std::signbit(m.positions[3].z()));
  const std::vector<std::vector<Index>> expected = {{0, 1, 2, 3}, {0, 1, 2}, {0, 2, 3},
                                                    {0, 1, 3},    {0, 1, 2}, {3, 2, 1}};
  EXPECT_EQ(faces_of(m), expected);
  m.validate();
}

TEST(ReadObj, RelativeIndicesResolveAgainstVerticesSoFar) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -1 -2 -3\nf -1/-1 -2//-2 -3/-3/-3\n";
  const PolyMesh m = read_mesh_from_buffer(obj, MeshFormat::Obj, "rel.obj");
  const std::vector<std::vector<Index>> expected = {{0, 1, 2}, {3, 2, 1}, {3, 2, 1}};
  EXPECT_EQ(faces_of(m), expected);
}

TEST(ReadObj, CrlfAndLineContinuation) {
  const std::string obj =
      "v 0 0 0\r\nv 1 0 0\r\nv 0 1 \\\r\n  0\r\nv 1 1 0\r\n"
      "f 1 2 \\\n 3 \\\r\n 4\r\n# a \\\r\nf 1 2 3\r\n";
  const PolyMesh m = read_mesh_from_buffer(obj, MeshFormat::Obj, "crlf.obj");
  ASSERT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.positions[2], Vec3(0, 1, 0));
  const std::vector<std::vector<Index>> expected = {{0, 1, 2, 3}, {0, 1, 2}};
  EXPECT_EQ(faces_of(m), expected);
}

TEST(ReadObj, ForwardReferencesAreCheckedAtTheEnd) {
  const PolyMesh m =
      read_mesh_from_buffer("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::Obj, "fwd.obj");
  EXPECT_EQ(m.num_faces(), 1u);
  EXPECT_INPUT_ERROR("f 1 2 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::Obj,
                     "bad.obj:1: ", "refers to vertex 4 but the file defines only 3 vertices");
}

TEST(ReadObj, MalformedInputNamesFileAndLine) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const MeshFormat obj = MeshFormat::Obj;
  EXPECT_INPUT_ERROR("", obj, "bad.obj:1: ", "empty");
  EXPECT_INPUT_ERROR("# nothing\n\n", obj, "bad.obj:2: ", "no vertices");
  EXPECT_INPUT_ERROR(tri, obj, "bad.obj:3: ", "no faces");
  EXPECT_INPUT_ERROR(tri + "l 1 2\n", obj, "bad.obj:4: ", "no faces");
  EXPECT_INPUT_ERROR(tri + "f 0 1 2\n", obj, "bad.obj:4: ", "index 0");
  EXPECT_INPUT_ERROR(tri + "f -4 -1 -2\n", obj, "bad.obj:4: ", "before the first vertex");
  EXPECT_INPUT_ERROR(tri + "f 1 2 7\n", obj, "bad.obj:4: ", "refers to vertex 7 but the file defines only 3");
  EXPECT_INPUT_ERROR(tri + "f 1 2 4294967297\n", obj, "bad.obj:4: ", "vertex 4294967297");
  EXPECT_INPUT_ERROR(tri + "f 1 2 99999999999999999999999\n", obj, "bad.obj:4: ", "too large");
  EXPECT_INPUT_ERROR(tri + "f 1 2\n", obj, "bad.obj:4: ", "at least 3");
  EXPECT_INPUT_ERROR(tri + "f\n", obj, "bad.obj:4: ", "at least 3");
  EXPECT_INPUT_ERROR(tri + "f 1 2 three\n", obj, "bad.obj:4: ", "'three'");
  EXPECT_INPUT_ERROR(tri + "f 1 2 3x\n", obj, "bad.obj:4: ", "bad face corner '3x'");
  EXPECT_INPUT_ERROR(tri + "f 1 2 3/a\n", obj, "bad.obj:4: ", "bad face corner");
  EXPECT_INPUT_ERROR("v 0 abc 0\n", obj,
                     "bad.obj:1: ", "expected a number for the y coordinate, found 'abc'");
  EXPECT_INPUT_ERROR("v 0 0\n", obj, "bad.obj:1: ", "three numbers");
  EXPECT_INPUT_ERROR("v 0 0 0\nv 0 nan 0\n", obj, "bad.obj:2: ", "vertex 2 has a NaN or infinite y");
  EXPECT_INPUT_ERROR("v inf 0 0\n", obj, "bad.obj:1: ", "vertex 1 has a NaN or infinite x");
  EXPECT_INPUT_ERROR("v 0 0 -1e999\n", obj, "bad.obj:1: ", "NaN or infinite z");
  EXPECT_INPUT_ERROR(tri + std::string("\x01\x02\xff\x00 junk\n", 10), obj, "bad.obj:4: ", "unexpected");
  EXPECT_INPUT_ERROR(tri + std::string("vt 0 \x00\x07\n", 9), obj, "bad.obj:4: ", "binary data");
  EXPECT_INPUT_ERROR("OFF\n3 1 0\n", obj, "bad.obj:2: ", "unexpected '3'");
}

// ---------------------------------------------------------------- OFF

TEST(ReadOff, HeaderVariantsCommentsAndColours) {
  const std::string off =
      "OFF # header comment\n"
      "# a comment line\n\n"
      "4 2 0\n"
      "0 0 0\n1 0 0\n\n1 1 0 # comment\n0 1 0\n"
      "4 0 1 2 3\n"
      "3 0 2 3\n"
      "2 0 1\n";  // edges after the faces are ignored
  const PolyMesh m = read_mesh_from_buffer(off, MeshFormat::Off, "ok.off");
  ASSERT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.positions[2], Vec3(1, 1, 0));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2, 3}, {0, 2, 3}}));

  const std::string coff =
      "COFF 3 1 3\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n0 1 0 0 0 255 255\r\n3 0 1 2 0.5 0.5 0.5 "
      "1\r\n";
  const PolyMesh c = read_mesh_from_buffer(coff, MeshFormat::Off, "c.off");
  EXPECT_EQ(c.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(faces_of(c), (std::vector<std::vector<Index>>{{0, 1, 2}}));

  const std::string noff = "NOFF\n3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 2 1 0\n";
  EXPECT_EQ(faces_of(read_mesh_from_buffer(noff, MeshFormat::Off, "n.off")),
            (std::vector<std::vector<Index>>{{2, 1, 0}}));
  const std::string headerless = "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(read_mesh_from_buffer(headerless, MeshFormat::Off, "h.off").num_faces(), 1u);
}

TEST(ReadOff, MalformedInputNamesFileAndLine) {
  const MeshFormat off = MeshFormat::Off;
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_INPUT_ERROR("", off, "bad.off:1: ", "empty");
  EXPECT_INPUT_ERROR("# only a comment\n", off, "bad.off:1: ", "empty");
  EXPECT_INPUT_ERROR("OFF\n", off, "bad.off:1: ", "counts");
  EXPECT_INPUT_ERROR("PLY\n3 1 0\n", off, "bad.off:1: ", "not an OFF file");
  EXPECT_INPUT_ERROR("4OFF\n3 1 0\n", off, "bad.off:1: ", "not supported");
  EXPECT_INPUT_ERROR("OFF BINARY\n", off, "bad.off:1: ", "binary OFF");
  EXPECT_INPUT_ERROR("OFF\nthree 1 0\n", off, "bad.off:2: ", "vertex count");
  EXPECT_INPUT_ERROR("OFF\n3 -1 0\n", off, "bad.off:2: ", "face count");
  EXPECT_INPUT_ERROR("OFF\n0 1 0\n3 0 1 2\n", off, "bad.off:2: ", "no vertices");
  EXPECT_INPUT_ERROR("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", off, "bad.off:2: ", "no faces");
  // Absurd counts fail before anything is allocated.
  EXPECT_INPUT_ERROR("OFF\n1000000000000 1 0\n0 0 0\n", off, "bad.off:2: ", "larger than hquad supports");
  EXPECT_INPUT_ERROR("OFF\n4000000000 4000000000 0\n0 0 0\n", off,
                     "bad.off:2: ", "the file is truncated or the counts are wrong");
  // Truncated: counts fit the size but the lines are missing.
  EXPECT_INPUT_ERROR("OFF\n3 1 0\n0.0000000000 0.0000000000 0.0000000000\n1.0000000000 0.0000000 0.00000\n",
                     off, "bad.off:4: ", "after 2 of the 3 vertices");
  EXPECT_INPUT_ERROR("OFF\n3 2 0\n0.0000000000 0.0000000000 0\n1 0 0\n0 1 0\n3 0 1 2\n", off,
                     "bad.off:6: ", "after 1 of the 2 faces");
  EXPECT_INPUT_ERROR(head + "3 0 1 9\n", off,
                     "bad.off:6: ", "refers to vertex 9 but the file has 3 vertices");
  EXPECT_INPUT_ERROR(head + "3 0 1 -1\n", off, "bad.off:6: ", "refers to vertex -1");
  EXPECT_INPUT_ERROR(head + "3 0 1 99999999999999999999999\n", off, "bad.off:6: ", "refers to vertex");
  EXPECT_INPUT_ERROR(head + "2 0 1\n", off, "bad.off:6: ", "at least 3");
  EXPECT_INPUT_ERROR(head + "4 0 1 2\n", off, "bad.off:6: ", "lists only 3");
  EXPECT_INPUT_ERROR(head + "3 0 1 x\n", off, "bad.off:6: ", "expected a vertex index, found 'x'");
  EXPECT_INPUT_ERROR("OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n", off,
                     "bad.off:4: ", "vertex 1 has a NaN or infinite y");
  EXPECT_INPUT_ERROR("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", off,
                     "bad.off:4: ", "expected a number for the y coordinate");
  EXPECT_INPUT_ERROR(std::string("OFF\n3 1 0\n\x00\x01\x02\x03\x04\x05\x06\n0 0 0\n1 0 0\n3 0 1 2\n", 36),
                     off, "bad.off:3: ", "expected a number");
}

// ---------------------------------------------------------------- PLY

TEST(ReadPly, AsciiSkipsOtherPropertiesAndElements) {
  const std::string ply =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment made by hand\r\n"
      "obj_info nothing\r\n"
      "element vertex 4\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\n"
      "property uchar red\r\n"
      "property list uchar int extra\r\n"
      "element material 2\r\n"
      "property list int float values\r\nproperty int id\r\n"
      "element face 2\r\n"
      "property uchar flags\r\n"
      "property list uchar int vertex_indices\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "end_header\r\n"
      "0 0 0 255 2 1 1\r\n1 0 0 255 0\r\n1 1 0.5 255 1 7\r\n0 1 0 255 0\r\n"
      "3 1.5 2.5 3.5 7\r\n0 9\r\n"
      "1 4 0 1 2 3\r\n0 3 0 2 3\r\n"
      "0 1\r\n";
  const PolyMesh m = read_mesh_from_buffer(ply, MeshFormat::Ply, "ok.ply");
  ASSERT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.positions[2], Vec3(1, 1, 0.5));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2, 3}, {0, 2, 3}}));
}

TEST(ReadPly, BinaryLittleEndianMixedTypes) {
  Bytes b(false);
  b.text(
      "ply\nformat binary_little_endian 1.0\n"
      "element vertex 3\n"
      "property float64 x\nproperty float32 y\nproperty int16 z\nproperty uint8 flag\n"
      "element face 1\n"
      "property int32 tag\nproperty list uint16 uint32 vertex_index\n"
      "element edge 2\nproperty list uchar int v\n"
      "end_header\n");
  b.put<double>(0.1).put<float>(0.1f).put<std::int16_t>(-7).put<std::uint8_t>(1);
  b.put<double>(1).put<float>(0).put<std::int16_t>(0).put<std::uint8_t>(2);
  b.put<double>(0).put<float>(1).put<std::int16_t>(32767).put<std::uint8_t>(3);
  b.put<std::int32_t>(-1)
      .put<std::uint16_t>(3)
      .put<std::uint32_t>(2)
      .put<std::uint32_t>(1)
      .put<std::uint32_t>(0);
  b.put<std::uint8_t>(2).put<std::int32_t>(0).put<std::int32_t>(1);
  b.put<std::uint8_t>(0);
  const PolyMesh m = read_mesh_from_buffer(b.data, MeshFormat::Ply, "le.ply");
  ASSERT_EQ(m.num_vertices(), 3u);
  EXPECT_EQ(m.positions[0], Vec3(0.1, static_cast<double>(0.1f), -7));  // floats convert exactly
  EXPECT_EQ(m.positions[2], Vec3(0, 1, 32767));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{2, 1, 0}}));
}

Bytes big_endian_ply() {
  Bytes b(true);
  b.text(
      "ply\nformat binary_big_endian 1.0\ncomment written by hand\n"
      "element vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nproperty double u\n"
      "element face 2\n"
      "property list uchar int vertex_indices\n"
      "end_header\n");
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.25f}};
  for (int i = 0; i < 4; ++i) b.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put(0.5 * i + 0.1);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(2).put<std::int32_t>(3);
  return b;
}

TEST(ReadPly, BinaryBigEndianWithScalar) {
  const std::string data = big_endian_ply().data;
  const PolyMesh m = read_mesh_from_buffer(data, MeshFormat::Ply, "be.ply");
  ASSERT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.positions[3], Vec3(0, 1, 0.25));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2}, {0, 2, 3}}));

  std::vector<double> u;
  const PolyMesh m2 = read_mesh_from_buffer(data, MeshFormat::Ply, "be.ply", &u, "u");
  EXPECT_EQ(m2.num_faces(), 2u);
  ASSERT_EQ(u.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(u[i], 0.5 * i + 0.1);
  std::vector<double> v;
  try {
    read_mesh_from_buffer(data, MeshFormat::Ply, "be.ply", &v, "temperature");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("be.ply:4: the vertex element has no property 'temperature'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_mesh_from_buffer("v 0 0 0\n", MeshFormat::Obj, "a.obj", &v, "u"), InputError);
}

TEST(ReadPly, MalformedHeaderNamesFileAndLine) {
  const MeshFormat ply = MeshFormat::Ply;
  const std::string v3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string f1 = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string ascii = "ply\nformat ascii 1.0\n";
  EXPECT_INPUT_ERROR("", ply, "bad.ply:1: ", "empty");
  EXPECT_INPUT_ERROR("plx\nformat ascii 1.0\n", ply, "bad.ply:1: ", "not a PLY file");
  EXPECT_INPUT_ERROR("ply\nformat binary_middle_endian 1.0\n" + v3 + f1 + "end_header\n", ply,
                     "bad.ply:2: ", "unknown PLY format 'binary_middle_endian'");
  EXPECT_INPUT_ERROR("ply\n" + v3 + f1 + "end_header\n" + body, ply, "bad.ply:", "no 'format' line");
  EXPECT_INPUT_ERROR(ascii + v3 + f1, ply, "bad.ply:8: ", "no 'end_header'");
  EXPECT_INPUT_ERROR(ascii + "property float x\n", ply, "bad.ply:3: ", "before any 'element'");
  EXPECT_INPUT_ERROR(ascii + "element vertex 3\nproperty float16 x\n", ply,
                     "bad.ply:4: ", "unknown PLY type 'float16'");
  EXPECT_INPUT_ERROR(ascii + "element vertex many\n", ply, "bad.ply:3: ", "'many'");
  EXPECT_INPUT_ERROR(ascii + "elephant 3\n", ply, "bad.ply:3: ", "unexpected 'elephant'");
  EXPECT_INPUT_ERROR(ascii + std::string("\x01\x02\x00\xff\n", 5), ply, "bad.ply:3: ", "unexpected");
  EXPECT_INPUT_ERROR(
      ascii + "element vertex 3\nproperty float x\nproperty float z\n" + f1 + "end_header\n" + body, ply,
      "bad.ply:3: ", "no 'y' property");
  EXPECT_INPUT_ERROR(ascii + v3 + "end_header\n" + body, ply, "bad.ply:7: ", "no faces");
  EXPECT_INPUT_ERROR(
      ascii + v3 +
          "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
      ply, "bad.ply:7: ", "no faces");
  EXPECT_INPUT_ERROR(ascii + "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n" + f1 +
                         "end_header\n3 0 1 2\n",
                     ply, "bad.ply:3: ", "no vertices");
  EXPECT_INPUT_ERROR(ascii + v3 + "element face 1\nproperty list uchar int corners\nend_header\n" + body, ply,
                     "bad.ply:7: ", "no 'vertex_indices'");
  // Absurd counts fail before anything is allocated.
  EXPECT_INPUT_ERROR(
      ascii + "element vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\n" + f1 +
          "end_header\n" + body,
      ply, "bad.ply:3: ", "more elements than hquad supports");
  EXPECT_INPUT_ERROR(
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\n"
      "property float z\n" +
          f1 + "end_header\n" + std::string(40, '\0'),
      ply, "bad.ply: byte 217: ", "(header line 3) declares 100000000 entries");
  EXPECT_INPUT_ERROR(
      ascii + v3 + f1 + "element junk 18446744073709551615\nproperty list int int stuff\nend_header\n" + body,
      ply, "bad.ply:9: ", "the file is truncated or the count is wrong");
}

TEST(ReadPly, MalformedAsciiBodyNamesLine) {
  const MeshFormat ply = MeshFormat::Ply;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", ply,
                     "bad.ply:11: ", "expected a number for vertex 1 of 3 (property 'y'), found 'zero'");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n", ply,
                     "bad.ply:12: ", "vertex 2 has a NaN or infinite z");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ply,
                     "bad.ply:13: ", "face 0 refers to vertex 3 but the file has 3 vertices");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1.5\n", ply, "bad.ply:13: ", "refers to vertex 1.5");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ply, "bad.ply:13: ", "at least 3");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", ply, "bad.ply:13: ", "invalid list length");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", ply, "bad.ply:13: ", "truncated");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n", ply, "bad.ply:7: ", "truncated");
  EXPECT_INPUT_ERROR(head + "0 0 0\n1 0 0\n0 1 0\n3    \n", ply,
                     "bad.ply:13: ", "file ends inside face 0 of 1");
}

TEST(ReadPly, MalformedBinaryBodyNamesByte) {
  const MeshFormat ply = MeshFormat::Ply;
  const std::string good = big_endian_ply().data;
  const std::size_t header = good.find("end_header\n") + 11;
  const std::size_t stride = 20;  // 3 floats + 1 double per vertex
  // Truncated anywhere in the body.
  EXPECT_INPUT_ERROR(good.substr(0, good.size() - 1), ply,
                     "bad.ply: byte " + std::to_string(good.size() - 1) + ": ",
                     "file ends inside face 1 of 2");
  EXPECT_INPUT_ERROR(good.substr(0, header + 2 * stride + 3), ply, ": byte ", "truncated");
  // NaN y of vertex 2.
  std::string nan = good;
  const float qnan = std::nanf("");
  Bytes nb(true);
  nb.put(qnan);
  nan.replace(header + 2 * stride + 4, 4, nb.data);
  EXPECT_INPUT_ERROR(nan, ply, "bad.ply: byte " + std::to_string(header + 2 * stride + 4) + ": ",
                     "vertex 2 has a NaN or infinite y");
  // Index 7 in face 1 (last index of the file).
  std::string range = good;
  Bytes ib(true);
  ib.put<std::int32_t>(7);
  range.replace(good.size() - 4, 4, ib.data);
  EXPECT_INPUT_ERROR(range, ply, "bad.ply: byte " + std::to_string(good.size() - 4) + ": ",
                     "face 1 refers to vertex 7 but the file has 4 vertices");
  // A face with two corners.
  std::string two = good;
  two[header + 4 * stride] = 2;
  EXPECT_INPUT_ERROR(two, ply, "bad.ply: byte " + std::to_string(header + 4 * stride) + ": ", "at least 3");
}

// ---------------------------------------------------------------- STL

const char* kAsciiStl =
    "solid test\n"
    "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
    "    endloop\n  endfacet\n"
    "  FACET NORMAL 0 0 1\n    OUTER LOOP\n      VERTEX 1 0 0\n      VERTEX 1 1 0\n      VERTEX 0 1 0.5e0\n"
    "    ENDLOOP\n  ENDFACET\n"
    "endsolid test\n";

TEST(ReadStl, AsciiIsATriangleSoup) {
  const PolyMesh m = read_mesh_from_buffer(kAsciiStl, MeshFormat::Stl, "a.stl");
  ASSERT_EQ(m.num_vertices(), 6u);
  EXPECT_EQ(m.positions[5], Vec3(0, 1, 0.5));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2}, {3, 4, 5}}));
  // Missing endsolid and CRLF are tolerated.
  std::string crlf;
  for (const char* c = kAsciiStl; *c; ++c) {
    if (*c == '\n') crlf += '\r';
    crlf += *c;
  }
  crlf.resize(crlf.find("endsolid"));
  EXPECT_EQ(read_mesh_from_buffer(crlf, MeshFormat::Stl, "a.stl").num_faces(), 2u);
}

std::string binary_stl(const std::string& header80, const std::vector<std::array<float, 9>>& tris) {
  Bytes b(false);
  std::string h = header80;
  h.resize(80, ' ');
  b.text(h).put<std::uint32_t>(static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    b.put(0.f).put(0.f).put(1.f);
    for (float v : t) b.put(v);
    b.put<std::uint16_t>(0);
  }
  return b.data;
}

TEST(ReadStl, BinaryStartingWithSolid) {
  const std::string data = binary_stl("solid this is really binary",
                                      {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0.1f, 0, 0, 1, 1, 0, 0, 1, 0}});
  ASSERT_EQ(data.size(), 84u + 100u);
  const PolyMesh m = read_mesh_from_buffer(data, MeshFormat::Stl, "b.stl");
  ASSERT_EQ(m.num_vertices(), 6u);
  EXPECT_EQ(m.positions[3].x(), static_cast<double>(0.1f));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2}, {3, 4, 5}}));
}

TEST(ReadStl, MalformedInputNamesLineOrByte) {
  const MeshFormat stl = MeshFormat::Stl;
  EXPECT_INPUT_ERROR("", stl, "bad.stl: byte 0: ", "empty");
  EXPECT_INPUT_ERROR("hello", stl, "bad.stl: byte 5: ", "too short");
  const std::string tri = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  EXPECT_INPUT_ERROR(tri, stl, "bad.stl:5: ", "truncated");
  EXPECT_INPUT_ERROR(tri + "verteks 0 1 0\n", stl,
                     "bad.stl:6: ", "expected 'vertex' or 'endloop', found 'verteks'");
  EXPECT_INPUT_ERROR(tri + "vertex 0 one 0\n", stl, "bad.stl:6: ", "expected a number");
  EXPECT_INPUT_ERROR(tri + "vertex 0 nan 0\nendloop\nendfacet\n", stl, "bad.stl:6: ", "facet 0 has a NaN");
  EXPECT_INPUT_ERROR(tri + "endloop\nendfacet\n", stl, "bad.stl:6: ", "at least 3");
  EXPECT_INPUT_ERROR("solid x\nendsolid x\n", stl, "bad.stl:", "no faces");
  EXPECT_INPUT_ERROR("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n\x01\x02", stl,
                     "bad.stl:5: ", "expected 'vertex'");

  const std::string good = binary_stl("binary", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}});
  EXPECT_INPUT_ERROR(good.substr(0, good.size() - 10), stl, "bad.stl: byte 80: ", "declares 2 triangles");
  const std::string solid =
      binary_stl("solid but binary", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}});
  EXPECT_INPUT_ERROR(solid.substr(0, solid.size() - 10), stl, "bad.stl: byte 80: ", "binary");
  EXPECT_INPUT_ERROR(binary_stl("binary", {}), stl, "bad.stl: byte 80: ", "no faces");
  const std::string nan =
      binary_stl("binary", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, std::nanf(""), 0, 1, 1, 0, 0, 1, 0}});
  EXPECT_INPUT_ERROR(nan, stl, "bad.stl: byte 150: ", "facet 1 has a NaN");
}

// ---------------------------------------------------------------- robustness

// Every prefix and many single-byte corruptions of valid files must either
// parse or throw InputError with a one-line message naming the file; never
// anything else (and, under ASan/UBSan, never an invalid access).
void sweep(const std::string& good, MeshFormat format) {
  const std::string name = "sweep";
  auto check = [&](const std::string& data) {
    try {
      const PolyMesh m = read_mesh_from_buffer(data, format, name);
      m.validate();
    } catch (const InputError& e) {
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind(name, 0), 0u) << msg;
      ASSERT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  for (std::size_t n = 0; n <= good.size(); ++n) check(good.substr(0, n));
  const char replacements[] = {'\0', '\xff', '-', '9', ' ', '\n', '/', 'e', '\x7f'};
  for (std::size_t i = 0; i < good.size(); ++i)
    for (char r : replacements) {
      std::string bad = good;
      bad[i] = r;
      check(bad);
    }
}

TEST(ReadRobustness, PrefixesAndCorruptionsOnlyThrowInputError) {
  sweep("v 0 0 0\nv 1 0 0\nv 0 1 0 \\\n\nv 1 1 1\nf 1/1 2//3 -2\nf 1 2 3 4\n", MeshFormat::Obj);
  sweep("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0 # c\n1 1 1\n3 0 1 2\n4 0 1 2 3\n", MeshFormat::Off);
  sweep(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      MeshFormat::Ply);
  sweep(big_endian_ply().data, MeshFormat::Ply);
  sweep(kAsciiStl, MeshFormat::Stl);
  sweep(binary_stl("solid b", {{0, 0, 0, 1, 0, 0, 0, 1, 0}}), MeshFormat::Stl);
}

// ---------------------------------------------------------------- files

class ReadMeshFile : public ::testing::Test {
 protected:
  test::ScratchDir dir_{"read_test"};
};

TEST_F(ReadMeshFile, ReadsByExtensionAndReportsIoErrors) {
  const std::string path = (dir_ / "tri.OBJ").string();
  std::ofstream(path, std::ios::binary) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(read_mesh(path).num_faces(), 1u);

  const std::string missing = (dir_ / "missing.obj").string();
  try {
    read_mesh(missing);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string folder = (dir_ / "folder.ply").string();
  fs::create_directories(folder);
  EXPECT_THROW(read_mesh(folder), IoError);
  EXPECT_THROW(read_mesh((dir_ / "tri.txt").string()), InputError);

  const std::string bad = (dir_ / "bad.off").string();
  std::ofstream(bad, std::ios::binary) << "OFF\n3 1 0\n0 0 0\n";
  try {
    read_mesh(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":2: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace hquad

// Found by fuzzing: a whole-numbered but huge face index or corner count must
// be reported, not cast to an integer (undefined behaviour).
TEST(ReadPly, HugeWholeNumbersAreReportedSafely) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar double vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n";
  for (const std::string& face : {std::string("3 0 1 3.3e54\n"), std::string("3 0 1 -1e300\n")}) {
    try {
      hquad::read_mesh_from_buffer(head + face, hquad::MeshFormat::Ply, "huge.ply");
      FAIL() << face;
    } catch (const hquad::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("huge.ply"), std::string::npos) << e.what();
    }
  }
}
