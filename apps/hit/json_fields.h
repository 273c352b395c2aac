#pragma once
// Typed reads of JSON members that record a problem (file, JSON path, what was expected and
// what was there) instead of throwing, so one pass over a document finds every problem.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hit/bundle.h"
#include "hit/problems.h"

namespace copvk::hit {

// The JSON document in `file`. Throws copvk::Error (InvalidInput) "<file>: cannot open the
// <what>" or "<file>: not valid JSON: ..." otherwise.
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

// "base[i]", a JSON path to an array element.
std::string index_path(const std::string& base, std::size_t i);

// What a JSON value is, for messages: "the string \"x\"", "an array of 12", "null".
std::string describe(const nlohmann::json& value);

// Why a 4x4 row-major matrix is not a rigid transform (rotation orthonormal within 1e-4 with
// determinant +1, last row 0 0 0 1, all finite), or nullopt when it is one.
std::optional<std::string> rigid_problem(const Matrix4& m);

class JsonFields {
 public:
  JsonFields(Problems& problems, std::filesystem::path file)
      : problems_(problems), file_(std::move(file)) {}

  const std::filesystem::path& file() const { return file_; }
  void problem(const std::string& path, const std::string& what) {
    problems_.add(file_, path, what);
  }

  // The member, or nullptr (a problem when `required`) when absent; `object` must be an object.
  const nlohmann::json* member(const nlohmann::json& object, const std::string& key,
                               const std::string& path, bool required);
  std::optional<std::string> string(const nlohmann::json& object, const std::string& key,
                                    const std::string& path, bool required = true);
  std::optional<std::int64_t> integer(const nlohmann::json& object, const std::string& key,
                                      const std::string& path, bool required = true);
  std::optional<double> number(const nlohmann::json& object, const std::string& key,
                               const std::string& path, bool required = true);
  // `count` finite numbers.
  std::optional<std::vector<double>> numbers(const nlohmann::json& value, std::size_t count,
                                             const std::string& path);
  // 16 numbers forming a rigid transform.
  std::optional<Matrix4> rigid(const nlohmann::json& value, const std::string& path);
  // Members not in `known` are listed in `warnings` (forward compatibility, typos).
  void unknown_members(const nlohmann::json& object, const std::string& path,
                       const std::vector<std::string>& known, std::vector<std::string>& warnings);

 private:
  Problems& problems_;
  std::filesystem::path file_;
};

}  // namespace copvk::hit
