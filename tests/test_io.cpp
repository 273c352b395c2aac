// Tests of apps/io's images and atomic text files, on small files written here into a
// temporary directory.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <zlib.h>

#include <OpenImageIO/imageio.h>

#include "copvk/engine/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "support/files.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using copvk::test::error_message;
using copvk::test::read_file;
using copvk::test::TempDir;

TEST_CASE("Images: PNG round trip is 8-bit", "[io]") {
  TempDir dir;
  const fs::path file = dir / "mask.png";
  const std::vector<float> values = {0.0f, 0.5f, 1.0f, 0.25f, -1.0f, 2.0f};
  copvk::io::write_gray_image(file, 3, 2, values);
  CHECK(dir.entries() == std::vector<std::string>{"mask.png"});  // no temporary file left
  const copvk::io::Image image = copvk::io::read_image(file);
  REQUIRE(image.width == 3);
  REQUIRE(image.height == 2);
  REQUIRE(image.channels == 1);
  REQUIRE(image.pixels.size() == 6);
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(image.pixels[i] == Approx(std::clamp(values[i], 0.0f, 1.0f)).margin(1.0 / 255));
  }
  CHECK(image.pixels[2] == 1.0f);
}

namespace {

// A PNG whose header claims width x height 8-bit grey pixels and whose data is a token: what
// a decompression bomb looks like before its pixels are read.
std::string png_header_only(std::uint32_t width, std::uint32_t height) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const auto crc = std::uint32_t(
        crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    return be32(std::uint32_t(data.size())) + body + be32(crc);
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};
  const std::string idat = {'\x78', '\x9c', '\x03', '\x00', '\x00', '\x00', '\x00', '\x01'};
  return "\x89PNG\r\n\x1a\n" + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
}

}  // namespace

TEST_CASE("Images: sizes are checked from the header, before any pixel is read", "[io][hostile]") {
  TempDir dir;
  const fs::path bomb = dir.write("bomb.png", png_header_only(30000, 30000));
  CHECK_THAT(error_message([&] {
               copvk::io::read_image(bomb, copvk::io::ImageSize{854, 480});
             }),
             Contains(bomb.string()) && Contains("is 30000x30000; expected the camera's 854x480"));
  CHECK_THAT(error_message([&] { copvk::io::read_image(bomb); }),
             Contains(bomb.string()) && Contains("at most 134217728 pixels"));
  REQUIRE(mkfifo((dir / "pipe.png").c_str(), 0600) == 0);
  CHECK_THAT(error_message([&] { copvk::io::read_image(dir / "pipe.png"); }),
             Contains("is a FIFO"));
}

TEST_CASE("Images and text: a write the disk refuses never reaches the target's name",
          "[io][hostile]") {
  // A file-size limit makes writes fail as a full disk does (EFBIG instead of ENOSPC), in a
  // child process so that the limit stays there.
  TempDir dir;
  const auto fails_in_child = [&](const std::function<void()>& write) {
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{4096, 4096};
      setrlimit(RLIMIT_FSIZE, &limit);
      try {
        write();
      } catch (const copvk::Error&) {
        _exit(0);
      }
      _exit(1);
    }
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  std::vector<float> noise(200 * 200 * 3);
  std::uint32_t state = 12345;  // xorshift: noise a PNG cannot compress below the limit
  for (float& v : noise) {
    state ^= state << 13, state ^= state >> 17, state ^= state << 5;
    v = float(state % 256) / 255.0f;
  }
  CHECK(fails_in_child([&] { copvk::io::write_rgb_png(dir / "overlay.png", 200, 200, noise); }));
  CHECK(fails_in_child(
      [&] { copvk::io::write_text_file_atomic(dir / "poses.json", std::string(10000, 'x')); }));
  CHECK(dir.entries().empty());  // neither the targets nor temporary files
  copvk::io::write_rgb_png(dir / "overlay.png", 200, 200, noise);  // without the limit: fine
  CHECK(copvk::io::read_image(dir / "overlay.png").width == 200);
}

