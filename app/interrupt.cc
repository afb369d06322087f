#include "app/interrupt.h"

#include <signal.h>

#include <atomic>

namespace furrow {
namespace {

// Lock-free atomics are async-signal-safe; checked by the static_assert.
std::atomic<int> g_requested{0};
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction g_old_int;
struct sigaction g_old_term;
struct sigaction g_old_hup;

void OnSignal(int signal_number) {
  if (g_requested.exchange(1) != 0) {
    // Second signal: the user insists. Default action (terminate) re-raised.
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    sigaction(signal_number, &default_action, nullptr);
    raise(signal_number);
    return;
  }
  g_signal.store(signal_number);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  ClearInterrupt();
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a blocking write interrupted by Ctrl-C resumes instead of failing with EINTR.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_old_int);
  sigaction(SIGTERM, &action, &g_old_term);
  // A closed terminal (or an ssh session that drops) stops the run as SIGTERM does.
  sigaction(SIGHUP, &action, &g_old_hup);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  sigaction(SIGHUP, &g_old_hup, nullptr);
}

bool InterruptRequested() { return g_requested.load(std::memory_order_relaxed) != 0; }
int InterruptSignal() { return g_signal.load(); }
void RequestInterrupt() { g_requested.store(1); }
void ClearInterrupt() {
  g_requested.store(0);
  g_signal.store(0);
}

}  // namespace furrow
