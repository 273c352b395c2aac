// glTF 2.0, as .glb when the input starts with the binary magic, else as .gltf
// (apps/io/mesh_gltf.cpp over apps/io/gltf_file.cpp, tinygltf underneath).
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "io/triangle_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto file = copvk::fuzz::write_input(binary ? "input.glb" : "input.gltf", data, size);
  std::vector<std::string> warnings;
  copvk::fuzz::expect_clean([&] { copvk::io::load_gltf(file, &warnings); });
  return 0;
}
