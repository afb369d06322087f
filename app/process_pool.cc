#include "app/process_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

namespace furrow {
namespace {

ChildEntry child_entry = nullptr;

// The number of threads of this process (/proc/self/status), 0 when it cannot be read.
int ThreadCount() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "Threads:") {
      int threads = 0;
      status >> threads;
      return threads;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

struct Running {
  pid_t pid = -1;
  size_t task = 0;
};

// Forks and execs one task; returns the child's pid, or -1 with *error set.
pid_t Spawn(const ChildTask& task, std::string* error) {
  const int log = ::open(task.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) {
    *error = "cannot write " + task.log_path + ": " + std::strerror(errno);
    return -1;
  }
  const int input = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  // Everything the child needs is built before fork: between fork and exec only
  // async-signal-safe calls are allowed.
  std::vector<char*> argv;
  for (const std::string& arg : task.argv) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const bool in_process =
      child_entry && !task.argv.empty() && task.argv[0] == SelfExecutable() && ThreadCount() == 1;
  // What this process has buffered would otherwise be written twice, once by the child.
  if (in_process) std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    ::sigaction(SIGINT, &default_action, nullptr);
    ::sigaction(SIGTERM, &default_action, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (input >= 0) ::dup2(input, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    if (in_process) {
      int code = 70;
      try {
        code = child_entry(int(argv.size()) - 1, argv.data());
      } catch (...) {
      }
      // _exit, not exit: the destructors and atexit handlers are the parent's too (HDF5's
      // would close files the parent has open); the child's own files are closed by now.
      std::fflush(nullptr);
      ::_exit(code);
    }
    ::execv(argv[0], argv.data());
    static const char message[] = "furrow: cannot start the child process (execv failed)\n";
    [[maybe_unused]] const ssize_t written = ::write(2, message, sizeof(message) - 1);
    ::_exit(127);
  }
  const int saved_errno = errno;
  ::close(log);
  if (input >= 0) ::close(input);
  if (pid < 0) {
    *error = std::string("cannot start a process (fork): ") + std::strerror(saved_errno);
    return -1;
  }
  ::setpgid(pid, pid);  // also here, so that it holds before the parent signals it
  return pid;
}

ChildExit ExitOf(int status) {
  ChildExit exit;
  if (WIFEXITED(status)) exit.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
  return exit;
}

}  // namespace

size_t RunChildren(const std::vector<ChildTask>& tasks, int slots,
                   const ChildCallbacks& callbacks) {
  const size_t limit = static_cast<size_t>(std::max(1, slots));
  std::vector<Running> running;
  size_t next = 0;
  bool stopping = false;
  constexpr auto kPoll = std::chrono::milliseconds(20);
  while (true) {
    if (!stopping && callbacks.stop && callbacks.stop()) {
      stopping = true;
      for (const Running& r : running) ::kill(r.pid, SIGTERM);
    }
    while (!stopping && next < tasks.size() && running.size() < limit) {
      std::string error;
      const pid_t pid = Spawn(tasks[next], &error);
      if (pid < 0) {
        ChildExit exit;
        exit.error = error;
        if (callbacks.on_exit) callbacks.on_exit(next, exit);
      } else {
        running.push_back({pid, next});
      }
      ++next;
    }
    if (running.empty() && (stopping || next >= tasks.size())) break;
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t result = ::waitpid(it->pid, &status, WNOHANG);
      if (result == 0 || (result < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      ChildExit exit = result == it->pid ? ExitOf(status) : ChildExit{};
      if (result < 0) exit.error = std::string("lost the child process: ") + std::strerror(errno);
      const size_t task = it->task;
      it = running.erase(it);
      reaped = true;
      if (callbacks.on_exit) callbacks.on_exit(task, exit);
    }
    if (callbacks.tick) callbacks.tick();
    if (!reaped) std::this_thread::sleep_for(kPoll);
  }
  return next;
}

void SetChildEntry(ChildEntry entry) { child_entry = entry; }

std::string SelfExecutable() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string("/proc/self/exe") : self.string();
}

}  // namespace furrow
