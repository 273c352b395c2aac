#include "io/input_file.h"

#include <algorithm>
#include <fstream>

#include "io/errors.h"

namespace copvk::io {

namespace fs = std::filesystem;

void require_regular_file(const fs::path& file, const std::string& what) {
  std::error_code ec;
  const fs::file_status s = fs::status(file, ec);
  if (ec || s.type() == fs::file_type::not_found)
    fail_file(file, "cannot open the " + what + " (file not found)");
  const char* kind = nullptr;
  switch (s.type()) {
    case fs::file_type::regular:
      return;
    case fs::file_type::directory:
      kind = "a directory";
      break;
    case fs::file_type::fifo:
      kind = "a FIFO";
      break;
    case fs::file_type::socket:
      kind = "a socket";
      break;
    case fs::file_type::block:
    case fs::file_type::character:
      kind = "a device";
      break;
    default:
      kind = "not a regular file";
  }
  fail_file(file, std::string("is ") + kind + " (expected the " + what + " as a regular file)");
}

bool resolves_inside(const fs::path& file, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) return false;
  const fs::path d = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  if (ec) return false;
  const auto [di, fi] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  // A trailing separator makes an empty last element: "/bundle/" holds "/bundle/x".
  return di == d.end() || (std::next(di) == d.end() && di->empty());
}

std::vector<unsigned char> read_input_file(const fs::path& file, const std::string& what,
                                           std::uintmax_t max_bytes) {
  require_regular_file(file, what);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) fail_file(file, "cannot read the size of the " + what);
  if (size > max_bytes)
    fail_file(file, "the " + what + " has " + std::to_string(size) + " bytes (at most " +
                        std::to_string(max_bytes) + " are accepted)");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail_file(file, "cannot open the " + what);
  std::vector<unsigned char> bytes(size);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
    fail_file(file, "cannot read the " + what);
  return bytes;
}

void check_json_depth(std::string_view json, const fs::path& file) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail_file(file, "JSON nests arrays and objects deeper than " +
                            std::to_string(kMaxJsonDepth) + " levels (at byte " +
                            std::to_string(i) + ")");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace copvk::io
