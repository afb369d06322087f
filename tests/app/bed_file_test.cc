#include "app/bed_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/bed_cache.h"
#include "app/lammps_deck.h"
#include "app/run_command.h"
#include "app/run_file.h"
#include "engine/model.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Three grains in a row on the floor of the paper's box, barely touching.
const char* kGoodCsv =
    "# a comment\n"
    "x,y,radius,vx,vy,omega\n"
    "0.1,0.005,0.005,0.01,-0.02,3\n"
    "0.11,0.005,0.005,0,0,0\n"
    "0.12,0.006,0.006,0,0,0\n";

Snapshot Read(const std::string& text, const std::string& name = "bed.csv") {
  return ParseBedCsv(text, name, Scene{});
}

std::string ErrorOf(const std::string& text, bool lammps = false) {
  try {
    if (lammps) {
      ParseLammpsDataBed(text, "bed.data", Scene{});
    } else {
      ParseBedCsv(text, "bed.csv", Scene{});
    }
  } catch (const BedFileError& e) {
    return e.what();
  }
  return "";
}

TEST(BedFileCsv, ReadsGrainsAndVelocities) {
  const Snapshot s = Read(kGoodCsv);
  ASSERT_EQ(s.x.size(), 3u);
  EXPECT_EQ(s.x[0], 0.1);
  EXPECT_EQ(s.radius[2], 0.006);
  EXPECT_EQ(s.vx[0], 0.01);
  EXPECT_EQ(s.vy[0], -0.02);
  EXPECT_EQ(s.omega[0], 3.0);
  EXPECT_DOUBLE_EQ(s.mass[0], 2550.0 * M_PI * 0.005 * 0.005);
  EXPECT_EQ(s.id, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(s.container_width, 0.6);
  // The free surface is measured on the grains: top of the highest in each column.
  EXPECT_GT(s.free_surface, 0.0);
}

TEST(BedFileCsv, ColumnsInAnyOrderVelocitiesOptional) {
  const Snapshot s = Read("radius,y,x,colour\n0.005,0.005,0.2,red\n");
  ASSERT_EQ(s.x.size(), 1u);
  EXPECT_EQ(s.x[0], 0.2);
  EXPECT_EQ(s.vx[0], 0.0);
  EXPECT_EQ(s.omega[0], 0.0);
}

TEST(BedFileCsv, BadFilesAreRefusedWithTheirLine) {
  EXPECT_THAT(ErrorOf("x,y\n0.1,0.1\n"), HasSubstr("bed.csv:1: the header has no column 'radius'"));
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,0.1,0.005\n0.2,abc,0.005\n"),
              HasSubstr("bed.csv:3: y: 'abc' is not a number"));
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,0.1\n"), HasSubstr("bed.csv:2: 2 fields; the header has 3"));
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,nan,0.005\n"),
              HasSubstr("bed.csv:2: a value is not finite"));
  EXPECT_THAT(ErrorOf("x,y,radius\n# c\n0.1,0.1,0\n"),
              HasSubstr("bed.csv:3: radius 0 m is not > 0"));
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,0.1,-0.005\n"), HasSubstr("is not > 0"));
  EXPECT_THAT(ErrorOf("x,y,radius\n0.7,0.1,0.005\n"),
              HasSubstr("bed.csv:2: grain at (0.7, 0.1) m is outside the container"));
  // Cuts into the floor by 0.6 r (the default bound is watchdog.max_overlap = 0.5 r).
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,0.002,0.005\n"), HasSubstr("cuts into a wall"));
  // Two grains overlapping by 0.8 of the smaller radius.
  EXPECT_THAT(ErrorOf("x,y,radius\n0.1,0.1,0.005\n0.102,0.1,0.005\n"),
              HasSubstr("bed.csv:3: grain overlaps the grain of line 2 by 1.6 of the smaller "
                        "radius (allowed: 0.5)"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("no header row"));
  EXPECT_THAT(ErrorOf("x,y,radius\n"), HasSubstr("no grains"));
}

