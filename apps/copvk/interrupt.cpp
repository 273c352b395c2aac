#include "interrupt.h"

#include <atomic>
#include <csignal>

namespace copvk::cli {
namespace {

std::atomic<bool> signalled{false};

extern "C" void on_signal(int signal) {
  signalled.store(true);
  std::signal(signal, SIG_DFL);
}

}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() { return signalled.load(); }

void stop_if_interrupted() {
  if (interrupted()) throw Interrupted();
}

}  // namespace copvk::cli
