#include "app/force_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "app/force_log.h"
#include "engine/errors.h"
#include "tests/app/generated_docs.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

class ForceCsvTest : public testing_support::TestFolder {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
};

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

ForceCsvHeader TestHeader() {
  ForceCsvHeader header;
  header.scene_name = "paper_A30_V0.02";
  header.seed = 17;
  header.version = "0.1.0";
  header.extra_lines = {"plate angle 30 deg, speed 0.02 m/s"};
  return header;
}

// Doubles whose shortest text is long or unusual.
std::vector<ForceLogRow> TrickyRows() {
  std::vector<ForceLogRow> rows = {
      {-0.1, 0.0, 0.1, -0.2, 1.0 / 3.0, 0.0, 0, 0},
      {0.0, 1e-310, 12.345678901234567, 2.0 / 3.0, 1e300, 0.05, 123, 4567},
      {6.2e-5, -0.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(), 5e-324,
       0.25, int64_t{1} << 40, int64_t{1} << 50},
  };
  rows[0].edge_drag = 0.1 / 3.0;
  rows[0].balance_error = -2e-17;
  rows[2].edge_lift = -1e-310;
  rows[2].balance_error = -1e-300;
  return rows;
}

TEST_F(ForceCsvTest, HeaderCommentsGiveUnitsSignsAndProvenance) {
  const std::string path = Path("forces.csv");
  ForceCsv::Create(path, TestHeader()).Close();
  std::vector<std::string> lines = Lines(path);
  ASSERT_GE(lines.size(), 2u);
  // Every line before the header row is a comment.
  size_t header_index = 0;
  while (header_index < lines.size() && lines[header_index].rfind('#', 0) == 0) ++header_index;
  ASSERT_LT(header_index, lines.size());
  EXPECT_EQ(lines[header_index],
            "time_s,plate_x_m,drag_N_per_m,lift_N_per_m,edge_drag_N_per_m,edge_lift_N_per_m,"
            "kinetic_energy_J_per_m,max_overlap_ratio,contacts,step,plate_work_J_per_m,"
            "potential_energy_J_per_m,elastic_energy_J_per_m,dissipated_normal_J_per_m,"
            "dissipated_tangential_J_per_m,dissipated_sliding_J_per_m,dissipated_drag_J_per_m,"
            "balance_error_J_per_m");
  EXPECT_EQ(header_index + 1, lines.size()) << "no rows yet";
  std::string comments;
  for (size_t k = 0; k < header_index; ++k) comments += lines[k] + "\n";
  EXPECT_THAT(comments, HasSubstr("# scene: paper_A30_V0.02\n"));
  EXPECT_THAT(comments, HasSubstr("# seed: 17\n"));
  EXPECT_THAT(comments, HasSubstr("# version: 0.1.0\n"));
  // The one sign convention, and every column's unit and meaning (app/force_log.h).
  EXPECT_THAT(comments, HasSubstr(std::string("# ") + kSignConvention + "\n"));
  EXPECT_THAT(comments, HasSubstr("opposing its motion"));
  EXPECT_THAT(comments, HasSubstr("positive up"));
  EXPECT_THAT(comments, HasSubstr("negative during the relaxation"));
  for (const ForceLogColumn& c : ForceLogColumns()) {
    EXPECT_THAT(comments, HasSubstr(std::string("# ") + c.csv + " [" + c.unit + "]: " + c.meaning));
  }
  EXPECT_THAT(comments, HasSubstr("# plate angle 30 deg, speed 0.02 m/s\n"));
}

