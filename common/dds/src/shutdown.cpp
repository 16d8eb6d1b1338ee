#include "flexmdo/dds/shutdown.hpp"

#include <sys/prctl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>

namespace flexmdo::dds {

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal-safe flag needs a lock-free atomic");
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // Started by a test's or benchmark's ChildProcess, which names itself in
  // FLEXMDO_STOP_WITH_PARENT: SIGTERM when that parent dies, however it
  // dies, so a crashed test leaves no service behind. Only the direct child
  // takes it (a grandchild's parent is another process).
  if (const char* parent = std::getenv("FLEXMDO_STOP_WITH_PARENT")) {
    if (std::to_string(getppid()) == parent) prctl(PR_SET_PDEATHSIG, SIGTERM);
  }
}

bool shutdown_requested() { return g_stop.load(); }
void request_shutdown() { g_stop.store(true); }

}  // namespace flexmdo::dds
