// glTF 2.0: write -> read round trips (triangles and polygons, .gltf and
// .glb), hand-built files (node transforms down a hierarchy, two meshes,
// skipped line primitives, strips and fans, every index type), malformed files
// each with its whole error line, external buffers only inside the file's
// folder, and the CLI: `hquad remesh sample.obj out.glb` then `hquad info`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hquad/errors.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/write_mesh.h"
#include "cli_runner.h"

namespace hquad {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<Index>> faces_of(const PolyMesh& m) {
  std::vector<std::vector<Index>> out;
  for (std::size_t f = 0; f < m.num_faces(); ++f) out.emplace_back(m.face(f), m.face(f) + m.face_size(f));
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]),
               c = static_cast<unsigned char>(bytes[i + 2]);
    out += t[a >> 2];
    out += t[((a & 3) << 4) | (b >> 4)];
    out += t[((b & 15) << 2) | (c >> 6)];
    out += t[c & 63];
  }
  if (i + 1 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]);
    out += t[a >> 2];
    out += t[(a & 3) << 4];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    out += t[a >> 2];
    out += t[((a & 3) << 4) | (b >> 4)];
    out += t[(b & 15) << 2];
    out += '=';
  }
  return out;
}

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the test machines are little-endian, as glTF
  out.append(b, sizeof(T));
}

std::string floats(std::initializer_list<float> v) {
  std::string s;
  for (const float x : v) put(s, x);
  return s;
}

std::string u32(std::uint32_t v) {
  std::string s;
  put(s, v);
  return s;
}

// A GLB around `json` and an optional BIN chunk (both padded to 4 bytes).
std::string glb(std::string json, std::string bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string out = "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
  out += u32(static_cast<std::uint32_t>(json.size())) + "JSON" + json;
  if (!bin.empty()) out += u32(static_cast<std::uint32_t>(bin.size())) + std::string("BIN\0", 4) + bin;
  return out;
}

std::string data_uri(const std::string& bytes) { return "data:application/octet-stream;base64," + base64(bytes); }

PolyMesh read_gltf_text(const std::string& json) { return read_mesh_from_buffer(json, MeshFormat::Gltf, "t.gltf"); }