TEST_F(ForceCsvTest, ValuesParseBackToTheSameBits) {
  const std::string path = Path("forces.csv");
  const std::vector<ForceLogRow> rows = TrickyRows();
  {
    ForceCsv csv = ForceCsv::Create(path, TestHeader());
    for (const ForceLogRow& row : rows) csv.Append(row);
  }
  // Our reader.
  std::vector<ForceLogRow> back = ForceCsv::Read(path);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].time, rows[k].time);
    EXPECT_EQ(back[k].plate_x, rows[k].plate_x);
    EXPECT_EQ(std::signbit(back[k].plate_x), std::signbit(rows[k].plate_x));
    EXPECT_EQ(back[k].drag, rows[k].drag);
    EXPECT_EQ(back[k].lift, rows[k].lift);
    EXPECT_EQ(back[k].kinetic_energy, rows[k].kinetic_energy);
    EXPECT_EQ(back[k].max_overlap_ratio, rows[k].max_overlap_ratio);
    EXPECT_EQ(back[k].contacts, rows[k].contacts);
    EXPECT_EQ(back[k].step, rows[k].step);
    EXPECT_EQ(back[k].edge_drag, rows[k].edge_drag);
    EXPECT_EQ(back[k].balance_error, rows[k].balance_error);
  }
  // An independent reader (strtod, as a spreadsheet or numpy would), on the last data line.
  std::vector<std::string> lines = Lines(path);
  std::stringstream last(lines.back());
  std::vector<double> values;
  for (std::string cell; std::getline(last, cell, ',');)
    values.push_back(std::strtod(cell.c_str(), nullptr));
  ASSERT_EQ(values.size(), ForceLogColumns().size());
  EXPECT_EQ(values[2], std::numeric_limits<double>::max());
  EXPECT_EQ(values[3], std::numeric_limits<double>::min());
  EXPECT_EQ(values[6], 5e-324);                                 // kinetic_energy_J_per_m
  EXPECT_EQ(values[9], static_cast<double>(int64_t{1} << 50));  // step
  EXPECT_EQ(values[17], -1e-300);                               // balance_error_J_per_m
}

TEST_F(ForceCsvTest, RowsReachTheFileBeforeClose) {
  const std::string path = Path("forces.csv");
  ForceCsv csv = ForceCsv::Create(path, TestHeader());
  csv.Append(TrickyRows()[1]);
  // Still open: a run killed now must not lose the row.
  std::vector<std::string> lines = Lines(path);
  EXPECT_EQ(lines.back(), FormatForceCsvRow(TrickyRows()[1]));
  EXPECT_EQ(lines.back(),
            "0,1e-310,12.345678901234567,0.6666666666666666,0,0,1e+300,0.05,123,4567,"
            "0,0,0,0,0,0,0,0");
}

TEST_F(ForceCsvTest, MalformedRowNamesTheLine) {
  const std::string path = Path("forces.csv");
  {
    std::ofstream out(path);
    const std::string good = FormatForceCsvRow(ForceLogRow{});
    std::string bad = good;
    bad[2] = 'x';
    out << "# comment\n" << ForceCsvHeaderRow() << "\n" << good << "\n" << bad << "\n";
  }
  try {
    ForceCsv::Read(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":4:"));
  }
  {
    std::ofstream out(path);
    out << ForceCsvHeaderRow() << "\n" << FormatForceCsvRow(ForceLogRow{}) << ",\n";
  }
  EXPECT_THROW(ForceCsv::Read(path), IoError) << "a trailing ninth field";
}

TEST_F(ForceCsvTest, CannotCreateNamesThePath) {
  const std::string path = Path("missing/forces.csv");
  try {
    ForceCsv::Create(path, TestHeader());
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), StartsWith(path + ": cannot create"));
  }
}

TEST_F(ForceCsvTest, DiskFullIsAnError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_THROW(
      {
        ForceCsv csv = ForceCsv::Create("/dev/full", TestHeader());
        csv.Append(TrickyRows()[0]);
        csv.Close();
      },
      IoError);
}

// The README's table of the columns is made from the same column table as the files.
TEST(ForceLogDocs, ReadmeTableIsGenerated) {
  testing::ExpectGeneratedSection(std::string(FURROW_SOURCE_DIR) + "/README.md", "force-log",
                                  "ForceLogMarkdown", ForceLogMarkdown());
}

// Issue 1: a write that fails part-way (a full disk; here a file-size limit, which fails
// writes the same way) leaves the file ending with its last whole row, and says why.
TEST_F(ForceCsvTest, AFailedWriteNeverCutsARow) {
  const std::string path = Path("limited.csv");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing us
    struct rlimit limit {};
    limit.rlim_cur = limit.rlim_max = 5000;  // the header and a few dozen rows
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      ForceCsv csv = ForceCsv::Create(path, TestHeader());
      for (int k = 0; k < 100000; ++k) csv.Append(TrickyRows()[k % 3]);
    } catch (const IoError& e) {
      code = std::string(e.what()).find(path + ": cannot write") == 0 ? 0 : 2;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "1: no error, 2: an error not naming the path";
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the file ends mid-row";
  const std::vector<ForceLogRow> rows = ForceCsv::Read(path);  // every row parses
  EXPECT_GT(rows.size(), 10u);
}

}  // namespace
}  // namespace furrow
