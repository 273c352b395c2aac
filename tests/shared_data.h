#pragma once
// The real meshes in ../shared/data (relative to the project root, the tests' working
// directory) are not part of the repository.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

inline const std::filesystem::path kSharedData = "../shared/data";

// Set when a test skipped for want of ../shared/data; test_main then exits with
// kSkippedExitCode, which ctest reports as "Skipped" (SKIP_RETURN_CODE).
inline bool& shared_data_skipped() {
  static bool skipped = false;
  return skipped;
}
inline constexpr int kSkippedExitCode = 77;

// Call at the start of each [data] test and return when false. On CI (CI=true) missing data
// fails the test; in a user's fresh clone it warns and the test counts as skipped.
inline bool shared_data_available() {
  if (std::filesystem::exists(kSharedData)) return true;
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") FAIL("../shared/data is missing");
  WARN("../shared/data is missing; skipping this test");
  shared_data_skipped() = true;
  return false;
}
