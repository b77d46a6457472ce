// The one translation unit that compiles tinygltf's implementation, with the
// configuration of tinygltf.h (no images, no file system of its own).
// tinygltf uses std::ofstream in its file writers even without its file
// system (TINYGLTF_NO_FS), but includes <fstream> only with it.
#include <fstream>

#define TINYGLTF_IMPLEMENTATION
#include "hquad/io/tinygltf.h"