// The whole message of the InputError reading `data` as t.gltf throws.
std::string error_of(const std::string& data) {
  try {
    read_mesh_from_buffer(data, MeshFormat::Gltf, "t.gltf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// A cube of 6 quads (float-exact coordinates) plus, on a separate sheet, an
// L-shaped (non-convex) hexagon, which a fan from its first corner would fold.
PolyMesh polygon_mesh() {
  PolyMesh m;
  for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.add_face({0, 2, 3, 1});
  m.add_face({4, 5, 7, 6});
  m.add_face({0, 1, 5, 4});
  m.add_face({2, 6, 7, 3});
  m.add_face({0, 4, 6, 2});
  m.add_face({1, 3, 7, 5});
  // L: (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) at z = 5; a fan from corner 2
  // (the reflex corner's neighbour) would cross outside. Start at (2,1).
  const Index b = 8;
  for (const auto& p : {Vec3(0, 0, 5), Vec3(2, 0, 5), Vec3(2, 1, 5), Vec3(1, 1, 5), Vec3(1, 2, 5), Vec3(0, 2, 5)})
    m.positions.push_back(p);
  m.add_face({b + 2, b + 3, b + 4, b + 5, b + 0, b + 1});
  m.add_face({b + 0, b + 1, b + 2});  // and a triangle, stored as one
  return m;
}

TEST(Gltf, PolygonRoundTripBothEncodings) {
  const PolyMesh m = polygon_mesh();
  for (const MeshFormat format : {MeshFormat::Gltf, MeshFormat::Glb}) {
    SCOPED_TRACE(format_name(format));
    const std::string bytes = write_mesh_to_string(m, format);
    EXPECT_EQ(bytes, write_mesh_to_string(m, format));  // deterministic
    EXPECT_EQ(bytes.compare(0, 4, "glTF") == 0, format == MeshFormat::Glb);
    EXPECT_NE(bytes.find("hquad_face_sizes"), std::string::npos);
    const PolyMesh r = read_mesh_from_buffer(bytes, format, "r");
    ASSERT_EQ(r.num_vertices(), m.num_vertices());
    for (std::size_t i = 0; i < m.num_vertices(); ++i) EXPECT_EQ(r.positions[i], m.positions[i]) << i;
    EXPECT_EQ(faces_of(r), faces_of(m));
  }
}

TEST(Gltf, TriangleRoundTripHasNoFaceSizes) {
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.add_face({0, 2, 1});
  m.add_face({0, 1, 3});
  m.add_face({1, 2, 3});
  m.add_face({2, 0, 3});
  for (const MeshFormat format : {MeshFormat::Gltf, MeshFormat::Glb}) {
    const std::string bytes = write_mesh_to_string(m, format);
    EXPECT_EQ(bytes.find("hquad_face_sizes"), std::string::npos);
    const PolyMesh r = read_mesh_from_buffer(bytes, format, "r");
    EXPECT_EQ(r.positions, m.positions);
    EXPECT_EQ(faces_of(r), faces_of(m));
  }
}

TEST(Gltf, NonConvexPolygonIsNotFanned) {
  // A fan from the hexagon's first corner (2,1) gives the triangle
  // (2,1) (0,2) (0,0), which covers the L's missing square; ear clipping
  // never leaves the polygon. Read the triangles alone by dropping the key.
  std::string text = write_mesh_to_string(polygon_mesh(), MeshFormat::Gltf);
  const std::size_t key = text.find("hquad_face_sizes");
  ASSERT_NE(key, std::string::npos);
  text.replace(key, 16, "ignored_by_hquad");
  const PolyMesh r = read_gltf_text(text);
  ASSERT_EQ(r.num_faces(), 6u * 2 + 4 + 1);
  double area = 0;
  for (std::size_t f = 12; f < 16; ++f) {
    const Vec3 a = r.positions[r.face(f)[0]], b = r.positions[r.face(f)[1]], c = r.positions[r.face(f)[2]];
    const double z = (b - a).cross(c - a).z() / 2;
    EXPECT_GE(z, 0.0) << "triangle " << f << " is folded over (wound against the polygon)";
    area += std::fabs(z);
  }
  EXPECT_DOUBLE_EQ(area, 3.0);  // the L's area: the triangles tile it without overlap
}

TEST(Gltf, FileRoundTripIsAtomicAndReadable) {
  const fs::path dir = fs::temp_directory_path() / ("hquad_gltf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* n : {"m.gltf", "m.GLB"}) {
    const std::string p = (dir / n).string();
    write_mesh(p, polygon_mesh());
    EXPECT_EQ(faces_of(read_mesh(p)), faces_of(polygon_mesh()));
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);  // no temporaries left
  fs::remove_all(dir);
}

// Two meshes of one triangle each; node 0 (matrix: scale 2, then move by
// (10,0,0)) holds mesh 0 and has child node 1 (TRS: a quarter turn about z,
// then move by (0,5,0)) holding mesh 1, whose first primitive is a line (skipped).
// Node 2 holds mesh 0 but no scene lists it.
std::string transforms_gltf() {
  const std::string bin = floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"mesh":0,"children":[1],"matrix":[2,0,0,0, 0,2,0,0, 0,0,2,0, 10,0,0,1]},
          {"mesh":1,"translation":[0,5,0],"rotation":[0,0,0.7071067811865476,0.7071067811865476]},
          {"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]},
           {"primitives":[{"attributes":{"POSITION":0},"mode":1},{"attributes":{"POSITION":0}}]}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],
 "bufferViews":[{"buffer":0,"byteLength":36}],
 "buffers":[{"byteLength":36,"uri":")" +
         data_uri(bin) + R"("}]})";
}

void expect_near(const Vec3& a, const Vec3& b) { EXPECT_LT((a - b).norm(), 1e-12) << a.transpose() << " vs " << b.transpose(); }

TEST(Gltf, NodeTransformsComposeDownTheHierarchy) {
  const PolyMesh m = read_gltf_text(transforms_gltf());
  ASSERT_EQ(m.num_vertices(), 6u);
  ASSERT_EQ(m.num_faces(), 2u);
  // Node 0: 2 p + (10,0,0).
  expect_near(m.positions[0], Vec3(10, 0, 0));
  expect_near(m.positions[1], Vec3(12, 0, 0));
  expect_near(m.positions[2], Vec3(10, 2, 0));
  // Node 1 inside node 0: 2 (R p + (0,5,0)) + (10,0,0), R turning x to y.
  expect_near(m.positions[3], Vec3(10, 10, 0));
  expect_near(m.positions[4], Vec3(10, 12, 0));
  expect_near(m.positions[5], Vec3(8, 10, 0));
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{{0, 1, 2}, {3, 4, 5}}));
}

