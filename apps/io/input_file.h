#pragma once
// How copvk reads a file it was given (docs/format.md, "Untrusted input"): only regular files
// are opened, so a FIFO or a device named as input cannot block or feed a read forever; sizes
// are checked before memory is allocated; JSON is checked for nesting before a recursive
// parser sees it. Every failure is InvalidInput naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace copvk::io {

// Arrays and objects nested deeper than this are refused (hit.json needs 4, glTF 6).
inline constexpr std::size_t kMaxJsonDepth = 128;

// Throws unless `file` (after symlinks) is a regular file: "is a directory", "is a FIFO", ...
void require_regular_file(const std::filesystem::path& file, const std::string& what);

// Whether `file`, after symlinks, lies inside `folder` (after symlinks). A file that does not
// exist is judged by where its name would resolve.
bool resolves_inside(const std::filesystem::path& file, const std::filesystem::path& folder);

// The whole of a regular file of at most `max_bytes`.
std::vector<unsigned char> read_input_file(const std::filesystem::path& file,
                                           const std::string& what, std::uintmax_t max_bytes);

// Throws where `json` nests arrays and objects deeper than kMaxJsonDepth (strings skipped; the
// text need not be valid JSON otherwise).
void check_json_depth(std::string_view json, const std::filesystem::path& file);

}  // namespace copvk::io