TEST(BedFileCsv, EveryProblemIsCountedTheFirstTenShown) {
  std::string text = "x,y,radius\n";
  for (int k = 0; k < 15; ++k) text += "0.1,zz,0.005\n";
  const std::string e = ErrorOf(text);
  EXPECT_THAT(e, HasSubstr("bed.csv:11: y:"));
  EXPECT_THAT(e, Not(HasSubstr("bed.csv:12:")));
  EXPECT_THAT(e, HasSubstr("... and 5 more problems"));
}

TEST(BedFileCsv, OverlapBoundIsASetting) {
  BedFileOptions strict;
  strict.max_overlap = 0.01;
  EXPECT_THROW(ParseBedCsv("x,y,radius\n0.1,0.1,0.005\n0.1099,0.1,0.005\n", "b", Scene{}, strict),
               BedFileError);
  EXPECT_NO_THROW(ParseBedCsv("x,y,radius\n0.1,0.1,0.005\n0.1099,0.1,0.005\n", "b", Scene{}));
}

const char* kGoodData =
    "LAMMPS data file\n"
    "\n"
    "3 atoms\n"
    "2 atom types\n"
    "-0.02 0.62 xlo xhi\n"
    "\n"
    "Atoms # sphere\n"
    "\n"
    "1 1 0.01 2550 0.1 0.005 0\n"
    "2 1 0.012 2550 0.111 0.006 0\n"
    "9 2 0.004 2550 0.3 0.1 0\n"
    "\n"
    "Velocities\n"
    "\n"
    "2 0.5 -0.25 0 0 0 7\n"
    "9 1 1 0 0 0 0\n";

