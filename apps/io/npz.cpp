#include "io/npz.h"

#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string_view>

#include "io/errors.h"
#include "io/input_file.h"
#include "io/npy.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kEndOfDirectory = 0x06054b50, kDirectoryEntry = 0x02014b50,
                        kLocalHeader = 0x04034b50;
// Deflate cannot expand by more than about 1032 to 1: a member claiming more is refused before
// its output is allocated.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

class Bytes {
 public:
  Bytes(const std::string& data, const fs::path& path) : data_(data), path_(path) {}
  std::uint64_t u(std::size_t at, int size) const {
    // Written so that no sum can wrap: a zip64 offset near 2^64 fails here.
    if (at > data_.size() || std::size_t(size) > data_.size() - at)
      fail_file(path_, "the .npz (zip) file is truncated");
    std::uint64_t v = 0;
    for (int i = size - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(data_[at + i]);
    return v;
  }
  std::size_t size() const { return data_.size(); }
  std::string_view view(std::size_t at, std::size_t n) const {
    if (at > data_.size() || n > data_.size() - at)
      fail_file(path_, "the .npz (zip) file is truncated");
    return std::string_view(data_).substr(at, n);
  }

 private:
  const std::string& data_;
  const fs::path& path_;
};

std::string inflate_raw(std::string_view in, std::size_t out_size, const fs::path& path,
                        const std::string& member) {
  std::string out(out_size, '\0');
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) fail_file(path, "zlib failed to start");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const std::size_t produced = z.total_out;
  inflateEnd(&z);
  if (rc != Z_STREAM_END || produced != out_size)
    fail_file(path, "member " + member + " does not inflate to its stated size (corrupt file?)");
  return out;
}

}  // namespace

std::map<std::string, NpyArray> read_npz(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_file(path, "cannot open the .npz file (file not found)");
  const std::vector<unsigned char> raw = read_input_file(path, ".npz archive", kMaxNpyBytes);
  const std::string data(raw.begin(), raw.end());
  const Bytes b(data, path);
  if (data.size() < 22 || b.u(0, 4) != kLocalHeader)
    fail_file(path, "not an .npz file (not a zip archive)");
  std::size_t eocd = std::string::npos;
  for (std::size_t at = data.size() - 22 + 1; at-- > 0 && data.size() - at <= 22 + 65535;)
    if (b.u(at, 4) == kEndOfDirectory) {
      eocd = at;
      break;
    }
  if (eocd == std::string::npos) fail_file(path, "the zip archive has no central directory");
  const std::size_t entries = b.u(eocd + 10, 2);
  std::size_t at = b.u(eocd + 16, 4);
  std::map<std::string, NpyArray> out;
  for (std::size_t e = 0; e < entries; ++e) {
    if (b.u(at, 4) != kDirectoryEntry) fail_file(path, "the zip central directory is corrupt");
    const std::uint64_t method = b.u(at + 10, 2);
    std::uint64_t packed = b.u(at + 20, 4), size = b.u(at + 24, 4), local = b.u(at + 42, 4);
    const std::size_t name_len = b.u(at + 28, 2), extra_len = b.u(at + 30, 2),
                      comment_len = b.u(at + 32, 2);
    const std::string name(b.view(at + 46, name_len));
    // Zip64: the fields that overflowed, in this order, in extra block 0x0001.
    for (std::size_t x = at + 46 + name_len; x + 4 <= at + 46 + name_len + extra_len;) {
      const std::size_t id = b.u(x, 2), len = b.u(x + 2, 2);
      if (id == 1) {
        std::size_t f = x + 4;
        const auto field = [&](std::uint64_t& value) {
          if (value != 0xffffffff) return;
          if (f + 8 > x + 4 + len)
            fail_file(path, "member " + name + ": its zip64 block lacks a field it needs");
          value = b.u(f, 8);
          f += 8;
        };
        field(size);
        field(packed);
        field(local);
      }
      x += 4 + len;
    }
    at += 46 + name_len + extra_len + comment_len;
    if (b.u(local, 4) != kLocalHeader) fail_file(path, "member " + name + " has no local header");
    const std::size_t start = local + 30 + b.u(local + 26, 2) + b.u(local + 28, 2);
    const std::string_view stored = b.view(start, packed);
    std::string bytes;
    if (method == 0)
      bytes = std::string(stored);
    else if (method == 8 && (size > kMaxNpyBytes || size > kMaxDeflateRatio * packed + 1024))
      fail_file(path, "member " + name + " claims to inflate to " + std::to_string(size) +
                          " bytes from " + std::to_string(packed) + " (at most " +
                          std::to_string(kMaxNpyBytes) + ", and deflate's ratio of " +
                          std::to_string(kMaxDeflateRatio) + " to 1)");
    else if (method == 8)
      bytes = inflate_raw(stored, size, path, name);
    else
      fail_file(path, "member " + name + " uses zip method " + std::to_string(method) +
                          "; expected stored (0) or deflate (8)");
    std::string key = name;
    if (key.size() > 4 && key.compare(key.size() - 4, 4, ".npy") == 0) key.resize(key.size() - 4);
    out[key] = parse_npy(bytes, path.string() + ":" + name);
  }
  return out;
}

}  // namespace copvk::io
