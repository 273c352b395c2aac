#include "report/thumbnail.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include "io/image_io.h"

namespace copvk::report {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string png_thumbnail_data_uri(const fs::path& png, int max_width) {
  const io::Image image = io::read_image(png);
  const int factor = std::max(1, (image.width + max_width - 1) / max_width);
  const int w = std::max(1, image.width / factor), h = std::max(1, image.height / factor);
  std::vector<float> rgb(std::size_t(w) * h * 3, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        float sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx) {
            const std::size_t p = std::size_t(y * factor + dy) * image.width + (x * factor + dx);
            sum += image.pixels[p * image.channels + std::min(c, image.channels - 1)];
          }
        rgb[(std::size_t(y) * w + x) * 3 + c] = sum / float(factor * factor);
      }
  // io writes PNGs to files only: through a private temporary one.
  const fs::path temporary =
      fs::temp_directory_path() / ("copvk-thumb-" + std::to_string(::getpid()) + ".png");
  io::write_rgb_png(temporary, w, h, rgb);
  std::ifstream in(temporary, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::error_code ec;
  fs::remove(temporary, ec);
  return "data:image/png;base64," + base64(bytes);
}

}  // namespace copvk::report
