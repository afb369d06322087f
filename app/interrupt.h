// Ctrl-C (SIGINT), SIGTERM and SIGHUP (the terminal closed) stop a run cleanly: the handler only
// sets a flag, the run loop polls InterruptRequested() and stops at the end of a step, closes its
// files and marks the summary "interrupted" (exit code 3). A second signal while the first is
// pending gives up on the clean stop and terminates the process the default way.
#pragma once

namespace furrow {

// Installs the handlers for its lifetime and restores the previous ones when destroyed.
// Clears any pending request on construction. Not nestable across threads; one per run.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

// True once SIGINT, SIGTERM or SIGHUP arrived (or RequestInterrupt was called). Lock-free, cheap.
bool InterruptRequested();
// The signal that asked (SIGINT, SIGTERM, SIGHUP), or 0 (none, or RequestInterrupt).
int InterruptSignal();
// Asks for a clean stop from code (tests, a watchdog of the caller's).
void RequestInterrupt();
void ClearInterrupt();

}  // namespace furrow
