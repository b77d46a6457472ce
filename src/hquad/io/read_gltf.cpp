// glTF 2.0 input. tinygltf parses the JSON and the buffers; everything it
// leaves unchecked (accessor and buffer view ranges, indices, the node graph,
// transforms) is checked here before a byte is read, so a malformed file
// gives one InputError line and never an out-of-bounds read.
#include <sys/stat.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hquad/errors.h"
#include "hquad/io/gltf_accessor.h"
#include "hquad/io/gltf_internal.h"
#include "hquad/io/read_mesh.h"
#include "hquad/io/readers_internal.h"
#include "hquad/io/tinygltf.h"

namespace hquad::io_internal {
namespace {

// tinygltf turns JSON into its own values recursively: bound the nesting
// before handing it the text, so a hostile file cannot exhaust the stack.
constexpr std::size_t kMaxJsonDepth = 256;
// Node instancing multiplies a mesh without growing the file: bound what the
// scene can expand to (2.4 GB of positions), so a small file cannot exhaust memory.
constexpr std::size_t kMaxSceneVertices = 100'000'000;

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name + ": " + problem);
}

std::string uint_str(std::uint64_t v) { return std::to_string(v); }

std::uint32_t load_u32le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{b[0]} | (std::uint32_t{b[1]} << 8) | (std::uint32_t{b[2]} << 16) |
         (std::uint32_t{b[3]} << 24);
}

// The GLB container, checked before tinygltf sees it: its own check lets a
// BIN chunk run 8 bytes past the declared length, and its messages name no
// byte. Returns the JSON chunk.
std::string_view check_glb(std::string_view data, const std::string& name) {
  if (data.size() < 20)
    fail_at_byte(name, data.size(), "binary glTF file is truncated: it needs a 12-byte header and a JSON chunk");
  const std::uint32_t version = load_u32le(data.data() + 4);
  if (version != 2)
    fail_at_byte(name, 4, "binary glTF version " + uint_str(version) + " is not supported (only glTF 2.0)");
  const std::uint32_t length = load_u32le(data.data() + 8);
  if (length > data.size())
    fail_at_byte(name, 8, "header declares " + uint_str(length) + " bytes but the file has " +
                              uint_str(data.size()) + "; the file is truncated");
  if (length < 20) fail_at_byte(name, 8, "header declares only " + uint_str(length) + " bytes");
  const std::uint32_t json_length = load_u32le(data.data() + 12);
  if (load_u32le(data.data() + 16) != 0x4E4F534Au)
    fail_at_byte(name, 16, "the first chunk is not the JSON chunk");
  if (std::uint64_t{json_length} + 20 > length)
    fail_at_byte(name, 12, "JSON chunk of " + uint_str(json_length) + " bytes runs past the declared length " +
                               uint_str(length));
  const std::uint64_t bin_at = std::uint64_t{json_length} + 20;
  if (bin_at < length) {
    if (bin_at + 8 > length) fail_at_byte(name, bin_at, "BIN chunk header is truncated");
    const std::uint32_t bin_length = load_u32le(data.data() + bin_at);
    if (bin_at + 8 + bin_length > length)
      fail_at_byte(name, bin_at, "BIN chunk of " + uint_str(bin_length) + " bytes runs past the declared length " +
                                     uint_str(length));
  }
  return data.substr(20, json_length);
}

void check_json_depth(std::string_view json, const std::string& name) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail(name, "JSON is nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// tinygltf reports with several lines and nlohmann prefixes; keep one
// printable line: "[json.exception.parse_error.101] parse error at line 2,
// column 3: ..." becomes "not valid JSON: line 2, column 3: ...".
std::string one_line(const std::string& err) {
  std::string line = err.substr(0, err.find('\n'));
  if (line.rfind("[json.exception.", 0) == 0) {
    const std::size_t close = line.find("] ");
    if (close != std::string::npos) line = line.substr(close + 2);
    const std::string parse = "parse error at ";
    if (line.rfind(parse, 0) == 0) line = line.substr(parse.size());
    line = "not valid JSON: " + line;
  }
  std::string out;
  for (const char c : line) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
  return out.empty() ? std::string("not a valid glTF file") : out;
}

// --- external buffers: only files inside the glTF file's folder ---

struct FsContext {
  const std::string* base_dir = nullptr;  // null: data came from memory
  std::string refused;                    // why a URI was not read, for the message
};

bool escapes_folder(const std::string& rel) {
  if (rel.empty() || rel.front() == '/' || rel.find('\\') != std::string::npos ||
      rel.find('\0') != std::string::npos)
    return true;
  std::size_t start = 0;
  for (;;) {
    const std::size_t slash = rel.find('/', start);
    const std::string part = rel.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part == "..") return true;
    if (slash == std::string::npos) return false;
    start = slash + 1;
  }
}

