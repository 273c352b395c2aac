#pragma once
// SHA-256 (OpenSSL's), fed in pieces.
#include <cstddef>
#include <memory>
#include <string>

namespace copvk::io {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t size);
  void update(const std::string& text) { update(text.data(), text.size()); }
  // The digest of everything so far as 64 lower-case hex digits; the object is spent after.
  std::string hex();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace copvk::io
