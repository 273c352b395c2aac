#include "number_lists.h"

#include <cmath>
#include <cstdlib>

#include "copvk/engine/error.h"

namespace copvk::cli {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& option) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(start, end - start);
    char* stop = nullptr;
    double v = std::strtod(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(v))
      fail_input(option + ": '" + item + "' is not a finite number (expected " +
                 std::to_string(count) + " comma-separated numbers)");
    values.push_back(v);
    start = end + 1;
  }
  if (values.size() != count)
    fail_input(option + ": got " + std::to_string(values.size()) + " numbers, expected " +
               std::to_string(count) + " comma-separated numbers");
  return values;
}

}  // namespace copvk::cli
