// glTF 2.0 output: one node, one mesh, one triangle primitive. glTF has no
// polygons, so each polygon is triangulated (ear clipping, which handles the
// non-convex faces a fan would fold) and its corner count is kept in
// mesh.extras.hquad_face_sizes; read_gltf rebuilds the polygons from it.
// tinygltf serialises; its JSON objects are sorted maps and the numbers are
// shortest round-trip, so the bytes depend only on the mesh.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "hquad/errors.h"
#include "hquad/io/gltf_internal.h"
#include "hquad/io/tinygltf.h"
#include "hquad/mesh/triangulate_polygon.h"

namespace hquad::io_internal {
namespace {

template <class T>
void append_le(std::vector<unsigned char>& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  if (first != 1)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.insert(out.end(), b, b + sizeof(T));
}

// The triangles of face f, the first one starting at the face's first corner
// so that polygon_from_triangles gives the face back exactly.
std::vector<Triangle> face_triangles(const PolyMesh& mesh, std::size_t f) {
  const Index* c = mesh.face(f);
  const std::size_t n = mesh.face_size(f);
  if (n == 3) return {Triangle{c[0], c[1], c[2]}};
  std::vector<Triangle> tris = triangulate_polygon(mesh.positions, c, n);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (tris[t][static_cast<std::size_t>(k)] != c[0]) continue;
      const Triangle& x = tris[t];
      const Triangle rotated{x[static_cast<std::size_t>(k)], x[static_cast<std::size_t>((k + 1) % 3)],
                             x[static_cast<std::size_t>((k + 2) % 3)]};
      tris.erase(tris.begin() + static_cast<std::ptrdiff_t>(t));
      tris.insert(tris.begin(), rotated);
      return tris;
    }
  }
  return tris;
}

}  // namespace

std::string write_gltf(const PolyMesh& mesh, bool binary) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "hquad";
  model.defaultScene = 0;
  tinygltf::Scene scene;

  const std::size_t nv = mesh.num_vertices();
  if (mesh.num_faces() > 0) {
    std::vector<unsigned char> bytes;
    std::vector<double> lo(3, 0.0), hi(3, 0.0);
    for (std::size_t i = 0; i < nv; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double x = mesh.positions[i][k];
        if (!(std::fabs(x) <= FLT_MAX))
          throw InputError("vertex " + std::to_string(i) + " has coordinate " + std::to_string(x) +
                           ", beyond the range of glTF's 32-bit floats; write .obj, .off or .ply");
        const float xf = static_cast<float>(x);
        append_le(bytes, xf);
        const auto k_ = static_cast<std::size_t>(k);
        if (i == 0 || xf < lo[k_]) lo[k_] = xf;
        if (i == 0 || xf > hi[k_]) hi[k_] = xf;
      }
    }
    const std::size_t positions_bytes = bytes.size();

    tinygltf::Value::Array sizes;
    bool polygons = false;
    std::size_t index_count = 0;
    std::vector<Index> rebuilt;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      const std::size_t n = mesh.face_size(f);
      const std::vector<Triangle> tris = face_triangles(mesh, f);
      // The reader must get this face back; a face that repeats a corner
      // cannot be told apart from its triangles.
      if (!polygon_from_triangles(tris.data(), n, rebuilt) ||
          !std::equal(rebuilt.begin(), rebuilt.end(), mesh.face(f)))
        throw InputError("face " + std::to_string(f) + " repeats a vertex, so glTF's triangles cannot keep it; write " +
                         ".obj, .off or .ply");
      for (const Triangle& t : tris)
        for (const Index v : t) append_le(bytes, static_cast<std::uint32_t>(v));
      index_count += 3 * tris.size();
      sizes.emplace_back(static_cast<int>(n));
      polygons = polygons || n != 3;
    }

    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    const std::size_t total = buffer.data.size();
    model.buffers.push_back(std::move(buffer));

    tinygltf::BufferView positions_view;
    positions_view.buffer = 0;
    positions_view.byteOffset = 0;
    positions_view.byteLength = positions_bytes;
    positions_view.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    model.bufferViews.push_back(positions_view);
    tinygltf::BufferView indices_view;
    indices_view.buffer = 0;
    indices_view.byteOffset = positions_bytes;
    indices_view.byteLength = total - positions_bytes;
    indices_view.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
    model.bufferViews.push_back(indices_view);

    tinygltf::Accessor positions;
    positions.bufferView = 0;
    positions.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    positions.type = TINYGLTF_TYPE_VEC3;
    positions.count = nv;
    positions.minValues = lo;
    positions.maxValues = hi;
    model.accessors.push_back(positions);
    tinygltf::Accessor indices;
    indices.bufferView = 1;
    indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    indices.type = TINYGLTF_TYPE_SCALAR;
    indices.count = index_count;
    model.accessors.push_back(indices);

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes["POSITION"] = 0;
    primitive.indices = 1;
    tinygltf::Mesh out_mesh;
    out_mesh.primitives.push_back(std::move(primitive));
    if (polygons) {
      tinygltf::Value::Object extras;
      extras[kGltfFaceSizesKey] = tinygltf::Value(std::move(sizes));
      out_mesh.extras = tinygltf::Value(std::move(extras));
    }
    model.meshes.push_back(std::move(out_mesh));
    tinygltf::Node node;
    node.mesh = 0;
    model.nodes.push_back(std::move(node));
    scene.nodes.push_back(0);
  }
  model.scenes.push_back(std::move(scene));

  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary))
    throw InternalError("tinygltf could not serialise the mesh");
  return out.str();
}

}  // namespace hquad::io_internal
