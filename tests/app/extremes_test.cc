// Numerical stability at the extremes (issue 11, item 5): the tiny scene pushed to each end
// of every physical range, through the furrow program. Each case either runs, bounded (exit
// 0, every number of forces.csv finite, the energy balance within 5 % of the plate's work),
// or is refused before anything runs with the key to change (exit 2), or stops with the
// cause (exit 3); never a crash, a hang or NaN. docs/EXTREMES.md lists what each gives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/force_csv.h"
#include "tests/app/furrow_binary.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;
using binary_test::BinaryResult;
using binary_test::RunFurrow;
using ::testing::HasSubstr;

using testing_support::kTiny;

// A run's energy ledger may be off by this share of the plate's work: the budget balances to
// O(dt^2) a collision, so its error grows where collisions get few steps (V = 5 m/s: 4 %) or
// the dashpot is strong (e = 0.01: 1 %); an unstable run gains far more than its work ...
constexpr double kBalanceTolerance = 0.05;
// ... plus this share of the bed's energy scale, the weight of its grains lifted by one
// radius (the watchdog's): a plate that does little work (A = 10 deg: 0.01 J/m) still moves
// a bed whose potential and elastic energies change by more.
constexpr double kEnergyResolution = 1e-3;
constexpr double kRadius = 0.005, kDensity = 2550.0;  // the tiny scene's grains

enum class Outcome { kRuns, kRefused, kStops };

struct Extreme {
  const char* name;
  std::vector<std::string> sets;  // key=value overrides of the tiny scene
  Outcome outcome;
  const char* said = "";   // a part of the message: the key refused, or the cause
  int row = 0;             // > 0: a bed of this many grains in a row on the floor (bed.file)
  bool long_case = false;  // minutes, not seconds: only with FURROW_EXTREMES_LONG=1 (make extremes)
};

std::ostream& operator<<(std::ostream& out, const Extreme& e) { return out << e.name; }

const char* kWide = "container.width=0.6";  // room for the plate at A = 10 and 170 degrees

const Extreme kExtremes[] = {
    {"dt_0_01_tc", {"time.dt_fraction=0.01"}, Outcome::kRuns},
    {"dt_0_45_tc", {"time.dt_fraction=0.45"}, Outcome::kRuns},
    {"dt_past_the_stable_limit", {"time.dt_fraction=0.6"}, Outcome::kRefused, "time.dt_fraction"},
    {"speed_0_001", {"plate.speed=0.001"}, Outcome::kRuns},
    {"speed_5", {"plate.speed=5"}, Outcome::kRuns},
    {"speed_100", {"plate.speed=100"}, Outcome::kRefused, "plate.speed"},
    {"angle_10", {"plate.angle=10", kWide}, Outcome::kRuns},
    {"angle_170", {"plate.angle=170", kWide}, Outcome::kRuns},
    {"angle_10_in_a_narrow_box", {"plate.angle=10"}, Outcome::kRefused, "plate outside the box"},
    {"depth_one_radius", {"plate.depth=0.005"}, Outcome::kRuns},
    {"depth_near_the_bed_depth", {"plate.depth=0.055", kWide}, Outcome::kRuns},
    {"restitution_0_01", {"contact.restitution=0.01"}, Outcome::kRuns},
    {"restitution_1", {"contact.restitution=1"}, Outcome::kRuns},
    {"friction_0", {"contact.friction=0"}, Outcome::kRuns},
    {"friction_2", {"contact.friction=2", kWide}, Outcome::kRuns},
    {"stiffness_1e3", {"contact.stiffness=1e3"}, Outcome::kRefused, "contact.stiffness"},
    {"stiffness_1e7", {"contact.stiffness=1e7", "time.dt_fraction=0.1"}, Outcome::kRuns},
    {"polydispersity_0", {"grains.polydispersity=0"}, Outcome::kRuns},
    {"polydispersity_0_9", {"grains.polydispersity=0.9", "time.dt_fraction=0.1"}, Outcome::kRuns},
    // A bed one grain high: the plate one radius under its surface, so that it fits.
    {"one_grain", {"plate.depth=0.005"}, Outcome::kRuns, "", 1},
    {"ten_grains", {"plate.depth=0.005"}, Outcome::kRuns, "", 10},
    // About 100,000 grains: the paper's bed depth in a box 48 m wide, prepared and plowed on
    // both cores.
    {"grains_1e5",
     {"container.width=48", "container.height=0.3", "bed.depth=0.2"},
     Outcome::kRuns,
     "",
     0,
     true},
    {"soft_plate_stopped",
     {"plate.stiffness_factor=0.05", "watchdog.on_overlap=\"stop\"", "plate.travel=0.01"},
     Outcome::kStops,
     "watchdog.on_overlap = \"stop\""},
};

class ExtremesTest : public testing_support::TestFolder,
                     public ::testing::WithParamInterface<Extreme> {};

