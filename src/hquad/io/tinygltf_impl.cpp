// The one translation unit that compiles tinygltf's implementation, with the
// configuration of tinygltf.h (no images, no file system of its own).
#define TINYGLTF_IMPLEMENTATION
#include "hquad/io/tinygltf.h"