TEST(Gltf, AllScenesWithoutDefaultAndMirrorFlipsWinding) {
  std::string json = transforms_gltf();
  json.replace(json.find(R"("scene":0,)"), 10, "");
  json.replace(json.find(R"({"nodes":[0]})"), 13, R"({"nodes":[0]},{"nodes":[2]})");
  json.replace(json.find(R"({"mesh":0})"), 10, R"({"mesh":0,"scale":[-1,1,1]})");
  const PolyMesh m = read_gltf_text(json);
  ASSERT_EQ(m.num_faces(), 3u);
  expect_near(m.positions[7], Vec3(-1, 0, 0));
  EXPECT_EQ(faces_of(m)[2], (std::vector<Index>{6, 8, 7}));  // mirrored: wound the other way
}

TEST(Gltf, StripsFansAndEveryIndexType) {
  // A unit square's 4 corners, then indices as strip, fan and list.
  const std::string pos = floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  std::string u8("\x00\x01\x02\x03", 4), u16, u32s;
  for (const std::uint16_t i : {0, 1, 3, 2}) put(u16, i);
  for (const std::uint32_t i : {0, 1, 3, 0, 3, 2}) put(u32s, i);
  const std::string bin = pos + u8 + u16 + u32s;
  const std::string json = R"({"asset":{"version":"2.0"},
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":5},
                          {"attributes":{"POSITION":0},"indices":2,"mode":6},
                          {"attributes":{"POSITION":0},"indices":3},
                          {"attributes":{"POSITION":0},"mode":0}]}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"},
              {"bufferView":1,"componentType":5121,"count":4,"type":"SCALAR"},
              {"bufferView":2,"componentType":5123,"count":4,"type":"SCALAR"},
              {"bufferView":3,"componentType":5125,"count":6,"type":"SCALAR"}],
 "bufferViews":[{"buffer":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":4},
                {"buffer":0,"byteOffset":52,"byteLength":8},{"buffer":0,"byteOffset":60,"byteLength":24}],
 "buffers":[{"byteLength":84}]})";
  const PolyMesh m = read_mesh_from_buffer(glb(json, bin), MeshFormat::Glb, "t.glb");
  ASSERT_EQ(m.num_vertices(), 12u);  // each primitive brings its own vertices
  EXPECT_EQ(faces_of(m), (std::vector<std::vector<Index>>{
                             {0, 1, 2}, {2, 1, 3},    // strip: the second triangle turned back
                             {4, 5, 7}, {4, 7, 6},    // fan around vertex 0
                             {8, 9, 11}, {8, 11, 10}  // list
                         }));
}

TEST(Gltf, NoIndicesMeansSequential) {
  const PolyMesh m = read_gltf_text(transforms_gltf());
  EXPECT_EQ(faces_of(m)[0], (std::vector<Index>{0, 1, 2}));
}

// One triangle whose pieces the malformed cases below replace.
std::string one_triangle(const std::string& accessor = R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                         const std::string& view = R"({"buffer":0,"byteLength":36})",
                         const std::string& uri = "", const std::string& primitive = R"({"attributes":{"POSITION":0}})") {
  return R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[)" +
         primitive + R"(]}],"accessors":[)" + accessor + R"(],"bufferViews":[)" + view +
         R"(],"buffers":[{"byteLength":36,"uri":")" + (uri.empty() ? data_uri(floats({0, 0, 0, 1, 0, 0, 0, 1, 0})) : uri) +
         R"("}]})";
}

