// Child processes, at most N at once: how a study prepares its beds and runs its runs in
// parallel. Each child has its stdout and stderr in a log file and its stdin on /dev/null. It
// gets a process group of its own, so that Ctrl-C on the terminal reaches the parent alone,
// which then stops each child with exactly one SIGTERM (a second signal makes `furrow run`
// give up its clean stop). The kernel sends it SIGTERM too should the parent die
// (PR_SET_PDEATHSIG), so that a killed study leaves no runs behind.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace furrow {

struct ChildTask {
  std::vector<std::string> argv;  // argv[0] is the program's path
  std::string log_path;           // stdout and stderr (truncated first)
};

struct ChildExit {
  int code = -1;      // exit status; -1 when killed by a signal or never started
  int signal = 0;     // the signal that killed it, or 0
  std::string error;  // why it could not be started ("" when it ran)
};

struct ChildCallbacks {
  std::function<void(size_t task, const ChildExit& exit)>
      on_exit;                 // in the parent, in order of exit
  std::function<bool()> stop;  // polled: true = start no more, SIGTERM the running ones
  std::function<void()> tick;  // polled about 20 times a second (progress)
};

// Runs the tasks in order, at most `slots` at once, until all have ended or stop() said so and
// the running ones have ended. Returns how many were started: tasks[0, returned).
size_t RunChildren(const std::vector<ChildTask>& tasks, int slots, const ChildCallbacks& callbacks);

// The running program's own path (/proc/self/exe), to start more of itself.
std::string SelfExecutable();

// How a child whose argv[0] is SelfExecutable() starts: with `entry` set (main() sets it to
// the program's command dispatch), the forked copy of this process calls entry(argv) and
// exits, instead of exec-ing the program again. That saves the program's start-up, paid
// once instead of per run: its shared libraries' constructors (OSMesa loads LLVM) take
// 50-80 ms a process here, a tenth of a paper run. Only while this process has one thread
// (a forked copy of a threaded process keeps one thread of it: OpenMP's pool would be
// lost); with more, or another program, the child execs as before.
using ChildEntry = int (*)(int argc, char** argv);
void SetChildEntry(ChildEntry entry);

}  // namespace furrow