std::string expand_path(const std::string& path, void*) { return path; }

bool file_exists(const std::string& path, void* user) {
  auto* ctx = static_cast<FsContext*>(user);
  if (!ctx->base_dir) {
    if (ctx->refused.empty())
      ctx->refused = "external buffer '" + path + "' cannot be read: the glTF was given in memory, not as a file";
    return false;
  }
  const std::string& dir = *ctx->base_dir;
  const std::string prefix = dir.empty() ? std::string() : (dir.back() == '/' ? dir : dir + "/");
  // tinygltf also tries the URI relative to the working folder: never.
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string rel = path.substr(prefix.size());
  if (escapes_folder(rel)) {
    if (ctx->refused.empty())
      ctx->refused = "buffer uri " + quote(rel) +
                     " is not a relative path inside the glTF file's folder (absolute paths and '..' are refused)";
    return false;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    if (ctx->refused.empty()) ctx->refused = "external buffer file '" + path + "' does not exist";
    return false;
  }
  return true;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    const std::string data = read_file(path);
    out->assign(data.begin(), data.end());
    return true;
  } catch (const Error& e) {
    if (err) *err = e.what();
    return false;
  }
}

bool write_whole_file(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Images are never decoded: hquad needs geometry only.
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                  void*) {
  return true;
}

// --- nodes ---

using Mat4 = Eigen::Matrix4d;

Mat4 local_transform(const tinygltf::Node& node, std::size_t index, const std::string& name) {
  const std::string where = "nodes[" + std::to_string(index) + "]";
  auto check = [&](const std::vector<double>& v, std::size_t size, const char* what) {
    if (!v.empty() && v.size() != size)
      fail(name, where + "." + what + " has " + std::to_string(v.size()) + " numbers, expected " +
                     std::to_string(size));
    for (const double x : v)
      if (!std::isfinite(x)) fail(name, where + "." + what + " has a non-finite number");
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  Mat4 m = Mat4::Identity();
  if (!node.matrix.empty()) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[static_cast<std::size_t>(c * 4 + r)];  // column-major
    return m;
  }
  if (!node.scale.empty()) {
    Mat4 s = Mat4::Identity();
    for (int i = 0; i < 3; ++i) s(i, i) = node.scale[static_cast<std::size_t>(i)];
    m = s;
  }
  if (!node.rotation.empty()) {
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // x y z w
    const double norm = q.norm();
    if (!(norm > 1e-12)) fail(name, where + ".rotation is not a unit quaternion");
    q.coeffs() /= norm;
    Mat4 r = Mat4::Identity();
    r.topLeftCorner<3, 3>() = q.toRotationMatrix();
    m = r * m;
  }
  if (!node.translation.empty()) {
    Mat4 t = Mat4::Identity();
    for (int i = 0; i < 3; ++i) t(i, 3) = node.translation[static_cast<std::size_t>(i)];
    m = t * m;
  }
  return m;
}

// --- primitives to faces ---

struct MeshReader {
  const tinygltf::Model& model;
  const std::string& name;
  PolyMesh out;
  std::size_t skipped = 0;  // point and line primitives

