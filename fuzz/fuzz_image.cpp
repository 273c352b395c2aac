// Masks and images as a bundle's frames are read (apps/io/image_io.cpp, OpenImageIO
// underneath): of the camera's size, checked from the header, then decoded. PNG, or EXR when
// the input starts with OpenEXR's magic. The seeds are 64x48, the camera here.
#include <OpenImageIO/imageio.h>

#include <cstring>

#include "fuzz_input.h"
#include "io/image_io.h"

// No thread pools: under ASan, starting OpenEXR's for every file costs far more than decoding
// a small image, and threads change nothing a reader could get wrong.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const unsigned char kExr[] = {0x76, 0x2f, 0x31, 0x01};
  const bool exr = size >= 4 && std::memcmp(data, kExr, 4) == 0;
  const auto file = copvk::fuzz::write_input(exr ? "input.exr" : "input.png", data, size);
  copvk::fuzz::expect_clean([&] {
    copvk::io::mask_pixels(copvk::io::read_image(file, copvk::io::ImageSize{64, 48}));
  });
  return 0;
}
