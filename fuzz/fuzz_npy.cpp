// NumPy .npy and .npz (apps/io/npy.cpp, apps/io/npz.cpp), the zip archive when the input
// starts with a local file header.
#include <cstring>
#include <string_view>

#include "fuzz_input.h"
#include "io/npy.h"
#include "io/npz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size >= 4 && std::memcmp(data, "PK\x03\x04", 4) == 0) {
    const auto file = copvk::fuzz::write_input("input.npz", data, size);
    copvk::fuzz::expect_clean([&] { copvk::io::read_npz(file); });
  } else {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    copvk::fuzz::expect_clean([&] { copvk::io::parse_npy(bytes, "input.npy"); });
  }
  return 0;
}