TEST(Gltf, MalformedFilesGiveOneLineErrors) {
  EXPECT_NO_THROW(read_gltf_text(one_triangle()));
  EXPECT_EQ(error_of(""), "t.gltf:1: file is empty");
  EXPECT_EQ(error_of("{\"asset\": nope}"),
            "t.gltf: not valid JSON: line 1, column 12: syntax error while parsing value - invalid literal; last read: "
            "'\"asset\": no'");
  EXPECT_EQ(error_of(R"({"scenes":[]})"), "t.gltf: \"asset\" object not found in .gltf or not an object type");
  EXPECT_EQ(error_of(std::string(300, '[') + std::string(300, ']')), "t.gltf: JSON is nested deeper than 256 levels");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":3,"componentType":5126,"count":3,"type":"VEC3"})")),
            "t.gltf: accessors[0] (meshes[0].primitives[0].POSITION) refers to bufferView 3 but the file has 1");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":4,"type":"VEC3"})")),
            "t.gltf: accessors[0] (meshes[0].primitives[0].POSITION): 4 elements from byteOffset 0 run past the end "
            "of bufferViews[0] (36 bytes)");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteOffset":8,"byteLength":36})")),
            "t.gltf: bufferViews[0] (byteOffset 8, byteLength 36) runs past the end of buffer 0 (36 bytes)");
  // Without a bufferView the spec reads zeros: no geometry, and a count no buffer bounds.
  EXPECT_EQ(error_of(one_triangle(R"({"componentType":5126,"count":4000000000,"type":"VEC3"})")),
            "t.gltf: accessors[0] (meshes[0].primitives[0].POSITION) has no bufferView, so no data");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"SCALAR"})")),
            "t.gltf: accessors[0] (meshes[0].primitives[0].POSITION) has type SCALAR, expected VEC3");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteLength":36})", "",
                                  R"({"attributes":{"POSITION":0},"indices":0})")),
            "t.gltf: accessors[0] (meshes[0].primitives[0].indices) has type VEC3, expected SCALAR");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteLength":36})", "",
                                  R"({"attributes":{"NORMAL":0}})")),
            "t.gltf: meshes[0].primitives[0] has no POSITION attribute");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteLength":36})", "data:application/octet-stream;base64,!!!!")),
            "t.gltf: Failed to decode 'uri' : data:application/octet-stream;base64,!!!! in Buffer");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteLength":36})", "tri.bin")),
            "t.gltf: external buffer 'tri.bin' cannot be read: the glTF was given in memory, not as a file");
  EXPECT_EQ(error_of(one_triangle(R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})",
                                  R"({"buffer":0,"byteLength":36})", "",
                                  R"({"attributes":{"POSITION":0},"mode":1})")),
            "t.gltf: the scene has no triangles, only point or line primitives (1 skipped)");
  std::string cycle = one_triangle();
  cycle.replace(cycle.find(R"("nodes":[{"mesh":0}])"), 20, R"("nodes":[{"mesh":0,"children":[1]},{"children":[0]}])");
  EXPECT_EQ(error_of(cycle), "t.gltf: nodes[0] is reached twice from scenes[0]; the node hierarchy must be a tree");
}

TEST(Gltf, MalformedBinaryContainer) {
  const std::string ok = glb(R"({"asset":{"version":"2.0"}})", floats({0}));
  auto err = [](const std::string& data) {
    try {
      read_mesh_from_buffer(data, MeshFormat::Glb, "t.glb");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  EXPECT_EQ(err(ok.substr(0, 16)), "t.glb: byte 16: binary glTF file is truncated: it needs a 12-byte header and a JSON chunk");
  std::string v1 = ok;
  v1[4] = 1;
  EXPECT_EQ(err(v1), "t.glb: byte 4: binary glTF version 1 is not supported (only glTF 2.0)");
  EXPECT_EQ(err(ok.substr(0, ok.size() - 4)),
            "t.glb: byte 8: header declares " + std::to_string(ok.size()) + " bytes but the file has " +
                std::to_string(ok.size() - 4) + "; the file is truncated");
  // A BIN chunk longer than the file: tinygltf alone would read 8 bytes past it.
  std::string long_bin = ok;
  const std::size_t bin_at = ok.size() - 12;
  long_bin.replace(bin_at, 4, u32(8));
  EXPECT_EQ(err(long_bin), "t.glb: byte " + std::to_string(bin_at) + ": BIN chunk of 8 bytes runs past the declared length " +
                               std::to_string(ok.size()));
}

TEST(Gltf, WriterRefusesWhatTrianglesCannotKeep) {
  PolyMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(2, 0, 0)};
  m.add_face({0, 1, 2, 1, 4});  // visits vertex 1 twice
  try {
    write_mesh_to_string(m, MeshFormat::Glb);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "face 0 repeats a vertex, so glTF's triangles cannot keep it; write .obj, .off or .ply");
  }
  m = PolyMesh{};
  m.positions = {Vec3(0, 0, 0), Vec3(1e300, 0, 0), Vec3(0, 1, 0)};
  m.add_face({0, 1, 2});
  EXPECT_THROW(write_mesh_to_string(m, MeshFormat::Gltf), InputError);
}

