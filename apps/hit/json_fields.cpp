#include "hit/json_fields.h"

#include <cmath>
#include <limits>
#include <string_view>
#include <vector>

#include "copvk/engine/error.h"
#include "io/input_file.h"

namespace copvk::hit {

using nlohmann::json;

constexpr std::uintmax_t kMaxJsonBytes = std::uintmax_t(256) << 20;

json read_json_file(const std::filesystem::path& file, const std::string& what) {
  const std::vector<unsigned char> bytes = io::read_input_file(file, what, kMaxJsonBytes);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  io::check_json_depth(text, file);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // nlohmann's message quotes what it last read, which can be the whole of a long token:
    // the position is kept, the file's contents are not.
    std::string message = e.what();
    if (const auto quoted = message.find("; last read: "); quoted != std::string::npos)
      message.erase(quoted);
    if (const auto overflow = message.find("number overflow"); overflow != std::string::npos)
      message = message.substr(0, overflow) + "a number beyond the range of a double";
    fail_input(file.string() + ": not valid JSON: " + message);
  }
}

std::string index_path(const std::string& base, std::size_t i) {
  std::string path = base;
  path += '[';
  path += std::to_string(i);
  path += ']';
  return path;
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::string: {
      std::string s = value.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "the string \"" + s + "\"";
    }
    case json::value_t::array:
      return "an array of " + std::to_string(value.size());
    case json::value_t::object:
      return "an object";
    default:
      return "the number " + value.dump();
  }
}

std::optional<std::string> rigid_problem(const Matrix4& m) {
  for (double x : m)
    if (!std::isfinite(x)) return "not all finite";
  // The renderer works in float: 1e300 would become infinity there.
  for (double x : m)
    if (std::abs(x) > std::numeric_limits<float>::max()) return "a number beyond a float's range";
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1) return "last row is not 0 0 0 1";
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += m[4 * i + k] * m[4 * j + k];
      worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
    }
  if (worst > 1e-4)
    return "rotation block is not orthonormal (R R^T deviates from I by " + std::to_string(worst) +
           ", more than 1e-4)";
  const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                     m[2] * (m[4] * m[9] - m[5] * m[8]);
  if (det < 0) return "rotation block is a reflection (determinant -1)";
  return std::nullopt;
}

const json* JsonFields::member(const json& object, const std::string& key, const std::string& path,
                               bool required) {
  const std::string at = path.empty() ? key : path + "." + key;
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) problem(at, "missing");
    return nullptr;
  }
  return &*it;
}

std::optional<std::string> JsonFields::string(const json& object, const std::string& key,
                                              const std::string& path, bool required) {
  const json* v = member(object, key, path, required);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    problem(path.empty() ? key : path + "." + key, "expected a string, got " + describe(*v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<std::int64_t> JsonFields::integer(const json& object, const std::string& key,
                                                const std::string& path, bool required) {
  const json* v = member(object, key, path, required);
  if (!v) return std::nullopt;
  // nlohmann keeps integers from 2^63 to 2^64 - 1 as unsigned; read as int64 they would wrap
  // to negative numbers.
  if (v->is_number_unsigned() &&
      v->get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max())) {
    problem(path.empty() ? key : path + "." + key,
            "expected an integer below 2^63, got " + v->dump());
    return std::nullopt;
  }
  if (v->is_number_integer()) return v->get<std::int64_t>();
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) return std::int64_t(d);
  }
  problem(path.empty() ? key : path + "." + key, "expected an integer, got " + describe(*v));
  return std::nullopt;
}

std::optional<double> JsonFields::number(const json& object, const std::string& key,
                                         const std::string& path, bool required) {
  const json* v = member(object, key, path, required);
  if (!v) return std::nullopt;
  if (!v->is_number() || !std::isfinite(v->get<double>())) {
    problem(path.empty() ? key : path + "." + key, "expected a finite number, got " + describe(*v));
    return std::nullopt;
  }
  return v->get<double>();
}

std::optional<std::vector<double>> JsonFields::numbers(const json& value, std::size_t count,
                                                       const std::string& path) {
  if (!value.is_array() || value.size() != count) {
    problem(path, "expected " + std::to_string(count) + " numbers, got " + describe(value));
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) {
      problem(path + "[" + std::to_string(i) + "]",
              "expected a finite number, got " + describe(value[i]));
      return std::nullopt;
    }
    out.push_back(value[i].get<double>());
  }
  return out;
}

std::optional<Matrix4> JsonFields::rigid(const json& value, const std::string& path) {
  const auto v = numbers(value, 16, path);
  if (!v) return std::nullopt;
  Matrix4 m;
  std::copy(v->begin(), v->end(), m.begin());
  if (const auto why = rigid_problem(m)) {
    problem(path, "expected a rigid transform (16 numbers, row-major 4x4): " + *why);
    return std::nullopt;
  }
  return m;
}

void JsonFields::unknown_members(const json& object, const std::string& path,
                                 const std::vector<std::string>& known,
                                 std::vector<std::string>& warnings) {
  if (!object.is_object()) return;
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end())
      warnings.push_back(file_.string() + ": " + (path.empty() ? key : path + "." + key) +
                         ": unknown member, ignored");
  }
}

}  // namespace copvk::hit