  // Appends the triangles of one primitive (vertex indices into `out`).
  void primitive_triangles(std::size_t mesh_index, std::size_t prim_index, const Mat4& world,
                           std::vector<Triangle>& tris) {
    const tinygltf::Primitive& p = model.meshes[mesh_index].primitives[prim_index];
    const std::string where = "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(prim_index) + "]";
    if (p.mode >= TINYGLTF_MODE_POINTS && p.mode <= TINYGLTF_MODE_LINE_STRIP) {
      ++skipped;
      return;
    }
    if (p.mode < TINYGLTF_MODE_TRIANGLES || p.mode > TINYGLTF_MODE_TRIANGLE_FAN)
      fail(name, where + " has mode " + std::to_string(p.mode) + ", not a glTF primitive mode");
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) fail(name, where + " has no POSITION attribute");
    const AccessorView positions = view_accessor(model, pos->second, 3, where + ".POSITION", name);
    const std::size_t first = out.positions.size();
    if (positions.count > kMaxSceneVertices - std::min(first, kMaxSceneVertices))
      fail(name, "the scene's mesh instances have more than " + uint_str(kMaxSceneVertices) +
                     " vertices in all, more than hquad reads");
    for (std::size_t i = 0; i < positions.count; ++i) {
      const Eigen::Vector4d local(positions.get(i, 0), positions.get(i, 1), positions.get(i, 2), 1.0);
      const Eigen::Vector4d w = world * local;
      const Vec3 q(w.x(), w.y(), w.z());
      if (!q.allFinite())
        fail(name, where + ": vertex " + uint_str(i) + " has a non-finite position (after the node transforms)");
      out.positions.push_back(q);
    }
    std::vector<Index> idx;
    if (p.indices >= 0) {
      const AccessorView ind = view_accessor(model, p.indices, 1, where + ".indices", name);
      if (ind.type == TINYGLTF_COMPONENT_TYPE_FLOAT || ind.type == TINYGLTF_COMPONENT_TYPE_DOUBLE)
        fail(name, where + ".indices are floating-point numbers; indices must be integers");
      idx.reserve(ind.count);
      for (std::size_t i = 0; i < ind.count; ++i) {
        const double v = ind.get(i, 0);
        if (v < 0 || v >= static_cast<double>(positions.count))
          fail(name, where + ": index " + uint_str(i) + " refers to vertex " + std::to_string(static_cast<long long>(v)) +
                         " but POSITION has " + uint_str(positions.count));
        idx.push_back(static_cast<Index>(first + static_cast<std::size_t>(v)));
      }
    } else {
      idx.resize(positions.count);
      for (std::size_t i = 0; i < positions.count; ++i) idx[i] = static_cast<Index>(first + i);
    }
    if (p.mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3 != 0)
        fail(name, where + " has " + uint_str(idx.size()) + " indices, not a multiple of 3 (mode TRIANGLES)");
      for (std::size_t i = 0; i + 2 < idx.size(); i += 3) tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
    } else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // Every other triangle of a strip is wound the other way round.
      for (std::size_t i = 0; i + 2 < idx.size(); ++i)
        tris.push_back(i % 2 == 0 ? Triangle{idx[i], idx[i + 1], idx[i + 2]} : Triangle{idx[i + 1], idx[i], idx[i + 2]});
    } else {
      for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.push_back({idx[0], idx[i], idx[i + 1]});
    }
  }

  // Face sizes hquad wrote (see kGltfFaceSizesKey); empty if none.
  std::vector<std::size_t> face_sizes(std::size_t mesh_index) {
    std::vector<std::size_t> sizes;
    const tinygltf::Value& extras = model.meshes[mesh_index].extras;
    if (!extras.IsObject() || !extras.Has(kGltfFaceSizesKey)) return sizes;
    const std::string where = "meshes[" + std::to_string(mesh_index) + "].extras." + kGltfFaceSizesKey;
    const tinygltf::Value& v = extras.Get(kGltfFaceSizesKey);
    if (!v.IsArray()) fail(name, where + " is not an array of polygon sizes");
    for (const tinygltf::Value& s : v.Get<tinygltf::Value::Array>()) {
      const double d = s.IsNumber() ? s.GetNumberAsDouble() : -1.0;
      if (!(d >= 3 && d <= static_cast<double>(kMaxElements)) || d != std::floor(d))
        fail(name, where + " holds a value that is not a polygon size (an integer of at least 3)");
      sizes.push_back(static_cast<std::size_t>(d));
    }
    return sizes;
  }

  void add_mesh(std::size_t mesh_index, const Mat4& world) {
    std::vector<Triangle> tris;
    const auto& prims = model.meshes[mesh_index].primitives;
    for (std::size_t p = 0; p < prims.size(); ++p) primitive_triangles(mesh_index, p, world, tris);
    // glTF: a transform with negative determinant mirrors, and so flips the winding.
    const bool flip = world.topLeftCorner<3, 3>().determinant() < 0;
    const std::vector<std::size_t> sizes = face_sizes(mesh_index);
    if (sizes.empty()) {
      for (const Triangle& t : tris) {
        if (flip)
          out.add_face({t[0], t[2], t[1]});
        else
          out.add_face({t[0], t[1], t[2]});
      }
      return;
    }
    const std::string where = "meshes[" + std::to_string(mesh_index) + "].extras." + kGltfFaceSizesKey;
    std::size_t needed = 0;
    for (const std::size_t s : sizes) {
      needed += s - 2;
      if (needed > tris.size()) break;
    }
    if (needed != tris.size())
      fail(name, where + " lists " + uint_str(sizes.size()) + " polygons that do not match the mesh's " +
                     uint_str(tris.size()) + " triangles; remove the key to read the triangles");
    std::vector<Index> poly;
    std::size_t t = 0;
    for (std::size_t f = 0; f < sizes.size(); ++f) {
      if (!polygon_from_triangles(tris.data() + t, sizes[f], poly))
        fail(name, where + ": polygon " + uint_str(f) + " (" + uint_str(sizes[f]) +
                       " corners) cannot be rebuilt from its triangles; remove the key to read the triangles");
      t += sizes[f] - 2;
      if (flip) std::reverse(poly.begin() + 1, poly.end());
      out.add_face(poly);
    }
  }
};

