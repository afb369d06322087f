#include "app/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace furrow {
namespace {

// Captures what the reporter prints through a memory stream.
class Capture {
 public:
  Capture() : file_(open_memstream(&buffer_, &size_)) {}
  ~Capture() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  std::FILE* file() { return file_; }
  std::string Text() {
    std::fflush(file_);
    return std::string(buffer_, size_);
  }
  std::vector<std::string> Lines() {
    std::vector<std::string> lines;
    std::stringstream in(Text());
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  std::FILE* file_;
};

TEST(ProgressReporter, PlainLineFormat) {
  EXPECT_EQ(ProgressReporter::PlainLine("plowing", 0.4, 0.4, 12.0, 18.0),
            "plowing  40% t=0.400000 s  elapsed 12 s  ETA 18 s");
  EXPECT_EQ(ProgressReporter::PlainLine("settling", 1.0, 2.5, 75.0, 0.0),
            "settling 100% t=2.500000 s  elapsed 1 min 15 s  ETA 0 s");
  EXPECT_EQ(ProgressReporter::PlainLine("relaxing", 0.0, -0.124, 3725.0, NAN),
            "relaxing   0% t=-0.124000 s  elapsed 1 h 02 min  ETA ?");
}

TEST(ProgressReporter, PlainModePrintsEveryTenPercent) {
  Capture capture;
  double now = 0.0;
  ProgressOptions options;
  options.mode = ProgressOptions::Mode::kPlain;
  options.clock = [&] { return now; };
  ProgressReporter progress(capture.file(), options);
  // 1000 steps at 1 ms of wall time each: 1 s in all, far below the 10 s time trigger.
  progress.BeginPhase("plowing", 1000);
  for (int64_t step = 1; step <= 1000; ++step) {
    now += 1e-3;
    progress.Update(step, step * 1e-4);
  }
  progress.EndPhase(1000, 0.1);
  std::vector<std::string> lines = capture.Lines();
  // 10 %, 20 %, ..., 100 % from Update (each at the first check past the mark), then the final.
  ASSERT_GE(lines.size(), 10u);
  ASSERT_LE(lines.size(), 11u);
  const std::regex format(R"(plowing +\d+% t=-?\d+\.\d{6} s  elapsed \d+ s  ETA (\d+ s|\?))");
  int previous = -1;
  for (const std::string& line : lines) {
    EXPECT_TRUE(std::regex_match(line, format)) << line;
    const int percent = std::stoi(line.substr(std::string("plowing").size()));
    EXPECT_GT(percent, previous) << "percent rises line by line";
    previous = percent;
  }
  EXPECT_EQ(lines.back(), "plowing 100% t=0.100000 s  elapsed 1 s  ETA 0 s");
  EXPECT_EQ(capture.Text().find('\r'), std::string::npos) << "no carriage returns in a log";
}

TEST(ProgressReporter, PlainModePrintsEveryTenSecondsWhenSlow) {
  Capture capture;
  double now = 0.0;
  ProgressOptions options;
  options.mode = ProgressOptions::Mode::kPlain;
  options.clock = [&] { return now; };
  ProgressReporter progress(capture.file(), options);
  // 1 s of wall time per step, 100 steps: 10 % is 10 s, so both triggers fire about together;
  // make 10 % rarer (1000 steps = 100 s per 10 %) to see the time trigger alone.
  progress.BeginPhase("settling", 10000);
  for (int64_t step = 1; step <= 300; ++step) {
    now += 1.0;
    progress.Update(step, step * 1e-3);
  }
  // 300 s at one line per 10 s: 30 lines (3 % progress never reaches the 10 % mark).
  std::vector<std::string> lines = capture.Lines();
  EXPECT_GE(lines.size(), 29u);
  EXPECT_LE(lines.size(), 31u);
  EXPECT_THAT(lines.front(), ::testing::StartsWith("settling   0% t=0.010000 s  elapsed 10 s"));
}

TEST(ProgressReporter, TerminalModeRedrawsOneLine) {
  Capture capture;
  double now = 0.0;
  ProgressOptions options;
  options.mode = ProgressOptions::Mode::kTerminal;
  options.bar_width = 10;
  options.clock = [&] { return now; };
  {
    ProgressReporter progress(capture.file(), options);
    progress.BeginPhase("relaxing", 100);
    for (int64_t step = 1; step <= 50; ++step) {
      now += 0.001;
      progress.Update(step, -0.1 + step * 1e-3);
    }
    const std::string text = capture.Text();
    EXPECT_EQ(text.find('\n'), std::string::npos) << "redrawn in place, no new lines";
    EXPECT_NE(text.find('\r'), std::string::npos);
    EXPECT_NE(text.find("relaxing"), std::string::npos);
    progress.EndPhase(100, 0.0);
  }
  const std::string text = capture.Text();
  EXPECT_THAT(text, ::testing::EndsWith("\r[##########] relaxing 100% t=0.000000 s  elapsed 0 s  "
                                        "ETA 0 s\033[K\n"));
}

TEST(ProgressReporter, UpdateReadsTheClockRarely) {
  Capture capture;
  int64_t clock_reads = 0;
  double now = 0.0;
  ProgressOptions options;
  options.mode = ProgressOptions::Mode::kPlain;
  // 10 million steps per second: a check every ~1e6 steps keeps to ~10 clock reads a second.
  options.clock = [&] {
    ++clock_reads;
    return now;
  };
  ProgressReporter progress(capture.file(), options);
  progress.BeginPhase("plowing", 10'000'000);
  for (int64_t step = 1; step <= 10'000'000; ++step) {
    now += 1e-7;
    progress.Update(step, 0.0);
  }
  // 1 s of wall time: ~10 checks plus the few while the interval adapts from 1 step.
  EXPECT_LE(clock_reads, 40);
  EXPECT_GE(clock_reads, 5);
}

TEST(ProgressReporter, SilentModePrintsNothing) {
  Capture capture;
  ProgressOptions options;
  options.mode = ProgressOptions::Mode::kSilent;
  ProgressReporter progress(capture.file(), options);
  progress.BeginPhase("plowing", 10);
  for (int64_t step = 1; step <= 10; ++step) progress.Update(step, 0.0);
  progress.EndPhase(10, 0.0);
  EXPECT_EQ(capture.Text(), "");
}

}  // namespace
}  // namespace furrow
