#pragma once
// Private to src/hquad/io: Debian's tinygltf (libtinygltf-dev) as hquad uses
// it. Every file that includes <tiny_gltf.h> includes it through here, so all
// see the same configuration: no image decoding or encoding (hquad reads and
// writes geometry only, and stb_image is attack surface for untrusted files)
// and no file-system access of tinygltf's own (read_gltf.cpp supplies
// callbacks that only read files next to the glTF file). JSON is the
// nlohmann json the project already uses. The implementation is compiled once,
// in tinygltf_impl.cpp, so the fuzz and sanitizer builds instrument it too.
#ifndef TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#ifndef TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#endif
#ifndef TINYGLTF_NO_FS
#define TINYGLTF_NO_FS
#endif

#include <tiny_gltf.h>
