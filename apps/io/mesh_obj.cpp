// Wavefront OBJ reader: vertex positions and faces only; everything else is skipped.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/errors.h"
#include "io/input_file.h"
#include "io/triangle_mesh.h"

namespace copvk::io {
namespace {

namespace fs = std::filesystem;

std::string read_whole_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_file(path, "file not found");
  const std::vector<unsigned char> bytes = read_input_file(path, "OBJ file", kMaxMeshFileBytes);
  return std::string(bytes.begin(), bytes.end());
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits one line into whitespace-separated tokens, dropping a trailing '#' comment.
void tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// std::from_chars rejects a leading '+', which some exporters write.
std::string_view skip_plus(std::string_view s) {
  return (s.size() > 1 && s[0] == '+' && s[1] != '-') ? s.substr(1) : s;
}

enum class Parse { Ok, Malformed, OutOfRange };

template <typename T>
Parse parse_number(std::string_view text, T& value) {
  text = skip_plus(text);
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) return Parse::OutOfRange;
  if (ec != std::errc() || end != text.data() + text.size()) return Parse::Malformed;
  return Parse::Ok;
}

// Keywords that carry nothing a silhouette needs; skipped without a warning.
const std::set<std::string_view> kIgnoredKeywords = {"o",  "g",  "s", "usemtl", "vn",
                                                     "vt", "vp", "l", "p"};

class ObjParser {
 public:
  ObjParser(const fs::path& path, std::vector<std::string>* warnings)
      : path_(path), warnings_(warnings) {}

  TriangleMesh parse(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
    std::vector<std::string_view> tokens;
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      ++line_;
      tokenize(text.substr(pos, end - pos), tokens);
      if (!tokens.empty()) parse_line(tokens);
      pos = end + 1;
    }
    check_face_indices();
    if (mesh_.faces.empty()) fail_file(path_, "no faces found (expected at least one 'f' line)");
    return std::move(mesh_);
  }

 private:
  void parse_line(const std::vector<std::string_view>& tokens) {
    std::string_view keyword = tokens[0];
    if (keyword == "v") {
      parse_vertex(tokens);
    } else if (keyword == "f") {
      parse_face(tokens);
    } else if (keyword == "mtllib") {
      check_material_libraries(tokens);
    } else if (!kIgnoredKeywords.count(keyword)) {
      if (warned_keywords_.insert(std::string(keyword)).second) {
        warn("ignoring unsupported '" + std::string(keyword) + "' lines");
      }
    }
  }

