#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <string_view>

#define TINYGLTF_IMPLEMENTATION
#include "io/errors.h"
#include "io/gltf_file.h"
#include "io/input_file.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxGltfBytes = 1u << 30;  // a .gltf, .glb or buffer file

// Image data is never needed; accepting it unread keeps embedded textures from failing a load.
bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                  const unsigned char*, int, void*) {
  return true;
}

// Percent-decodes a URI so that "my%20texture.png" is looked up as "my texture.png".
std::string decode_uri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// tinygltf does not open external images (TINYGLTF_NO_EXTERNAL_IMAGE), so report missing ones.
void warn_missing_images(const fs::path& path, const tinygltf::Model& model,
                         std::vector<std::string>* warnings) {
  if (!warnings) return;
  for (std::size_t i = 0; i < model.images.size(); ++i) {
    const std::string& uri = model.images[i].uri;
    if (uri.empty() || uri.rfind("data:", 0) == 0) continue;
    std::error_code ec;
    if (!fs::exists(path.parent_path() / decode_uri(uri), ec)) {
      warnings->push_back(path.string() + ": image " + std::to_string(i) + " '" + uri +
                          "' not found (textures are ignored)");
    }
  }
}

// Appends tinygltf's newline-separated messages as separate warnings.
void add_loader_warnings(const fs::path& path, const std::string& text,
                         std::vector<std::string>* warnings) {
  if (!warnings) return;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (end > pos) warnings->push_back(path.string() + ": " + text.substr(pos, end - pos));
    pos = end + 1;
  }
}

// External buffers resolve, after symlinks, inside the glTF file's own folder and are regular
// files: a URI cannot name another file on the machine, nor a FIFO that would block the read.
struct BufferRoot {
  fs::path folder;  // canonical
};

// A name outside the folder "exists", so that reading it gives the clear refusal below, and
// the loader's message never tells whether a file outside the folder exists.
bool buffer_exists(const std::string& file, void* user) {
  std::error_code ec;
  return !resolves_inside(file, static_cast<const BufferRoot*>(user)->folder) ||
         fs::exists(file, ec);
}

bool read_buffer_file(std::vector<unsigned char>* out, std::string* err, const std::string& file,
                      void* user) {
  const fs::path& folder = static_cast<const BufferRoot*>(user)->folder;
  if (!resolves_inside(file, folder)) {
    if (err) *err = "outside the glTF file's folder (expected buffers beside it)";
    return false;
  }
  try {
    *out = read_input_file(file, "glTF buffer", kMaxGltfBytes);
  } catch (const Error& e) {
    if (err) *err = e.what();
    return false;
  }
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "copvk never writes glTF files";
  return false;
}

// The JSON chunk of a .glb (glTF 2.0, 4.4): after the 12-byte header, a chunk of type JSON.
std::string_view glb_json_chunk(const std::vector<unsigned char>& glb) {
  if (glb.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, 4);
  return std::string_view(reinterpret_cast<const char*>(glb.data()) + 20,
                          std::min<std::size_t>(length, glb.size() - 20));
}

std::string trim_trailing_newlines(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

}  // namespace

tinygltf::Model read_gltf_model(const std::filesystem::path& path,
                                std::vector<std::string>* warnings) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_file(path, "file not found");
  const std::vector<unsigned char> bytes = read_input_file(path, "glTF file", kMaxGltfBytes);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool binary = ext == ".glb";
  check_json_depth(
      binary ? glb_json_chunk(bytes)
             : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
      path);

  BufferRoot root{fs::weakly_canonical(fs::absolute(path), ec).parent_path()};
  if (ec) fail_file(path, "cannot resolve the glTF file's folder");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_image, nullptr);
  loader.SetFsCallbacks(
      {&buffer_exists, &tinygltf::ExpandFilePath, &read_buffer_file, &refuse_write, &root});
  tinygltf::Model model;
  std::string error, warning;
  const auto length = static_cast<unsigned int>(bytes.size());
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(),
                                                       length, root.folder.string())
                         : loader.LoadASCIIFromString(&model, &error, &warning,
                                                      reinterpret_cast<const char*>(bytes.data()),
                                                      length, root.folder.string());
  if (!ok) {
    fail_file(path, "glTF load failed: " + trim_trailing_newlines(error.empty() ? warning : error));
  }
  add_loader_warnings(path, warning, warnings);
  warn_missing_images(path, model, warnings);
  return model;
}

}  // namespace copvk::io
