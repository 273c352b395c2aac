#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace copvk::io {

struct Image {
  int width = 0, height = 0, channels = 0;
  // Row-major, channels interleaved, converted to float as OpenImageIO does: unsigned integer
  // formats map to [0, 1] (8-bit 255 -> 1.0), float formats are kept as they are.
  std::vector<float> pixels;
};

// Images beyond this many pixels are refused from their header, before any pixel is read.
inline constexpr std::int64_t kMaxImagePixels = std::int64_t(1) << 27;  // 134 megapixels

struct ImageSize {
  int width = 0, height = 0;
};

// Reads an 8- or 16-bit or floating-point image with 1 to 4 channels, a regular file of at
// most kMaxImagePixels; where `expected` is given, of that size, checked from the header
// before the pixels are read. Throws copvk::Error naming the file otherwise.
Image read_image(const std::filesystem::path& path,
                 const std::optional<ImageSize>& expected = std::nullopt);

// A mask's pixels, row-major: 1 where a colour channel is non-zero (alpha, in 2- and 4-channel
// images, does not count), else 0 (docs/format.md).
std::vector<std::uint8_t> mask_pixels(const Image& image);

// Writes a one-channel image, format chosen by extension: .png as 8-bit (values clamped to
// [0, 1] and rounded), .exr, .tif or .tiff as 32-bit float. `values` holds width * height
// values, row-major. The write is atomic (temporary file + rename).
// Whether write_gray_image can write this file name (.png, .exr, .tif or .tiff).
bool can_write_gray_image(const std::filesystem::path& path);

void write_gray_image(const std::filesystem::path& path, int width, int height,
                      const std::vector<float>& values);

// Writes an 8-bit RGB .png from width * height * 3 values in [0, 1], atomically.
void write_rgb_png(const std::filesystem::path& path, int width, int height,
                   const std::vector<float>& rgb);

}  // namespace copvk::io
