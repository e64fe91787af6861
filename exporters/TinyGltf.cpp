// The one translation unit that compiles tinygltf's implementation (Debian's header-only tiny_gltf.h, with
// nlohmann/json; stb is not used: the exporters write and read no images).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