TEST(BedFileLammps, ReadsTypeOneAtomsAsGrains) {
  const Snapshot s = ParseLammpsDataBed(kGoodData, "bed.data", Scene{});
  ASSERT_EQ(s.x.size(), 2u);  // the type-2 atom (a plate disk) is not a grain
  EXPECT_EQ(s.id, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(s.radius[0], 0.005);
  EXPECT_EQ(s.radius[1], 0.006);
  EXPECT_EQ(s.x[1], 0.111);
  EXPECT_EQ(s.vx[0], 0.0);
  EXPECT_EQ(s.vx[1], 0.5);
  EXPECT_EQ(s.vy[1], -0.25);
  EXPECT_EQ(s.omega[1], 7.0);
}

TEST(BedFileLammps, BadFilesAreRefusedWithTheirLine) {
  std::string text = kGoodData;
  EXPECT_THAT(ErrorOf(std::string(text).replace(text.find("2550 0.111"), 4, "2600"), true),
              HasSubstr("bed.data:10: density 2600 kg/m^3 is not the scene's grains.density 2550"));
  EXPECT_THAT(ErrorOf(std::string(text).replace(text.find("# sphere"), 8, "# atomic"), true),
              HasSubstr("bed.data:7: Atoms section of atom_style 'atomic'"));
  EXPECT_THAT(ErrorOf(std::string(text).replace(text.find(" 0.111 0.006 0"), 14, " 0.111"), true),
              HasSubstr("bed.data:10: 5 columns; atom_style sphere has 7"));
  EXPECT_THAT(ErrorOf(std::string(text).replace(text.find("0.111"), 5, "0.1x1"), true),
              HasSubstr("bed.data:10: '0.1x1' is not a number"));
  EXPECT_THAT(ErrorOf(std::string(text).replace(text.find("0.5 -0.25"), 3, "inf"), true),
              HasSubstr("bed.data:15: a velocity is not finite"));
  EXPECT_THAT(ErrorOf("title\n\n1 atoms\n", true), HasSubstr("no Atoms section"));
}

// The data file export-lammps writes reads back bit for bit.
TEST(BedFileLammps, ExportedBedReadsBackExactly) {
  Scene scene;
  PreparedBed bed;
  for (int k = 0; k < 50; ++k) {
    const double r = 0.004 + 0.00004 * k;
    bed.grains.id.push_back(uint32_t(k + 100));
    bed.grains.x.push_back(0.008 + 0.0118 * k);
    bed.grains.y.push_back(r + 1e-5 * std::sin(k));
    bed.grains.radius.push_back(r);
    bed.grains.vx.push_back(1e-3 * std::cos(k));
    bed.grains.vy.push_back(-1e-3 / (k + 1.0));
    bed.grains.omega.push_back(0.1 * k / 3.0);
  }
  bed.free_surface = 0.01;
  const LammpsExport e = MakeLammpsExport(scene, bed, {});
  const Snapshot s = ParseLammpsDataBed(e.bed_data, "bed.data", scene);
  EXPECT_EQ(s.id, bed.grains.id);
  EXPECT_EQ(s.x, bed.grains.x);
  EXPECT_EQ(s.y, bed.grains.y);
  EXPECT_EQ(s.radius, bed.grains.radius);
  EXPECT_EQ(s.vx, bed.grains.vx);
  EXPECT_EQ(s.vy, bed.grains.vy);
  EXPECT_EQ(s.omega, bed.grains.omega);
}

class BedFileOnDisk : public testing_support::TestFolder {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(BedFileOnDisk, DispatchesOnTheFileName) {
  std::ofstream(Path("bed.csv")) << kGoodCsv;
  std::ofstream(Path("bed.data")) << kGoodData;
  EXPECT_EQ(ReadBedFile(Path("bed.csv"), Scene{}).x.size(), 3u);
  EXPECT_EQ(ReadBedFile(Path("bed.data"), Scene{}).x.size(), 2u);
  EXPECT_THROW(ReadBedFile(Path("none.csv"), Scene{}), BedFileError);
}

TEST_F(BedFileOnDisk, ReadsFurrowSnapshots) {
  const Snapshot grains = Read(kGoodCsv);
  WriteSnapshotFile(Path("bed-cache.h5"), grains, {{"key", "x"}});
  const Snapshot cached = ReadBedFile(Path("bed-cache.h5"), Scene{});
  EXPECT_EQ(cached.x, grains.x);
  EXPECT_EQ(cached.omega, grains.omega);

  Scene scene;
  {
    RunFile run = RunFile::Create(Path("run.h5"), MakeRunMeta(scene, "test", 1e-5, 3));
    Snapshot moved = grains;
    run.WriteSnapshot(grains);
    moved.x[0] += 0.001;
    run.WriteSnapshot(moved);
    run.Close();
  }
  EXPECT_EQ(ReadBedFile(Path("run.h5"), scene).x, grains.x);
  EXPECT_EQ(ReadBedFile(Path("run.h5:1"), scene).x[0], grains.x[0] + 0.001);
  EXPECT_THAT(
      [&] {
        try {
          ReadBedFile(Path("run.h5:7"), scene);
        } catch (const BedFileError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("not a furrow snapshot"));
  EXPECT_THROW(ReadBedFile(Path("run.h5:x"), scene), BedFileError);
}

// bed.file in a scene: ObtainBed reads it, neither settles nor caches.
TEST_F(BedFileOnDisk, ObtainBedReadsTheSceneBedFile) {
  std::ofstream(Path("bed.csv")) << kGoodCsv;
  Scene scene;
  scene.bed.file = Path("bed.csv");
  scene.bed.cache_dir = Path("cache");
  const PreparedBed bed = ObtainBed(scene, CompileModel(scene));
  EXPECT_EQ(bed.grains.x.size(), 3u);
  EXPECT_THAT(bed.note, HasSubstr("bed read from"));
  EXPECT_EQ(bed.free_surface, bed.grains.free_surface);
  EXPECT_FALSE(std::filesystem::exists(Path("cache")));
}

}  // namespace
}  // namespace furrow
