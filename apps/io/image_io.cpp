#include "io/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <string>
#include <system_error>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/input_file.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_readable_format(OIIO::TypeDesc type) {
  switch (type.basetype) {
    case OIIO::TypeDesc::UINT8:
    case OIIO::TypeDesc::UINT16:
    case OIIO::TypeDesc::HALF:
    case OIIO::TypeDesc::FLOAT:
      return true;
    default:
      return false;
  }
}

std::vector<std::uint8_t> to_8bit(const std::vector<float>& values) {
  std::vector<std::uint8_t> bytes(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float v = std::isnan(values[i]) ? 0.0f : std::clamp(values[i], 0.0f, 1.0f);
    bytes[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return bytes;
}

// The format a file's first bytes announce, as OIIO names it; nullptr for any other.
const char* image_format(const fs::path& path) {
  unsigned char magic[4] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  if (in.gcount() < 4) return nullptr;
  const auto starts = [&](std::initializer_list<unsigned char> bytes) {
    return std::equal(bytes.begin(), bytes.end(), magic);
  };
  if (starts({0x89, 'P', 'N', 'G'})) return "png";
  if (starts({0xff, 0xd8, 0xff})) return "jpeg";
  if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42}) || starts({'I', 'I', 43, 0}) ||
      starts({'M', 'M', 0, 43}))
    return "tiff";  // classic or BigTIFF
  if (starts({0x76, 0x2f, 0x31, 0x01})) return "openexr";
  return nullptr;
}

}  // namespace

Image read_image(const fs::path& path, const std::optional<ImageSize>& expected) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_file(path, "image file not found");
  require_regular_file(path, "image");
  const char* format = image_format(path);
  if (!format)
    fail_file(path, "is not a PNG, JPEG, TIFF or OpenEXR image (judged by its first bytes)");
  // Only that format's reader sees the file: OIIO would otherwise try every plugin it has
  // (camera raw, DICOM, video, ...) on a file its own reader rejects.
  auto input = OIIO::ImageInput::create(format);
  OIIO::ImageSpec opened;
  if (!input || !input->open(path.string(), opened))
    fail_file(path, "cannot read image: " + (input ? input->geterror() : OIIO::geterror()));

  const OIIO::ImageSpec& spec = input->spec();
  if (spec.deep || spec.depth > 1)
    fail_file(path, "is a deep or volume image (expected a flat 2D image)");
  if (spec.nchannels < 1 || spec.nchannels > 4) {
    fail_file(path, "image has " + std::to_string(spec.nchannels) + " channels (expected 1 to 4)");
  }
  std::vector<OIIO::TypeDesc> formats = spec.channelformats;
  if (formats.empty()) formats.push_back(spec.format);
  for (const OIIO::TypeDesc& format : formats) {
    if (!is_readable_format(format)) {
      fail_file(path, std::string("image pixel format is ") + format.c_str() +
                          " (expected 8- or 16-bit unsigned integers, half or float)");
    }
  }
  if (spec.width <= 0 || spec.height <= 0) {
    fail_file(path, "image size is " + std::to_string(spec.width) + "x" +
                        std::to_string(spec.height) + " (expected a positive width and height)");
  }
  if (expected && (spec.width != expected->width || spec.height != expected->height)) {
    fail_file(path, "is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                        "; expected the camera's " + std::to_string(expected->width) + "x" +
                        std::to_string(expected->height));
  }
  if (std::int64_t(spec.width) * spec.height > kMaxImagePixels) {
    fail_file(path, "is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                        " (at most " + std::to_string(kMaxImagePixels) + " pixels are accepted)");
  }

  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  const std::size_t values = std::size_t(spec.width) * spec.height * spec.nchannels;
  image.pixels.resize(values);
  // Scanlines of one pixel format: read them as stored and convert here. OIIO's read_image
  // stages every read through a 64 MiB buffer, whatever the image's size (OIIO 2.4).
  const bool uniform = spec.channelformats.empty() && spec.tile_width == 0;
  std::vector<unsigned char> stored(uniform ? values * spec.format.size() : 0);
  const bool read =
      uniform
          ? input->read_native_scanlines(0, 0, spec.y, spec.y + spec.height, spec.z, 0,
                                         spec.nchannels, stored.data()) &&
                OIIO::convert_pixel_values(spec.format, stored.data(), OIIO::TypeDesc::FLOAT,
                                           image.pixels.data(), int(values))
          : input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data());
  if (!read) fail_file(path, "cannot read image pixels: " + input->geterror());
  input->close();
  return image;
}