TEST_CASE("Images: a 16-bit PNG reads as its values over 65535, byte order included", "[io]") {
  // Written by hand (PNG 1.2): one row of three 16-bit grey pixels, big-endian in the file.
  const auto chunk = [](std::string& png, const char* type, const std::string& data) {
    const auto be32 = [](std::uint32_t v) {
      return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    const std::string body = std::string(type, 4) + data;
    png += be32(std::uint32_t(data.size())) + body +
           be32(std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
  };
  const std::string row{'\0', '\x00', '\x00', '\x01', '\x02', '\xff', '\xff'};  // filter 0
  uLongf packed_size = compressBound(row.size());
  std::string packed(packed_size, '\0');
  REQUIRE(compress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                   reinterpret_cast<const Bytef*>(row.data()), row.size()) == Z_OK);
  packed.resize(packed_size);
  std::string png = "\x89PNG\r\n\x1a\n";
  chunk(png, "IHDR", std::string{0, 0, 0, 3, 0, 0, 0, 1, 16, 0, 0, 0, 0});
  chunk(png, "IDAT", packed);
  chunk(png, "IEND", "");
  TempDir dir;
  const auto image = copvk::io::read_image(dir.write("deep.png", png), copvk::io::ImageSize{3, 1});
  REQUIRE(image.channels == 1);
  CHECK(image.pixels[0] == 0.0f);
  CHECK(image.pixels[1] == Approx(0x0102 / 65535.0).epsilon(1e-6));
  CHECK(image.pixels[2] == 1.0f);
}

TEST_CASE("Images: EXR and TIFF round trips are exact 32-bit float", "[io]") {
  const std::string name = GENERATE(as<std::string>{}, "depth.exr", "depth.tif", "depth.TIFF");
  TempDir dir;
  const fs::path file = dir / name;
  const std::vector<float> values = {0.0f, 0.1f, -3.5f, 1e-7f, 12345.678f, 1.0f, 0.333333f, 7.0f};
  copvk::io::write_gray_image(file, 4, 2, values);
  CHECK(dir.entries() == std::vector<std::string>{name});
  const copvk::io::Image image = copvk::io::read_image(file);
  CHECK(image.width == 4);
  CHECK(image.height == 2);
  CHECK(image.channels == 1);
  CHECK(image.pixels == values);
}

TEST_CASE("Images: overwriting an existing file replaces it", "[io]") {
  TempDir dir;
  const fs::path file = dir / "mask.exr";
  copvk::io::write_gray_image(file, 1, 1, {1.0f});
  copvk::io::write_gray_image(file, 2, 1, {2.0f, 3.0f});
  CHECK(copvk::io::read_image(file).pixels == std::vector<float>{2.0f, 3.0f});
  CHECK(dir.entries().size() == 1);
}

TEST_CASE("Images: errors name the file", "[io]") {
  TempDir dir;
  SECTION("unsupported extension") {
    const fs::path file = dir / "mask.bmp";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 1, 1, {0.0f}); }),
               Contains(file.string()) && Contains(".png, .exr, .tif or .tiff"));
    CHECK(dir.entries().empty());
  }
  SECTION("wrong value count") {
    const fs::path file = dir / "mask.png";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 2, 2, {0.0f}); }),
               Contains(file.string()) && Contains("expected 4"));
  }
  SECTION("missing directory") {
    const fs::path file = dir / "no" / "such" / "mask.png";
    CHECK_THAT(error_message([&] { copvk::io::write_gray_image(file, 1, 1, {0.0f}); }),
               Contains(file.string()));
    CHECK(dir.entries().empty());
  }
  SECTION("reading a missing file") {
    const fs::path file = dir / "absent.png";
    CHECK_THAT(error_message([&] { copvk::io::read_image(file); }),
               Contains(file.string()) && Contains("not found"));
  }
  SECTION("reading a file that is not an image") {
    const fs::path file = dir.write("fake.png", "this is text");
    CHECK_THAT(error_message([&] { copvk::io::read_image(file); }), Contains(file.string()));
  }
}

TEST_CASE("Images: JPEG, PNG, TIFF and OpenEXR told by their first bytes, nothing else decoded",
          "[io][hostile]") {
  TempDir dir;
  // Written by OpenImageIO itself, as a user's tool would.
  const auto write = [&](const std::string& name) {
    const fs::path file = dir / name;
    auto out = OIIO::ImageOutput::create(file.string());
    REQUIRE(out);
    std::vector<unsigned char> pixels(16 * 8 * 3);
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = (i % 3 == 0) ? 200 : 0;
    REQUIRE(out->open(file.string(), OIIO::ImageSpec(16, 8, 3, OIIO::TypeDesc::UINT8)));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
    out->close();
    return file;
  };
  const auto frame = copvk::io::read_image(write("frame.jpg"), copvk::io::ImageSize{16, 8});
  CHECK(frame.channels == 3);
  CHECK(frame.pixels[0] == Approx(200 / 255.0).margin(0.03));  // lossy
  // A JPEG named .png is still read as the JPEG it is.
  fs::copy_file(dir / "frame.jpg", dir / "named.png");
  CHECK(copvk::io::read_image(dir / "named.png").width == 16);
  // A BMP or a camera-raw file never reaches a decoder, whatever it is named.
  const fs::path bmp = write("mask.bmp");
  fs::copy_file(bmp, dir / "mask-bmp.png");
  for (const fs::path& file : {bmp, dir / "mask-bmp.png"})
    CHECK_THAT(
        error_message([&] { copvk::io::read_image(file); }),
        Contains(file.string()) &&
            Contains("is not a PNG, JPEG, TIFF or OpenEXR image (judged by its first bytes)"));
}

TEST_CASE("Atomic text files", "[io]") {
  TempDir dir;
  const fs::path file = dir / "result.json";
  copvk::io::write_text_file_atomic(file, "first");
  copvk::io::write_text_file_atomic(file, "{\"second\": true}\n");
  CHECK(read_file(file) == "{\"second\": true}\n");
  CHECK(dir.entries() == std::vector<std::string>{"result.json"});

  const fs::path nowhere = dir / "missing_dir" / "result.json";
  CHECK_THAT(error_message([&] { copvk::io::write_text_file_atomic(nowhere, "x"); }),
             Contains(nowhere.string()));
}
