// Checked reads of glTF accessors: every index, offset, stride and count is
// compared with the buffer before a byte is read, in an order in which no
// sum or product can overflow.
#include "hquad/io/gltf_accessor.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "hquad/errors.h"
#include "hquad/io/readers_internal.h"

namespace hquad::io_internal {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw InputError(name + ": " + problem);
}

std::string uint_str(std::uint64_t v) { return std::to_string(v); }

int components_of(int accessor_type) {
  switch (accessor_type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;  // matrices: never geometry
  }
}

}  // namespace


std::size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

AccessorView view_accessor(const tinygltf::Model& model, int index, int want_components, const std::string& what,
                           const std::string& name) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    fail(name, what + " refers to accessor " + std::to_string(index) + " but the file has " +
                   std::to_string(model.accessors.size()));
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  const std::string where = "accessors[" + std::to_string(index) + "] (" + what + ")";
  if (a.sparse.isSparse) fail(name, where + " is sparse; sparse accessors are not supported");
  AccessorView v;
  v.components = components_of(a.type);
  v.type = a.componentType;
  v.normalized = a.normalized;
  v.count = a.count;
  if (v.components != want_components) {
    auto type_name = [](int c) { return c == 1 ? std::string("SCALAR") : c == 0 ? std::string("MAT") : "VEC" + std::to_string(c); };
    fail(name, where + " has type " + type_name(v.components) + ", expected " + type_name(want_components));
  }
  const std::size_t csize = component_size(v.type);
  if (csize == 0) fail(name, where + " has componentType " + std::to_string(v.type) + ", not a glTF component type");
  const std::size_t element = csize * static_cast<std::size_t>(v.components);
  if (v.count > kMaxElements)
    fail(name, where + " has " + uint_str(v.count) + " elements, more than hquad can index");
  // The spec reads such an accessor as all zeros, which is no geometry, and
  // its count would be bounded by nothing in the file.
  if (a.bufferView < 0) fail(name, where + " has no bufferView, so no data");
  if (static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
    fail(name, where + " refers to bufferView " + std::to_string(a.bufferView) + " but the file has " +
                   std::to_string(model.bufferViews.size()));
  const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::string bv_where = "bufferViews[" + std::to_string(a.bufferView) + "]";
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size())
    fail(name, bv_where + " refers to buffer " + std::to_string(bv.buffer) + " but the file has " +
                   std::to_string(model.buffers.size()));
  const std::size_t buffer_size = model.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
  if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset)
    fail(name, bv_where + " (byteOffset " + uint_str(bv.byteOffset) + ", byteLength " + uint_str(bv.byteLength) +
                   ") runs past the end of buffer " + std::to_string(bv.buffer) + " (" + uint_str(buffer_size) +
                   " bytes)");
  v.stride = bv.byteStride ? bv.byteStride : element;
  if (v.stride < element)
    fail(name, bv_where + " has byteStride " + uint_str(bv.byteStride) + ", less than the " + uint_str(element) +
                   "-byte elements of " + where);
  if (v.count == 0) return v;
  // Checked in this order so no product or sum can overflow.
  const bool fits = a.byteOffset <= bv.byteLength && (v.count - 1) <= (bv.byteLength - a.byteOffset) / v.stride &&
                    (v.count - 1) * v.stride + element <= bv.byteLength - a.byteOffset;
  if (!fits)
    fail(name, where + ": " + uint_str(v.count) + " elements from byteOffset " + uint_str(a.byteOffset) +
                   " run past the end of " + bv_where + " (" + uint_str(bv.byteLength) + " bytes)");
  v.base = model.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
  return v;
}

}  // namespace hquad::io_internal