// With FURROW_EXTREMES_TABLE=FILE (make extremes) each case appends its row of
// docs/EXTREMES.md's table to FILE: what it set, what it gave.
void Report(const Extreme& e, const std::string& outcome, const std::string& detail) {
  const char* path = std::getenv("FURROW_EXTREMES_TABLE");
  if (!path) return;
  std::string sets;
  for (const std::string& s : e.sets) sets += (sets.empty() ? "`" : ", `") + s + "`";
  std::ofstream(path, std::ios::app)
      << "| " << e.name << " | " << sets << " | " << outcome << " | " << detail << " |\n";
}

// The line of `output` that holds `part`, without the file:line:column before it.
std::string LineWith(const std::string& output, const std::string& part) {
  const size_t at = output.find(part);
  if (at == std::string::npos) return "";
  const size_t begin = output.rfind('\n', at) + 1, end = output.find('\n', at);
  return output.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

TEST_P(ExtremesTest, RunsBoundedOrStopsClearly) {
  const Extreme& e = GetParam();
  const char* long_cases = std::getenv("FURROW_EXTREMES_LONG");
  if (e.long_case && !(long_cases && std::string(long_cases) == "1")) {
    GTEST_SKIP() << "a long case: make extremes runs it";
  }
  std::vector<std::string> args = {"run",
                                   kTiny,
                                   "-q",
                                   "--threads",
                                   e.long_case ? "2" : "1",
                                   "-o",
                                   (dir_ / "run").string(),
                                   "--set",
                                   "plate.travel=0.005",
                                   "--set",
                                   "bed.cache_dir=\"" + (dir_ / "cache").string() + "\""};
  for (const std::string& s : e.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  if (e.row > 0) {
    std::ofstream bed(dir_ / "bed.csv");
    bed << "x,y,radius\n";
    // Ahead of the plate, which 5 mm of travel do not bring to them: a bed of one or ten
    // grains through the pipeline (seat, insertion, lists, relax, plow), not a push.
    for (int k = 0; k < e.row; ++k) bed << 0.09 + 0.0101 * k << ",0.005,0.005\n";
    args.push_back("--set");
    args.push_back("bed.file=\"" + (dir_ / "bed.csv").string() + "\"");
  }
  const BinaryResult r = RunFurrow(args, 600);
  ASSERT_FALSE(r.timed_out) << "a hang";
  ASSERT_EQ(r.signal, 0) << "a crash: " << r.output;
  switch (e.outcome) {
    case Outcome::kRefused:
      EXPECT_EQ(r.code, 2) << r.output;
      EXPECT_THAT(r.output, HasSubstr(e.said));
      EXPECT_FALSE(fs::exists(dir_ / "run")) << "a refused scene wrote its folder";
      Report(e, "refused (exit 2)", LineWith(r.output, e.said));
      return;
    case Outcome::kStops:
      EXPECT_EQ(r.code, 3) << r.output;
      EXPECT_THAT(r.output, HasSubstr(e.said));
      EXPECT_TRUE(fs::exists(dir_ / "run/summary.json"));
      Report(e, "stopped (exit 3)", LineWith(r.output, e.said));
      return;
    case Outcome::kRuns:
      break;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<ForceLogRow> rows = ForceCsv::Read((dir_ / "run/forces.csv").string());
  ASSERT_GT(rows.size(), 2u);
  for (const ForceLogRow& row : rows) {
    ASSERT_TRUE(std::isfinite(row.drag) && std::isfinite(row.lift) &&
                std::isfinite(row.kinetic_energy) && std::isfinite(row.max_overlap_ratio))
        << "a non-finite row at t = " << row.time;
  }
  std::ifstream in(dir_ / "run/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"]["state"], "complete");
  const double work = summary["energy"]["plate_work_J_per_m"].get<double>();
  const double error = summary["energy"]["balance_error_J_per_m"].get<double>();
  const double lift =
      summary["grain_count"].get<double>() * kDensity * M_PI * kRadius * kRadius * 9.81 * kRadius;
  EXPECT_LE(std::abs(error), kBalanceTolerance * std::abs(work) + kEnergyResolution * lift)
      << "work " << work << " J/m, balance error " << error << " J/m, bed scale " << lift;
  const double overlap = summary["extra"]["largest_overlap"]["ratio"].get<double>();
  EXPECT_LE(overlap, 1.0);
  char detail[160];
  std::snprintf(detail, sizeof detail,
                "largest overlap %.3g r; plate work %.3g J/m, balance error %.2g J/m (%.2g of "
                "the bed's scale)",
                overlap, work, error, error / lift);
  Report(e, "runs (exit 0)", detail);
}

INSTANTIATE_TEST_SUITE_P(Extremes, ExtremesTest, ::testing::ValuesIn(kExtremes),
                         [](const ::testing::TestParamInfo<Extreme>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace furrow
