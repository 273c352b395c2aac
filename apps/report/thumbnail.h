#pragma once
// An overlay as a small PNG inside the page (a data: URI), so the report opens from disk alone
// and stays small: averaged down to at most `max_width` pixels across.
#include <filesystem>
#include <string>

namespace copvk::report {

std::string png_thumbnail_data_uri(const std::filesystem::path& png, int max_width);

std::string base64(const std::string& bytes);

}  // namespace copvk::report
