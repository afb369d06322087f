// `furrow report` end to end, through the furrow binary: a real study of the tiny scene
// (tests/data/studies/report.toml, 8 short runs) and the report written from it; bad
// input refused with exit 2 and a message that says what to give.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "app/report_load.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::Furrow;

using testing_support::ReadText;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class ReportCommand : public testing_support::TestFolder {
 protected:
  // A private bed cache, found by the runs through $XDG_CACHE_HOME.
  std::string Env() const { return "XDG_CACHE_HOME=" + (dir_ / "cache").string(); }

  // Runs `furrow study` on a study file of the tests' data into dir_/name.
  fs::path Study(const std::string& file, const std::string& name) {
    const fs::path out = dir_ / name;
    const auto r = Furrow("study " + file + " -o " + out.string() + " --jobs 2 -q", Env());
    EXPECT_EQ(r.code, 0) << r.output;
    return out;
  }
};

TEST_F(ReportCommand, WritesTheFiguresTablesAndVerdictsOfARealStudy) {
  const fs::path study = Study(std::string(FURROW_TEST_DATA) + "/studies/report.toml", "study");
  ASSERT_TRUE(fs::exists(study / "study.h5"));
  const fs::path out = dir_ / "report";
  const auto r = Furrow("report " + study.string() + " -o " + out.string(), Env());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("report.html"));

  // Every figure of the issue, each a PNG of furrow's renderer.
  const std::vector<std::string> figures = {"fig5_speed.png",         "fig6_angle.png",
                                            "fig7_ratio.png",         "fig8_inertial_number.png",
                                            "fig10a_pile_height.png", "fig10b_total_force.png"};
  for (const std::string& f : figures) {
    ASSERT_TRUE(fs::exists(out / f)) << f << "\n" << r.output;
    EXPECT_EQ(ReadText(out / f).substr(0, 8), "\x89PNG\r\n\x1a\n") << f;
  }

  // The page stands alone: every figure embedded, nothing fetched.
  const std::string html = ReadText(out / "report.html");
  std::string lower = html;
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  EXPECT_EQ(lower.find("http:"), std::string::npos);
  EXPECT_EQ(lower.find("https:"), std::string::npos);
  EXPECT_EQ(lower.find("<script"), std::string::npos);
  EXPECT_EQ(lower.find("<link"), std::string::npos);
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,"), static_cast<int>(figures.size()));
  EXPECT_EQ(Count(html, "src=\""), static_cast<int>(figures.size()));

  // The Markdown links the same figures as files next to it.
  const std::string md = ReadText(out / "report.md");
  for (const std::string& f : figures) EXPECT_THAT(md, HasSubstr("](" + f + ")"));

  // The cases' table and Table 1 hold the study's four cases, with standard errors, and
  // the paper's values beside ours.
  for (const char* row : {"| case-000 | 45 | 0.1 | 2 / 2 |", "| case-001 | 45 | 0.2 | 2 / 2 |",
                          "| case-002 | 60 | 0.1 | 2 / 2 |", "| case-003 | 60 | 0.2 | 2 / 2 |"}) {
    EXPECT_THAT(md, HasSubstr(row));
  }
  EXPECT_THAT(md, HasSubstr("## Table 1"));
  const std::regex table1_row(R"(\| 60 \| 0\.2 \| \d \| [^|]+ \| 20 \|)");
  EXPECT_TRUE(std::regex_search(md, table1_row)) << md;
  EXPECT_THAT(md, HasSubstr("| 30 | 0.02 | 0 | not in the study | 5 |"));
  EXPECT_THAT(md, HasSubstr("±"));

  // Eleven claims, numbered, each with a verdict, the same in both files.
  const std::regex claim_row(
      R"(^\| (\d+) \| .*\| (holds|does not hold|not resolved at this ensemble size) \|$)");
  std::istringstream lines(md);
  std::string line;
  int claims = 0;
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_match(line, m, claim_row)) {
      EXPECT_EQ(m[1], std::to_string(++claims));
    }
  }
  EXPECT_EQ(claims, 11);
  EXPECT_THAT(md, HasSubstr("| 11 | The paper's own consistency"));
  EXPECT_EQ(Count(html, "<td class=\"holds\">") + Count(html, "<td class=\"fails\">") +
                Count(html, "<td class=\"open\">"),
            11);
  EXPECT_THAT(md, HasSubstr("How the verdicts are computed"));

  // Fig. 8's reach chart: each band's share is the mean of the runs' own censuses by
  // distance (their summary.json), over the runs that reach it.
  const ReportData data = LoadReportData(study.string(), false);
  const ReportCase* fast = FindCase(data, 60.0, 0.2);
  ASSERT_NE(fast, nullptr);
  const auto map = std::find_if(data.maps.begin(), data.maps.end(),
                                [&](const InertialMap& m) { return m.case_index == fast->index; });
  ASSERT_NE(map, data.maps.end());
  std::map<double, std::vector<double>> shares;
  for (const auto& run :
       fs::directory_iterator(study / "runs" / ("case-00" + std::to_string(fast->index)))) {
    const nlohmann::json summary = nlohmann::json::parse(ReadText(run.path() / "summary.json"));
    for (const nlohmann::json& band : summary["extra"]["analysis"]["figure8"]["by_distance"]) {
      shares[band["from_d"].get<double>()].push_back(band["fraction_below_1e-3"].get<double>());
    }
  }
  ASSERT_EQ(map->band_from_d.size(), shares.size());
  ASSERT_GE(shares.size(), 3u);
  size_t k = 0;
  for (const auto& [from_d, values] : shares) {
    EXPECT_DOUBLE_EQ(map->band_from_d[k], from_d);
    double sum = 0.0;
    for (double v : values) sum += v;
    EXPECT_NEAR(map->band_below[k].mean, sum / double(values.size()), 1e-12) << from_d;
    EXPECT_EQ(map->band_below[k].n, int64_t(values.size())) << from_d;
    ++k;
  }
}

TEST_F(ReportCommand, RefusesWhatIsNotAFinishedStudy) {
  auto report = [&](const std::string& args) { return Furrow("report " + args, Env()); };
  const auto missing = report((dir_ / "nowhere").string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("not a folder"));

  fs::create_directories(dir_ / "empty");
  const auto empty = report((dir_ / "empty").string());
  EXPECT_EQ(empty.code, 2) << empty.output;
  EXPECT_THAT(empty.output, HasSubstr("not a study folder"));
  EXPECT_FALSE(fs::exists(dir_ / "empty" / "report"));

  // A study without its ensemble (unfinished, or shards not merged).
  const fs::path study =
      Study(std::string(FURROW_SOURCE_DIR) + "/scenes/studies/small.toml", "small");
  fs::remove(study / "study.h5");
  const auto unfinished = report(study.string());
  EXPECT_EQ(unfinished.code, 2) << unfinished.output;
  EXPECT_THAT(unfinished.output, HasSubstr("no ensemble"));
  EXPECT_FALSE(fs::exists(study / "report"));

  const auto no_argument = report("");
  EXPECT_NE(no_argument.code, 0);
}

}  // namespace
}  // namespace furrow