TEST(Gltf, FaceSizesThatDoNotMatchAreRefused) {
  std::string text = write_mesh_to_string(polygon_mesh(), MeshFormat::Gltf);
  const std::size_t key = text.find('[', text.find("\"hquad_face_sizes\""));
  ASSERT_NE(key, std::string::npos);
  std::string extra = text;
  extra.insert(key + 1, "4,");
  EXPECT_EQ(error_of(extra),
            "t.gltf: meshes[0].extras.hquad_face_sizes lists 9 polygons that do not match the mesh's 17 triangles; "
            "remove the key to read the triangles");
  std::string bad = text;
  bad.insert(key + 1, "\"x\",");
  EXPECT_EQ(error_of(bad), "t.gltf: meshes[0].extras.hquad_face_sizes holds a value that is not a polygon size (an integer "
                           "of at least 3)");
}

class GltfFiles : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "sub"); }
  std::string write(const std::string& name, const std::string& content) const {
    return dir_.write(name, content).string();
  }
  std::string error_reading(const std::string& path) const {
    try {
      read_mesh(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no InputError)";
  }
  test::ScratchDir dir_{"gltf_files"};
};

TEST_F(GltfFiles, ExternalBuffersOnlyInsideTheFolder) {
  const std::string tri = floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  write("sub/tri.bin", tri);
  write("tri.bin", tri);
  const std::string acc = R"({"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"})", view = R"({"buffer":0,"byteLength":36})";
  EXPECT_EQ(read_mesh(write("sub/ok.gltf", one_triangle(acc, view, "tri.bin"))).num_faces(), 1u);
  EXPECT_EQ(read_mesh(write("nested.gltf", one_triangle(acc, view, "sub/tri.bin"))).num_faces(), 1u);
  const std::string up = write("sub/up.gltf", one_triangle(acc, view, "../tri.bin"));
  EXPECT_EQ(error_reading(up), up + ": buffer uri '../tri.bin' is not a relative path inside the glTF file's folder "
                                    "(absolute paths and '..' are refused)");
  const std::string up_encoded = write("sub/up2.gltf", one_triangle(acc, view, "%2e%2e/tri.bin"));
  EXPECT_EQ(error_reading(up_encoded), up_encoded + ": buffer uri '../tri.bin' is not a relative path inside the glTF "
                                                    "file's folder (absolute paths and '..' are refused)");
  const std::string abs = write("sub/abs.gltf", one_triangle(acc, view, (dir_ / "tri.bin").string()));
  EXPECT_NE(error_reading(abs).find("is not a relative path inside the glTF file's folder"), std::string::npos)
      << error_reading(abs);
  const std::string missing = write("sub/missing.gltf", one_triangle(acc, view, "gone.bin"));
  EXPECT_EQ(error_reading(missing),
            missing + ": external buffer file '" + (dir_ / "sub").string() + "/gone.bin' does not exist");
}

TEST_F(GltfFiles, CliRemeshToGlbThenInfo) {
  const std::string out = (dir_ / "out.glb").string();
  const test::CmdResult remeshed = test::run_hquad(
      "remesh " + std::string(HQUAD_SOURCE_DIR) + "/data/sample.obj " + out + " --target-vertices 600 -q --json",
      dir_.path());
  ASSERT_EQ(remeshed.code, 0) << remeshed.err;
  const PolyMesh written = read_mesh(out);
  const test::CmdResult info = test::run_hquad("info " + out + " --json", dir_.path());
  ASSERT_EQ(info.code, 0) << info.err;
  const std::string& json = info.out;
  EXPECT_NE(json.find("\"input_vertices\": " + std::to_string(written.num_vertices())), std::string::npos) << json;
  EXPECT_NE(json.find("\"input_faces\": " + std::to_string(written.num_faces())), std::string::npos) << json;
  EXPECT_NE(json.find("\"genus\": 1"), std::string::npos) << json;
  // Quads survive: the polygons, not only triangles, came back.
  std::size_t quads = 0;
  for (std::size_t f = 0; f < written.num_faces(); ++f) quads += written.face_size(f) == 4;
  EXPECT_GT(quads, written.num_faces() / 2);
  // A bad glTF through the program: one error line, exit 2.
  std::ofstream(dir_ / "bad.gltf") << "{\"asset\": nope}";
  const test::CmdResult bad = test::run_hquad("info " + (dir_ / "bad.gltf").string(), dir_.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "hquad: error: " + (dir_ / "bad.gltf").string() +
                         ": not valid JSON: line 1, column 12: syntax error while parsing value - invalid literal; last "
                         "read: '\"asset\": no'\n");
}

}  // namespace
}  // namespace hquad
