#pragma once
#include <stdexcept>
#include <string>

namespace copvk {

// What went wrong, so that tools can map failures to exit codes.
enum class ErrorKind { InvalidInput, Device, Numerical };

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void fail_input(const std::string& message) {
  throw Error(ErrorKind::InvalidInput, message);
}
[[noreturn]] inline void fail_device(const std::string& message) {
  throw Error(ErrorKind::Device, message);
}

// Throws ErrorKind::Device naming the call when a Vulkan result is an error.
void check_vk(int result, const char* what);

}  // namespace copvk