void walk_nodes(const tinygltf::Model& model, const std::vector<int>& roots, const std::string& what,
                MeshReader& reader, const std::string& name) {
  const std::size_t n = model.nodes.size();
  std::vector<char> seen(n, 0);
  std::vector<std::pair<int, Mat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, Mat4::Identity());
  while (!stack.empty()) {
    const auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || static_cast<std::size_t>(index) >= n)
      fail(name, what + " refers to node " + std::to_string(index) + " but the file has " + std::to_string(n));
    const auto u = static_cast<std::size_t>(index);
    if (seen[u])
      fail(name, "nodes[" + std::to_string(index) + "] is reached twice from " + what +
                     "; the node hierarchy must be a tree");
    seen[u] = 1;
    const tinygltf::Node& node = model.nodes[u];
    const Mat4 world = parent * local_transform(node, u, name);
    if (node.mesh >= 0) {
      if (static_cast<std::size_t>(node.mesh) >= model.meshes.size())
        fail(name, "nodes[" + std::to_string(index) + "] refers to mesh " + std::to_string(node.mesh) +
                       " but the file has " + std::to_string(model.meshes.size()));
      reader.add_mesh(static_cast<std::size_t>(node.mesh), world);
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
  }
}

}  // namespace

PolyMesh read_gltf(std::string_view data, const std::string& name, const std::string* base_dir) {
  if (data.empty()) fail_at_line(name, 1, "file is empty");
  if (data.size() > std::numeric_limits<unsigned int>::max())
    fail(name, "glTF files of 4 GiB or more are not supported");
  const bool binary = data.size() >= 4 && data.compare(0, 4, "glTF") == 0;
  check_json_depth(binary ? check_glb(data, name) : data, name);

  FsContext ctx;
  ctx.base_dir = base_dir;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_image, nullptr);
  loader.SetFsCallbacks({&file_exists, &expand_path, &read_whole_file, &write_whole_file, &ctx});
  tinygltf::Model model;
  std::string err, warn;
  const std::string dir = base_dir ? *base_dir : std::string();
  bool ok = false;
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(data.data()),
                                       static_cast<unsigned int>(data.size()), dir);
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, data.data(), static_cast<unsigned int>(data.size()), dir);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    err = e.what();
    ok = false;
  }
  if (!ok) fail(name, ctx.refused.empty() ? one_line(err) : ctx.refused);

  MeshReader reader{model, name, PolyMesh{}, 0};
  if (model.defaultScene >= 0) {
    if (static_cast<std::size_t>(model.defaultScene) >= model.scenes.size())
      fail(name, "scene " + std::to_string(model.defaultScene) + " is the default but the file has " +
                     std::to_string(model.scenes.size()) + " scenes");
    const auto s = static_cast<std::size_t>(model.defaultScene);
    walk_nodes(model, model.scenes[s].nodes, "scenes[" + std::to_string(s) + "]", reader, name);
  } else if (!model.scenes.empty()) {
    for (std::size_t s = 0; s < model.scenes.size(); ++s)
      walk_nodes(model, model.scenes[s].nodes, "scenes[" + std::to_string(s) + "]", reader, name);
  } else if (!model.nodes.empty()) {
    // No scene: every node that is nobody's child is a root.
    std::vector<char> is_child(model.nodes.size(), 0);
    for (const tinygltf::Node& node : model.nodes)
      for (const int c : node.children)
        if (c >= 0 && static_cast<std::size_t>(c) < is_child.size()) is_child[static_cast<std::size_t>(c)] = 1;
    std::vector<int> roots;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(static_cast<int>(i));
    if (roots.empty()) fail(name, "every node is a child of another, so the node hierarchy has no root");
    walk_nodes(model, roots, "the root nodes", reader, name);
  } else {
    // No nodes at all: the meshes as they are.
    for (std::size_t m = 0; m < model.meshes.size(); ++m) reader.add_mesh(m, Mat4::Identity());
  }
  if (reader.out.num_faces() == 0)
    fail(name, "the scene has no triangles" +
                   (reader.skipped ? ", only point or line primitives (" + uint_str(reader.skipped) + " skipped)"
                                   : std::string()));
  return std::move(reader.out);
}

}  // namespace hquad::io_internal
