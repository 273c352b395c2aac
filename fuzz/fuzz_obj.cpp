// Wavefront OBJ (apps/io/mesh_obj.cpp).
#include "fuzz_input.h"
#include "io/triangle_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = copvk::fuzz::write_input("input.obj", data, size);
  copvk::fuzz::expect_clean([&] { copvk::io::load_obj(file, nullptr); });
  return 0;
}
