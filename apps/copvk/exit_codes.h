#pragma once
// The exit codes of every copvk command (docs/format.md, "Exit codes").
#include <exception>
#include <string>
#include <utility>

#include "copvk/engine/error.h"

namespace copvk::cli {

constexpr int kExitInternal = 1, kExitInvalidInput = 2, kExitDevice = 3, kExitNumerical = 4,
              kExitOutOfMemory = 5, kExitBatchIncomplete = 6, kExitInterrupted = 130;

// Thrown by `copvk batch` when some of its bundles did not finish; main exits with
// kExitBatchIncomplete after printing what().
class BatchIncomplete : public std::exception {
 public:
  explicit BatchIncomplete(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

inline int exit_code(const Error& e) {
  switch (e.kind()) {
    case ErrorKind::InvalidInput:
      return kExitInvalidInput;
    case ErrorKind::Device:
      return kExitDevice;
    case ErrorKind::Numerical:
      return kExitNumerical;
  }
  return kExitInternal;
}

}  // namespace copvk::cli