  void parse_vertex(const std::vector<std::string_view>& tokens) {
    // x y z, optionally followed by w or by r g b colour values, which are ignored.
    if (tokens.size() < 4) {
      fail_line(
          path_, line_,
          "vertex has " + std::to_string(tokens.size() - 1) + " coordinates (expected 'v x y z')");
    }
    if (mesh_.vertex_count() >= kMaxMeshVertices) {
      fail_line(path_, line_,
                "more than " + std::to_string(kMaxMeshVertices) +
                    " vertices (the most copvk reads; simplify the mesh first)");
    }
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      float value = 0.0f;
      Parse result = parse_number(tokens[i], value);
      if (result == Parse::Malformed) {
        fail_line(path_, line_,
                  "malformed number '" + std::string(tokens[i]) +
                      "' in vertex (expected a decimal number)");
      }
      if (i > 3) continue;
      if (result == Parse::OutOfRange || !std::isfinite(value)) {
        fail_line(path_, line_,
                  "vertex coordinate '" + std::string(tokens[i]) +
                      "' is not finite (expected a finite decimal number)");
      }
      mesh_.vertices.push_back(value);
    }
  }

  void parse_face(const std::vector<std::string_view>& tokens) {
    std::size_t corner_count = tokens.size() - 1;
    if (corner_count < 3) {
      fail_line(path_, line_,
                "face has " + std::to_string(corner_count) + " vertices (expected at least 3)");
    }
    corners_.clear();
    for (std::size_t i = 1; i < tokens.size(); ++i) corners_.push_back(parse_corner(tokens[i]));
    // Fan triangulation; OBJ polygons are meant to be planar and convex.
    for (std::size_t i = 1; i + 1 < corners_.size(); ++i) {
      if (mesh_.face_count() >= kMaxMeshFaces) {
        fail_line(path_, line_,
                  "more than " + std::to_string(kMaxMeshFaces) +
                      " triangles (the most copvk reads; simplify the mesh first)");
      }
      mesh_.faces.insert(mesh_.faces.end(), {corners_[0], corners_[i], corners_[i + 1]});
      face_lines_.push_back(line_);
    }
  }

  // Returns the 0-based vertex index of one face corner: i, i/t, i//n or i/t/n.
  std::uint32_t parse_corner(std::string_view token) {
    auto malformed = [&]() {
      fail_line(path_, line_,
                "malformed face vertex '" + std::string(token) +
                    "' (expected i, i/t, i//n or i/t/n with integer indices)");
    };
    std::string_view parts[3];
    std::size_t part_count = 0;
    std::size_t start = 0;
    while (true) {
      if (part_count == 3) malformed();
      std::size_t slash = token.find('/', start);
      parts[part_count++] = token.substr(start, slash - start);
      if (slash == std::string_view::npos) break;
      start = slash + 1;
    }
    for (std::size_t i = 1; i < part_count; ++i) {
      long long unused = 0;
      if (!parts[i].empty() && parse_number(parts[i], unused) != Parse::Ok) malformed();
    }

    long long index = 0;
    Parse result = parse_number(parts[0], index);
    if (result == Parse::Malformed) malformed();
    std::string index_text(parts[0]);
    if (index == 0 && result == Parse::Ok) {
      fail_line(path_, line_,
                "face index 0 is invalid (OBJ indices start at 1; negative ones count back "
                "from the last vertex)");
    }
    const long long defined = static_cast<long long>(mesh_.vertex_count());
    if (result == Parse::OutOfRange || index > std::numeric_limits<std::uint32_t>::max()) {
      fail_line(path_, line_,
                "face index " + index_text +
                    " is out of range (at most 2^32 - 1 vertices are "
                    "supported)");
    }
    if (index < 0) {
      // Relative indices count back from the vertices defined so far.
      if (defined + index < 0) {
        fail_line(path_, line_,
                  "face index " + index_text + " is out of range (only " + std::to_string(defined) +
                      " vertices are defined before this line)");
      }
      return static_cast<std::uint32_t>(defined + index);
    }
    // Positive indices may refer to vertices defined later; check_face_indices checks them.
    return static_cast<std::uint32_t>(index - 1);
  }

  void check_face_indices() const {
    const std::size_t vertex_count = mesh_.vertex_count();
    for (std::size_t i = 0; i < mesh_.faces.size(); ++i) {
      if (mesh_.faces[i] >= vertex_count) {
        fail_line(path_, face_lines_[i / 3],
                  "face index " + std::to_string(std::uint64_t{mesh_.faces[i]} + 1) +
                      " is out of range (the file has " + std::to_string(vertex_count) +
                      " vertices)");
      }
    }
  }

  void check_material_libraries(const std::vector<std::string_view>& tokens) {
    if (tokens.size() < 2) {
      warn("'mtllib' without a file name");
      return;
    }
    const fs::path dir = path_.parent_path();
    std::error_code ec;
    // Only names beside the OBJ are looked up, so a warning never tells whether a file
    // elsewhere on the machine exists.
    // A single name may contain spaces; otherwise each token names one library.
    std::string whole(tokens[1].data(), tokens.back().data() + tokens.back().size());
    const auto found = [&](const fs::path& name) {
      return resolves_inside(dir / name, dir) && fs::exists(dir / name, ec);
    };
    if (tokens.size() > 2 && found(whole)) return;
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      if (!found(tokens[i])) {
        warn("material library '" + std::string(tokens[i]) + "' not found (materials are ignored)");
      }
    }
  }

  void warn(const std::string& message) {
    if (warnings_)
      warnings_->push_back(path_.string() + ":" + std::to_string(line_) + ": " + message);
  }

  const fs::path& path_;
  std::vector<std::string>* warnings_;
  std::size_t line_ = 0;
  TriangleMesh mesh_;
  std::vector<std::size_t> face_lines_;  // source line of each triangle, for late errors
  std::vector<std::uint32_t> corners_;
  std::set<std::string> warned_keywords_;
};

}  // namespace

TriangleMesh load_obj(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  const std::string text = read_whole_file(path);
  return ObjParser(path, warnings).parse(text);
}

}  // namespace copvk::io