std::vector<std::uint8_t> mask_pixels(const Image& image) {
  const int colours =
      image.channels == 2 || image.channels == 4 ? image.channels - 1 : image.channels;
  std::vector<std::uint8_t> out(std::size_t(image.width) * image.height, 0);
  for (std::size_t p = 0; p < out.size(); ++p)
    for (int c = 0; c < colours; ++c)
      if (image.pixels[p * image.channels + c] != 0.0f) out[p] = 1;
  return out;
}

bool can_write_gray_image(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".png" || ext == ".exr" || ext == ".tif" || ext == ".tiff";
}

namespace {

// Writes `channels` interleaved values per pixel atomically: 8-bit for .png, float otherwise.
void write_image(const fs::path& path, int width, int height, int channels,
                 const std::vector<float>& values, const std::vector<std::string>& names) {
  const bool png = lower_extension(path) == ".png";
  if (width <= 0 || height <= 0) {
    fail_file(path, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                        " is invalid (expected a positive width and height)");
  }
  const std::size_t expected =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels;
  if (values.size() != expected) {
    fail_file(path, "got " + std::to_string(values.size()) + " values for a " +
                        std::to_string(width) + "x" + std::to_string(height) + "x" +
                        std::to_string(channels) + " image (expected " + std::to_string(expected) +
                        ")");
  }
  TemporaryFile temporary(path);
  auto output = OIIO::ImageOutput::create(temporary.path().string());
  if (!output) fail_file(path, "cannot create image writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, channels,
                       png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  if (!output->open(temporary.path().string(), spec)) {
    fail_file(path, "cannot open temporary image " + temporary.path().string() + ": " +
                        output->geterror());
  }
  bool written;
  if (png) {
    const std::vector<std::uint8_t> bytes = to_8bit(values);
    written = output->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  } else {
    written = output->write_image(OIIO::TypeDesc::FLOAT, values.data());
  }
  const bool closed = output->close();
  if (!written || !closed) fail_file(path, "image write failed: " + output->geterror());
  output.reset();
  // The image libraries do not all report a short write (a full disk left zero-byte PNGs
  // renamed into place): what was written must read back as the image it should be.
  auto check = OIIO::ImageInput::open(temporary.path().string());
  std::vector<float> back(expected);
  if (!check || check->spec().width != width || check->spec().height != height ||
      check->spec().nchannels != channels ||
      !check->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, back.data()))
    fail_file(path, "image write failed: the written file does not read back (disk full?)");
  check.reset();
  temporary.commit();
}

}  // namespace

void write_gray_image(const fs::path& path, int width, int height,
                      const std::vector<float>& values) {
  if (!can_write_gray_image(path)) {
    fail_file(path, "unsupported image format '" + lower_extension(path) +
                        "' for writing (expected .png, .exr, .tif or .tiff)");
  }
  // OIIO names a lone channel "A" (alpha) by default; this is a gray image.
  write_image(path, width, height, 1, values, {"Y"});
}

void write_rgb_png(const fs::path& path, int width, int height, const std::vector<float>& rgb) {
  if (lower_extension(path) != ".png")
    fail_file(path, "colour images are written as .png; got '" + lower_extension(path) + "'");
  write_image(path, width, height, 3, rgb, {"R", "G", "B"});
}

}  // namespace copvk::io
