#pragma once
#include <string>
#include <vector>

namespace copvk::cli {
// Parses `count` comma-separated finite numbers; the error names the option and what it expects.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& option);
}  // namespace copvk::cli
