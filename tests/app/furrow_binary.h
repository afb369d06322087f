// The furrow program of this build (FURROW_BINARY), run by the command-line tests: its
// arguments passed as they are (no shell, so any byte may be in them), stdout and stderr
// together, and a bound on the wall time (the process group is killed past it).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace furrow::binary_test {

struct BinaryResult {
  int code = -1;           // the exit code; -1 when killed by a signal
  int signal = 0;          // the signal that ended it, 0 if none
  bool timed_out = false;  // killed by us past the bound
  std::string output;      // stdout and stderr
};

// `env` entries ("NAME=value") are added to the environment; `cwd` is the working folder
// ("" = this one's).
inline BinaryResult RunFurrow(const std::vector<std::string>& args, double timeout_seconds = 300,
                              const std::vector<std::string>& env = {},
                              const std::string& cwd = "") {
  BinaryResult result;
  char path[] = "/tmp/furrow_binary_output_XXXXXX";
  const int out = ::mkstemp(path);
  if (out < 0) return result;
  // Everything the child needs is made before fork(): after it, in a process with threads,
  // the child may only call what is async-signal-safe.
  std::string binary = FURROW_BINARY;
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  argv.push_back(binary.data());
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> environment = env;
  for (char** e = environ; *e; ++e) environment.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    ::setpgid(0, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execve(binary.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (done == child) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeout_seconds) {
      result.timed_out = true;
      ::kill(-child, SIGKILL);
      ::waitpid(child, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) result.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  ::lseek(out, 0, SEEK_SET);
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(out, buffer, sizeof buffer)) > 0) result.output.append(buffer, size_t(n));
  ::close(out);
  ::unlink(path);
  return result;
}

}  // namespace furrow::binary_test
