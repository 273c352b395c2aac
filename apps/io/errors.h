#pragma once
// Error helpers for the I/O library. Every message names the file, and the line where there is
// one, so that a user can go straight to the problem.
#include <cstddef>
#include <filesystem>
#include <string>

#include "copvk/engine/error.h"

namespace copvk::io {

// Throws InvalidInput as "<file>: <what>".
[[noreturn]] inline void fail_file(const std::filesystem::path& file, const std::string& what) {
  fail_input(file.string() + ": " + what);
}

// Throws InvalidInput as "<file>:<line>: <what>" (line counts from 1).
[[noreturn]] inline void fail_line(const std::filesystem::path& file, std::size_t line,
                                   const std::string& what) {
  fail_input(file.string() + ":" + std::to_string(line) + ": " + what);
}

}  // namespace copvk::io
