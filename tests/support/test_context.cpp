#include "support/test_context.h"

#include <memory>

namespace copvk::test {
namespace {
std::unique_ptr<Context>& slot() {
  static std::unique_ptr<Context> context;
  return context;
}
}  // namespace

Context& context() {
  if (!slot()) {
    ContextOptions options;
    options.validation = true;
    slot() = std::make_unique<Context>(options);
  }
  return *slot();
}

bool context_created() { return slot() != nullptr; }
}  // namespace copvk::test
