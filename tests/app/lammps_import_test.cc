// Importing a LAMMPS run: a fixture recorded once with real LAMMPS (29 Sep 2021 Update 2) on a
// tiny scene (tests/data/lammps/tiny_scene.toml; how to regenerate it is written there).
#include "app/lammps_import.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/force_csv.h"
#include "app/lammps_commands.h"
#include "app/run_file.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

const std::string kTiny = std::string(FURROW_TEST_DATA) + "/lammps/tiny";

using testing_support::ReadText;

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const LammpsImportError& e) {
    return e.what();
  }
  return "";
}

TEST(LammpsImport, RowsAreFurrowsForceLog) {
  const LammpsRun run = ReadLammpsRun(kTiny);
  const LammpsExportInfo& info = run.info;
  EXPECT_EQ(info.dt, 6.2e-5);
  EXPECT_EQ(info.relax_steps, 100);
  EXPECT_EQ(info.plow_steps, 646);
  EXPECT_EQ(info.snapshot_steps, (std::vector<int64_t>{0, 336, 646}));
  EXPECT_EQ(run.scene.name, "lammps_tiny");
  EXPECT_EQ(run.scene.seed, 3u);
  // 6 relax rows (every 16 steps of 100), the row at time 0, 40 plow rows and the last step.
  ASSERT_EQ(run.rows.size(), 6u + 1u + 40u + 1u);
  int64_t plow0 = 0;
  for (const ForceLogRow& r : run.rows) {
    if (r.time == 0.0) plow0 = r.step;
  }
  EXPECT_EQ(run.rows.front().step, plow0 - 100 + 16);
  EXPECT_NEAR(run.rows.front().time, -84 * 6.2e-5, 1e-15);
  EXPECT_EQ(run.rows.back().step, plow0 + 646);
  EXPECT_NEAR(run.rows.back().time, 646 * 6.2e-5, 1e-15);
  EXPECT_NEAR(run.rows.back().plate_x, 646 * 6.2e-6, 1e-15);
  EXPECT_NEAR(run.rows.back().drag, 24.953833486857999, 1e-12);
  EXPECT_NEAR(run.rows.back().lift, 23.455162788763801, 1e-12);
  for (const ForceLogRow& r : run.rows) {
    EXPECT_TRUE(std::isnan(r.max_overlap_ratio));
    EXPECT_EQ(r.contacts, -1);
    EXPECT_GT(r.kinetic_energy, 0.0);
    if (r.time <= 0.0) {
      EXPECT_EQ(r.plate_x, 0.0);
    }
  }
}

TEST(LammpsImport, SnapshotsAreCompleted) {
  const LammpsRun run = ReadLammpsRun(kTiny);
  ASSERT_EQ(run.snapshots.size(), 3u);
  const Snapshot& first = run.snapshots.front();
  const Snapshot& last = run.snapshots.back();
  EXPECT_EQ(run.grains_plowed, 64);  // 66 in the bed, 2 under the plate
  EXPECT_EQ(first.x.size(), 64u);
  EXPECT_TRUE(std::is_sorted(first.id.begin(), first.id.end()));
  EXPECT_EQ(first.time, 0.0);
  EXPECT_EQ(first.plate_displacement, 0.0);
  EXPECT_NEAR(run.snapshots[1].plate_displacement, 336 * 6.2e-6, 1e-15);
  EXPECT_NEAR(last.time, 646 * 6.2e-5, 1e-15);
  EXPECT_NEAR(last.drag, run.rows.back().drag, 0.0);
  for (size_t k = 0; k < first.x.size(); ++k) {
    EXPECT_EQ(first.dx[k], 0.0);
    EXPECT_DOUBLE_EQ(first.mass[k], 2550 * M_PI * first.radius[k] * first.radius[k]);
    EXPECT_DOUBLE_EQ(last.dx[k], last.x[k] - first.x[k]);
  }
  // The plate moved with the displacement; its pose is the export's.
  EXPECT_NEAR(last.plate.lower_x - first.plate.lower_x, last.plate_displacement, 1e-15);
  EXPECT_EQ(first.plate.lower_y, last.plate.lower_y);
  EXPECT_NEAR(first.plate.lower_x, 0.06 + 0.002, 1e-15);
  EXPECT_EQ(first.plate.thickness(), 0.004);
  EXPECT_EQ(first.container_width, 0.25);
  EXPECT_EQ(first.grain_density, 2550.0);
}

