#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <iostream>

#include "shared_data.h"
#include "support/test_context.h"

namespace {
bool validation_failed = false;

// Any message from the validation layer during a test case fails the run.
struct ValidationListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testCaseEnded(const Catch::TestCaseStats& stats) override {
    if (!copvk::test::context_created()) return;
    auto messages = copvk::test::context().validation_messages();
    if (messages.empty()) return;
    validation_failed = true;
    std::cerr << "FAILED: validation layer reported " << messages.size() << " message(s) in '"
              << stats.testInfo.name << "'\n";
    copvk::test::context().clear_validation_messages();
  }
};
}  // namespace
CATCH_REGISTER_LISTENER(ValidationListener)

int main(int argc, char** argv) {
  int result = Catch::Session().run(argc, argv);
  if (validation_failed && result == 0) return 1;
  if (result == 0 && shared_data_skipped()) return kSkippedExitCode;
  return result;
}
