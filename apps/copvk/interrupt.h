#pragma once
// Ctrl-C (SIGINT) and SIGTERM set a flag that long work polls between steps: the command then
// unwinds, so temporary files are removed and nothing half-written is left, and copvk exits
// 130. A second signal ends the process at once.
#include <exception>

namespace copvk::cli {

struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};

void install_interrupt_handler();
bool interrupted();
// Throws Interrupted once a signal has arrived.
void stop_if_interrupted();

}  // namespace copvk::cli