TEST(LammpsImport, TimingFromTheLog) {
  const LammpsRun run = ReadLammpsRun(kTiny);
  EXPECT_EQ(run.timing.version, "29 Sep 2021 - Update 2");
  EXPECT_EQ(run.timing.plow_steps, 646);
  EXPECT_EQ(run.timing.procs, 1);
  EXPECT_NEAR(run.timing.plow_seconds, 0.020409 + 0.0199248, 1e-12);
  // The plate's 22 disks are not grains.
  EXPECT_NEAR(run.grain_steps_per_second, 646.0 * 64 / (0.020409 + 0.0199248), 1e-3);
}

TEST(LammpsImport, BadFilesAreRefusedWithTheirLine) {
  EXPECT_THAT(ErrorOf([] { ParseLammpsRows("# t\n0 0 1 2 3 4\n0 0 x 2 3 5\n", "rows.txt"); }),
              HasSubstr("rows.txt:3: drag: 'x' is not a number"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsRows("0 0 1 2 3\n", "rows.txt"); }),
              HasSubstr("rows.txt:1: 5 fields; a row has 6"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsRows("0 0 1 2 3 9\n0 0 1 2 3 8\n", "rows.txt"); }),
              HasSubstr("rows.txt:2: step 8 comes after step 9"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsRows("0 0 nan 2 3 9\n", "rows.txt"); }),
              HasSubstr("rows.txt:1: drag is not finite"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsRows("# nothing\n", "rows.txt"); }), HasSubstr("no rows"));
  const std::string dump = ReadText(kTiny + "/snap_00000.dump");
  std::string no_mass = dump;
  no_mass.replace(no_mass.find(" mass"), 5, " mask");
  EXPECT_THAT(ErrorOf([&] { ParseLammpsDump(no_mass, "snap.dump", nullptr); }),
              HasSubstr("snap.dump:9: no column 'mass'"));
  std::string short_row = dump;
  const size_t row = short_row.find('\n', short_row.find("ITEM: ATOMS")) + 1;
  short_row.insert(row, "77 0.1 0.1\n");
  EXPECT_THAT(ErrorOf([&] { ParseLammpsDump(short_row, "snap.dump", nullptr); }),
              HasSubstr("snap.dump:10: 3 fields; the ITEM: ATOMS line names 8"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsExportInfo("{\"format\": \"other\"}", "export.json"); }),
              HasSubstr("export.json: not a furrow export"));
  EXPECT_THAT(ErrorOf([] { ParseLammpsExportInfo("{", "export.json"); }), HasSubstr("not JSON"));
  EXPECT_THAT(ErrorOf([] { ReadLammpsRun("/nonexistent"); }), HasSubstr("cannot open"));
}

// The run folder import-lammps writes reads back as a furrow run.
TEST(LammpsImport, WritesAFurrowRunFolder) {
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("furrow_lammps_import_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(out);
  ImportLammpsOptions options;
  options.lammps_dir = kTiny;
  options.out_dir = out;
  options.quiet = true;
  ASSERT_EQ(ImportLammpsCommand(options), 0);
  const LammpsRun run = ReadLammpsRun(kTiny);
  const std::vector<ForceLogRow> series = RunFile::ReadSeries(out + "/run.h5");
  ASSERT_EQ(series.size(), run.rows.size());
  for (size_t k = 0; k < series.size(); ++k) {
    EXPECT_EQ(series[k].step, run.rows[k].step);
    EXPECT_EQ(series[k].drag, run.rows[k].drag);
    EXPECT_EQ(series[k].lift, run.rows[k].lift);
  }
  EXPECT_EQ(RunFile::SnapshotCount(out + "/run.h5"), 3);
  EXPECT_EQ(RunFile::ReadSnapshot(out + "/run.h5", 2).x, run.snapshots[2].x);
  const auto text = RunFile::ReadMetaAttribute(out + "/run.h5", "scene_text");
  ASSERT_TRUE(text.has_value());
  EXPECT_THAT(std::get<std::string>(*text), HasSubstr("name = \"lammps_tiny\""));
  EXPECT_EQ(std::get<std::string>(*RunFile::ReadMetaAttribute(out + "/run.h5", "status")),
            "complete");
  EXPECT_EQ(ForceCsv::Read(out + "/forces.csv").size(), run.rows.size());
  const std::string summary = ReadText(out + "/summary.json");
  EXPECT_THAT(summary, HasSubstr("\"name\": \"LAMMPS\""));
  EXPECT_THAT(summary, HasSubstr("\"particle_steps_per_second\""));
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace furrow
