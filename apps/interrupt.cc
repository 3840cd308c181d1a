#include "apps/interrupt.h"

#include <signal.h>

#include <atomic>

namespace {

// Lock-free, hence usable from a signal handler (C++17 [support.signal]).
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void OnSignal(int sig) {
  if (g_signal.exchange(sig) != 0) {
    // The second one: the default action (termination by the signal) without waiting.
    signal(sig, SIG_DFL);
    raise(sig);
  }
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // file writes in progress are not cut short by EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool Interrupted() { return g_signal.load(std::memory_order_relaxed) != 0; }
