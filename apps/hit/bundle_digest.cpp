#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "copvk/engine/error.h"
#include "hit/bundle.h"
#include "io/input_file.h"
#include "io/sha256.h"

namespace copvk::hit {

namespace fs = std::filesystem;

namespace {

// Beyond what any reader accepts (1 GiB meshes and arrays), so only the readers' limits apply.
constexpr std::uintmax_t kMaxDigestedFile = std::uintmax_t{2} << 30;

void add_file(io::Sha256& digest, const fs::path& file, const fs::path& directory) {
  const std::vector<unsigned char> bytes =
      io::read_input_file(file, "bundle file", kMaxDigestedFile);
  // Name, NUL, length and bytes: no two different bundles feed the digest the same stream.
  const std::string name = file.lexically_relative(directory).generic_string();
  digest.update(name.data(), name.size() + 1);
  const std::uint64_t size = bytes.size();
  unsigned char length[8];
  for (int i = 0; i < 8; ++i) length[i] = static_cast<unsigned char>(size >> (8 * i));
  digest.update(length, sizeof length);
  digest.update(bytes.data(), bytes.size());
}

}  // namespace

std::string bundle_sha256(const Bundle& bundle, const std::function<void()>& poll) {
  io::Sha256 digest;
  add_file(digest, bundle.json_file, bundle.directory);
  std::set<fs::path> seen;
  for (const fs::path& file : bundle.files) {
    if (poll) poll();
    if (seen.insert(file).second) add_file(digest, file, bundle.directory);
  }
  return digest.hex();
}

}  // namespace copvk::hit
