// The study's progress line: its text, plain lines every 10 %, a redrawn terminal line.
#include "app/study_progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace furrow {
namespace {

using ::testing::HasSubstr;

std::string Captured(std::FILE* file, char* buffer, size_t size) {
  std::fflush(file);
  return std::string(buffer, size);
}

TEST(StudyProgressTest, TheLineSaysDoneOfTotalSkippedFailedElapsedAndEta) {
  EXPECT_EQ(StudyProgress::Line("runs", 12, 450, 3, 1, 62.0, 190.0),
            "runs 12/450 (3 skipped, 1 failed)  elapsed 1 min 02 s  ETA 3 min 10 s");
  EXPECT_EQ(StudyProgress::Line("beds", 0, 50, 0, 0, 0.0, NAN), "beds 0/50  elapsed 0 s  ETA ?");
}

TEST(StudyProgressTest, PlainLinesComeEveryTenPercentWithTheEtaOfThisSession) {
  char* buffer = nullptr;
  size_t size = 0;
  std::FILE* file = open_memstream(&buffer, &size);
  double now = 0.0;
  {
    StudyProgress progress(file, ProgressOptions::Mode::kPlain, [&] { return now; });
    // 100 runs of which 20 were done before: 80 to run at 1 s each.
    progress.Begin("runs", 100, 20);
    for (int k = 0; k < 80; ++k) {
      now += 1.0;
      progress.Done(k == 5);
      progress.Tick();
    }
    progress.End();
  }
  const std::string text = Captured(file, buffer, size);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  // The start, 30 %, 40 %, ..., 90 % (20 % was reached before), then the last line.
  ASSERT_EQ(lines.size(), 9u) << text;
  EXPECT_EQ(lines[0], "runs 20/100 (20 skipped)  elapsed 0 s  ETA ?");
  EXPECT_EQ(lines[1], "runs 30/100 (20 skipped, 1 failed)  elapsed 10 s  ETA 1 min 10 s");
  EXPECT_EQ(lines[8], "runs 100/100 (20 skipped, 1 failed)  elapsed 1 min 20 s  ETA 0 s");
  std::fclose(file);
  std::free(buffer);
}

TEST(StudyProgressTest, OnATerminalTheLineIsRedrawnAndNotesGoAboveIt) {
  char* buffer = nullptr;
  size_t size = 0;
  std::FILE* file = open_memstream(&buffer, &size);
  double now = 0.0;
  {
    StudyProgress progress(file, ProgressOptions::Mode::kTerminal, [&] { return now; });
    progress.Begin("runs", 2, 0);
    now = 1.0;
    progress.Done(false);
    progress.Note("failed: runs/case-001/seed-0001: unstable");
    now = 2.0;
    progress.Done(true);
    progress.End();
  }
  const std::string text = Captured(file, buffer, size);
  EXPECT_THAT(text, HasSubstr("\rruns 0/2  elapsed 0 s  ETA ?\033[K"));
  EXPECT_THAT(text, HasSubstr("\rruns 1/2  elapsed 1 s  ETA 1 s\033[K"));
  EXPECT_THAT(text, HasSubstr("\r\033[Kfailed: runs/case-001/seed-0001: unstable\n"));
  EXPECT_THAT(text, HasSubstr("\rruns 2/2 (1 failed)  elapsed 2 s  ETA 0 s\033[K\n"));
  std::fclose(file);
  std::free(buffer);
}

}  // namespace
}  // namespace furrow
