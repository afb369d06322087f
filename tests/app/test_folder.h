// What the app's file and command-line tests share: a folder of their own for each test,
// and the furrow program run through the shell.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace furrow::testing_support {

// The small, quick scene of the command-line tests (~130 grains in a 0.2 m x 0.15 m box).
inline const std::string kTiny = std::string(FURROW_TEST_DATA) + "/scenes/tiny.toml";

// A whole file's bytes; "" when it cannot be read.
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh, empty folder per test, removed after it: named after the suite, the test and
// the process, so tests run in parallel (ctest -j) never share one.
class TestFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("furrow_" + std::string(test->test_suite_name()) + "_" + test->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
};

struct ShellResult {
  int code = -1;       // the exit code; -1 when a signal ended it
  std::string output;  // stdout and stderr
};

// Runs the furrow program of this build (FURROW_BINARY) with `args`, a shell fragment
// (quotes and globs as on a command line), and `env` ("NAME=value ...") before it.
// tests/app/furrow_binary.h runs it without a shell, with any bytes and a time bound.
inline ShellResult Furrow(const std::string& args, const std::string& env = "") {
  const std::string command =
      (env.empty() ? "" : "env " + env + " ") + std::string(FURROW_BINARY) + " " + args + " 2>&1";
  ShellResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace furrow::testing_support
