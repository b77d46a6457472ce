#pragma once
// Private to src/hquad/io: checked access to the elements of a glTF accessor
// (read_gltf.cpp). tinygltf parses accessors, buffer views and buffers but
// checks none of their ranges; view_accessor does, so reading through the
// returned view never leaves the buffer.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hquad/io/readers_internal.h"
#include "hquad/io/tinygltf.h"

namespace hquad::io_internal {

/// Bytes of one component of a glTF componentType; 0 for a value that is none.
std::size_t component_size(int type);

/// A checked window on one accessor's elements.
struct AccessorView {
  const unsigned char* base = nullptr;  // null only when count is 0
  std::size_t stride = 0;
  std::size_t count = 0;
  int components = 0;
  int type = 0;
  bool normalized = false;

  // Component c of element i as a double (normalized integers per the spec).
  double get(std::size_t i, int c) const {
    const unsigned char* p = base + i * stride + static_cast<std::size_t>(c) * component_size(type);
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double v = static_cast<std::int8_t>(p[0]);
        return normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        const double v = load_scalar<std::int16_t>(p, !host_is_little_endian());
        return normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        const double v = load_scalar<std::uint16_t>(p, !host_is_little_endian());
        return normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_INT:
        return load_scalar<std::int32_t>(p, !host_is_little_endian());
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return load_scalar<std::uint32_t>(p, !host_is_little_endian());
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return load_scalar<float>(p, !host_is_little_endian());
      default:
        return load_scalar<double>(p, !host_is_little_endian());
    }
  }
};

/// The accessor `index` as a window of elements of `want_components`
/// components (1 SCALAR, 3 VEC3). `what` names its use in messages
/// ("meshes[0].primitives[1].POSITION"). Throws InputError naming `name` if
/// the index, type, componentType, buffer view, buffer or any range is wrong,
/// if it is sparse or has no bufferView.
AccessorView view_accessor(const tinygltf::Model& model, int index, int want_components, const std::string& what,
                           const std::string& name);

}  // namespace hquad::io_internal
