#include "app/run_file.h"

#include <H5Cpp.h>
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

#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

// A fresh directory per test, removed afterwards.
class RunFileTest : public testing_support::TestFolder {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
};

RunMeta TestMeta() {
  RunMeta meta;
  meta.scene_name = "paper_A45_V0.1";
  meta.scene_path = "scenes/paper/A45_V0.1.toml";
  meta.scene_text = "name = \"paper_A45_V0.1\"\n[plate]\nangle = 45.0\n# ünïcode ok\n";
  meta.version = "0.1.0";
  meta.seed = (uint64_t{1} << 63) + 5;  // above INT64_MAX: the bits must survive
  meta.threads = 2;
  meta.dt = 6.2e-5;
  meta.grain_count = 3012;
  meta.settings = {{"plate.angle", 45.0},
                   {"plate.relax_steps", int64_t{2000}},
                   {"analysis.kernel", std::string("gaussian")}};
  return meta;
}

// Values with awkward bits: thirds, a subnormal, negative zero, a huge number.
ForceLogRow RowFor(int k) {
  ForceLogRow row;
  row.time = (k - 10) / 3.0 * 1e-3;
  row.plate_x = k * 1e-4 / 7.0;
  row.drag = 10.0 + std::sin(k);
  row.lift = k % 5 == 0 ? -0.0 : -std::cos(k) * 1e-310;
  row.kinetic_energy = 1e300 / (k + 1);
  row.max_overlap_ratio = 1.0 / (k + 3);
  row.contacts = 5000 + k;
  row.step = int64_t{1} << 40 | k;
  return row;
}

void ExpectSameBits(double a, double b, const char* what, int k) {
  EXPECT_EQ(std::signbit(a), std::signbit(b)) << what << " row " << k;
  EXPECT_EQ(a, b) << what << " row " << k;
}

void ExpectRowsEqual(const ForceLogRow& a, const ForceLogRow& b, int k) {
  ExpectSameBits(a.time, b.time, "time", k);
  ExpectSameBits(a.plate_x, b.plate_x, "plate_x", k);
  ExpectSameBits(a.drag, b.drag, "drag", k);
  ExpectSameBits(a.lift, b.lift, "lift", k);
  ExpectSameBits(a.kinetic_energy, b.kinetic_energy, "kinetic_energy", k);
  ExpectSameBits(a.max_overlap_ratio, b.max_overlap_ratio, "max_overlap_ratio", k);
  EXPECT_EQ(a.contacts, b.contacts) << k;
  EXPECT_EQ(a.step, b.step) << k;
}

Snapshot TestSnapshot(int n, bool with_contacts, double shift) {
  Snapshot s;
  s.time = 0.25 + shift;
  s.plate_displacement = 0.025 + shift;
  s.drag = 12.5;
  s.lift = -3.25;
  s.has_plate = true;
  s.plate = MakePlatePose(0.8 + shift, 0.12, 0.12, 0.1, 0.002);
  s.container_width = 0.6;
  s.container_height = 0.3;
  s.free_surface = 0.2;
  s.grain_density = 2550.0;
  for (int k = 0; k < n; ++k) {
    s.id.push_back(static_cast<uint32_t>(4000000000u - k));
    s.x.push_back(0.001 * k + shift);
    s.y.push_back(0.3 / (k + 1));
    s.vx.push_back(std::sin(k));
    s.vy.push_back(-std::cos(k));
    s.omega.push_back(k * 0.1);
    s.radius.push_back(0.004 + 1e-6 * k);
    s.mass.push_back(2550.0 * M_PI * s.radius.back() * s.radius.back());
    s.dx.push_back(1e-5 * k);
    s.dy.push_back(-1e-5 * k);
  }
  if (with_contacts) {
    for (int k = 0; k + 1 < n; ++k) {
      s.contacts.push_back(
          {k, k % 3 == 0 ? kPlate : k + 1, 0.5 * k, -0.25 * k, 0.001 * k, 0.002 * k});
    }
  }
  return s;
}

void ExpectSnapshotsEqual(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.plate_displacement, b.plate_displacement);
  EXPECT_EQ(a.drag, b.drag);
  EXPECT_EQ(a.lift, b.lift);
  EXPECT_EQ(a.has_plate, b.has_plate);
  for (auto member : {&PlatePose::angle, &PlatePose::lower_x, &PlatePose::lower_y,
                      &PlatePose::upper_x, &PlatePose::upper_y, &PlatePose::ux, &PlatePose::uy,
                      &PlatePose::length, &PlatePose::half_thickness}) {
    EXPECT_EQ(a.plate.*member, b.plate.*member);
  }
  EXPECT_EQ(a.container_width, b.container_width);
  EXPECT_EQ(a.container_height, b.container_height);
  EXPECT_EQ(a.free_surface, b.free_surface);
  EXPECT_EQ(a.grain_density, b.grain_density);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.dx, b.dx);
  EXPECT_EQ(a.dy, b.dy);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].i, b.contacts[k].i);
    EXPECT_EQ(a.contacts[k].j, b.contacts[k].j);
    EXPECT_EQ(a.contacts[k].fx, b.contacts[k].fx);
    EXPECT_EQ(a.contacts[k].fy, b.contacts[k].fy);
    EXPECT_EQ(a.contacts[k].cx, b.contacts[k].cx);
    EXPECT_EQ(a.contacts[k].cy, b.contacts[k].cy);
  }
}

TEST_F(RunFileTest, SeriesRoundTripsExactly) {
  const std::string path = Path("run.h5");
  // 1000 rows: several full 256-row buffers and a partial one left for Close().
  {
    RunFile file = RunFile::Create(path, TestMeta());
    for (int k = 0; k < 1000; ++k) file.Append(RowFor(k));
    EXPECT_EQ(file.rows_written(), 1000);
  }  // the destructor closes
  std::vector<ForceLogRow> rows = RunFile::ReadSeries(path);
  ASSERT_EQ(rows.size(), 1000u);
  for (int k = 0; k < 1000; ++k) ExpectRowsEqual(rows[k], RowFor(k), k);
}

TEST_F(RunFileTest, SeriesDatasetsCarryUnitsAndAreCompressed) {
  const std::string path = Path("run.h5");
  {
    RunFile file = RunFile::Create(path, TestMeta());
    for (int k = 0; k < 10; ++k) file.Append(RowFor(k));
    file.Close();
  }
  H5::H5File file(path, H5F_ACC_RDONLY);
  for (const char* name : {"time", "plate_x", "drag", "lift", "kinetic_energy", "max_overlap_ratio",
                           "contacts", "step"}) {
    H5::DataSet dataset = file.openDataSet(std::string("/series/") + name);
    ASSERT_TRUE(dataset.attrExists("units")) << name;
    ASSERT_TRUE(dataset.attrExists("description")) << name;
    H5::DSetCreatPropList plist = dataset.getCreatePlist();
    ASSERT_EQ(plist.getNfilters(), 2) << name;
    unsigned flags = 0;
    size_t n_values = 4;
    unsigned values[4];
    char filter_name[64];
    unsigned config = 0;
    EXPECT_EQ(plist.getFilter(0, flags, n_values, values, sizeof(filter_name), filter_name, config),
              H5Z_FILTER_SHUFFLE);
    n_values = 4;
    EXPECT_EQ(plist.getFilter(1, flags, n_values, values, sizeof(filter_name), filter_name, config),
              H5Z_FILTER_DEFLATE);
    EXPECT_EQ(values[0], 4u) << "deflate level of " << name;
  }
  H5::Attribute units = file.openDataSet("/series/drag").openAttribute("units");
  std::string text;
  units.read(units.getStrType(), text);
  EXPECT_EQ(text, "N/m");
  H5::Attribute description = file.openDataSet("/series/drag").openAttribute("description");
  description.read(description.getStrType(), text);
  EXPECT_THAT(text, HasSubstr("opposing its motion"));
}

TEST_F(RunFileTest, MetaAndSettingsAreAttributes) {
  const std::string path = Path("run.h5");
  const RunMeta meta = TestMeta();
  {
    RunFile file = RunFile::Create(path, meta);
    file.SetAttribute("status", std::string("running"));
    // Replacing an attribute with another type is allowed.
    file.SetAttribute("status", std::string("unstable: overlap 0.3 at step 1234"));
    file.SetAttribute("packing_fraction", 0.8375);
    file.SetAttribute("steps", int64_t{123456});
  }
  using V = AttributeValue;
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_text"), V(meta.scene_text));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_name"), V(meta.scene_name));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_path"), V(meta.scene_path));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "version"), V(meta.version));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "seed"), V(static_cast<int64_t>(meta.seed)));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "threads"), V(int64_t{2}));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "dt"), V(6.2e-5));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "grain_count"), V(int64_t{3012}));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "status"),
            V(std::string("unstable: overlap 0.3 at step 1234")));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "packing_fraction"), V(0.8375));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "steps"), V(int64_t{123456}));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "plate.angle", true), V(45.0));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "plate.relax_steps", true), V(int64_t{2000}));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "analysis.kernel", true), V(std::string("gaussian")));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "no_such_attribute"), std::nullopt);
}

TEST_F(RunFileTest, SnapshotsRoundTripExactlyWithAndWithoutContacts) {
  const std::string path = Path("run.h5");
  const Snapshot with_contacts = TestSnapshot(20000, true, 0.0);  // more than one chunk
  const Snapshot without = TestSnapshot(37, false, 0.5);
  const Snapshot empty = TestSnapshot(0, false, 1.0);
  {
    RunFile file = RunFile::Create(path, TestMeta());
    EXPECT_EQ(file.WriteSnapshot(with_contacts), 0);
    EXPECT_EQ(file.WriteSnapshot(without), 1);
    EXPECT_EQ(file.WriteSnapshot(empty), 2);
    EXPECT_EQ(file.snapshot_count(), 3);
  }
  EXPECT_EQ(RunFile::SnapshotCount(path), 3);
  ExpectSnapshotsEqual(RunFile::ReadSnapshot(path, 0), with_contacts);
  ExpectSnapshotsEqual(RunFile::ReadSnapshot(path, 1), without);
  std::vector<Snapshot> all = RunFile::ReadSnapshots(path);
  ASSERT_EQ(all.size(), 3u);
  ExpectSnapshotsEqual(all[0], with_contacts);
  ExpectSnapshotsEqual(all[1], without);
  ExpectSnapshotsEqual(all[2], empty);
  EXPECT_THROW(RunFile::ReadSnapshot(path, 3), IoError);
}

TEST_F(RunFileTest, SnapshotWithMismatchedArraysIsRefused) {
  RunFile file = RunFile::Create(Path("run.h5"), TestMeta());
  Snapshot bad = TestSnapshot(5, false, 0.0);
  bad.mass.pop_back();
  try {
    file.WriteSnapshot(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mass"));
  }
  // Nothing was written: the next snapshot is still number 0.
  EXPECT_EQ(file.WriteSnapshot(TestSnapshot(5, false, 0.0)), 0);
  file.Close();
  EXPECT_EQ(RunFile::SnapshotCount(Path("run.h5")), 1);
}

TEST_F(RunFileTest, FieldsRoundTripAsRowsOfY) {
  const std::string path = Path("run.h5");
  const FieldGrid grid{0.01, -0.02, 0.005, 7, 3};
  std::vector<double> density(21), pressure(21);
  for (int k = 0; k < 21; ++k) {
    density[k] = 2550.0 * 0.8 + k / 3.0;
    pressure[k] = k * 1e3 / 7.0;
  }
  {
    RunFile file = RunFile::Create(path, TestMeta());
    file.WriteSnapshot(TestSnapshot(3, false, 0.0));
    file.WriteField(0, "density", grid, density, "kg/m^3");
    file.WriteField(0, "pressure", grid, pressure, "Pa");
    EXPECT_THROW(file.WriteField(0, "wrong_size", grid, std::vector<double>(20), "1"), InputError);
    EXPECT_THROW(file.WriteField(0, "density", grid, density, "kg/m^3"), IoError)
        << "a field written twice";
  }
  StoredField field = RunFile::ReadField(path, 0, "pressure");
  EXPECT_EQ(field.grid.x0, grid.x0);
  EXPECT_EQ(field.grid.y0, grid.y0);
  EXPECT_EQ(field.grid.cell, grid.cell);
  EXPECT_EQ(field.grid.nx, 7);
  EXPECT_EQ(field.grid.ny, 3);
  EXPECT_EQ(field.units, "Pa");
  EXPECT_EQ(field.values, pressure);
  EXPECT_EQ(RunFile::ReadField(path, 0, "density").values, density);
  EXPECT_THAT(RunFile::FieldNames(path, 0), ::testing::UnorderedElementsAre("density", "pressure"));
  EXPECT_TRUE(RunFile::FieldNames(path, 1).empty());
  EXPECT_THROW(RunFile::ReadField(path, 1, "density"), IoError);

  // Stored (ny, nx) so that Python's f["fields/00000/pressure"][iy, ix] is the cell (ix, iy).
  H5::H5File file(path, H5F_ACC_RDONLY);
  hsize_t dims[2];
  file.openDataSet("/fields/00000/pressure").getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[0], 3u);
  EXPECT_EQ(dims[1], 7u);
}

// The flushed part of a run killed with SIGKILL (no destructor, no close) must stay readable.
void KillChildAfterWriting(const std::string& path, const RunFileOptions& options, int flushed_rows,
                           int more_rows) {
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunFile file = RunFile::Create(path, TestMeta(), options);
    for (int k = 0; k < flushed_rows; ++k) file.Append(RowFor(k));
    file.Flush();
    for (int k = flushed_rows; k < flushed_rows + more_rows; ++k) file.Append(RowFor(k));
    ::kill(::getpid(), SIGKILL);
    ::_exit(1);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
}

TEST_F(RunFileTest, KilledRunLeavesTheFlushedRowsReadable) {
  const std::string path = Path("killed.h5");
  // Only explicit flushes: exactly the 300 flushed rows are on disk, the 200 later ones not.
  RunFileOptions options;
  options.buffer_rows = 1 << 20;
  options.flush_seconds = 1e9;
  KillChildAfterWriting(path, options, 300, 200);
  std::vector<ForceLogRow> rows = RunFile::ReadSeries(path);
  ASSERT_EQ(rows.size(), 300u);
  for (int k = 0; k < 300; ++k) ExpectRowsEqual(rows[k], RowFor(k), k);
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_name"), AttributeValue("paper_A45_V0.1"));
}

TEST_F(RunFileTest, KilledRunWithDefaultFlushingKeepsAtLeastTheFlushedRows) {
  const std::string path = Path("killed.h5");
  // Default buffering: the writer flushes by itself every 256 rows, so a prefix of at least
  // the 500 flushed rows (and at most all 1500) survives, every value exact.
  KillChildAfterWriting(path, RunFileOptions{}, 500, 1000);
  std::vector<ForceLogRow> rows = RunFile::ReadSeries(path);
  ASSERT_GE(rows.size(), 500u);
  ASSERT_LE(rows.size(), 1500u);
  // Auto-flush at 256, the explicit flush at 500, then every 256 rows: 756, 1012, 1268 (a
  // timed flush, after 2 s, could only add rows).
  EXPECT_GE(rows.size(), 1268u);
  for (size_t k = 0; k < rows.size(); ++k) ExpectRowsEqual(rows[k], RowFor(k), k);
}

TEST_F(RunFileTest, AnotherProcessCanReadWhileTheRunIsWriting) {
  // h5dump stands for any independent reader (h5py): its own HDF5 library, default locking.
  if (std::system("h5dump --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no h5dump";
  const std::string path = Path("live.h5");
  const std::string out = Path("dump.txt");
  RunFile file = RunFile::Create(path, TestMeta());
  for (int k = 0; k < 100; ++k) file.Append(RowFor(k));
  file.Flush();
  const std::string command = "h5dump -H -d /series/step " + path + " > " + out + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(out);
  const std::string dump((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(dump, HasSubstr("( 100 ) / ( H5S_UNLIMITED )")) << dump;
  file.Append(RowFor(100));
  file.Close();
  EXPECT_EQ(RunFile::ReadSeries(path).size(), 101u);
}

TEST_F(RunFileTest, ReadingInTheSameProcessWhileWritingWorks) {
  const std::string path = Path("live.h5");
  RunFile file = RunFile::Create(path, TestMeta());
  for (int k = 0; k < 10; ++k) file.Append(RowFor(k));
  file.Flush();
  EXPECT_EQ(RunFile::ReadSeries(path).size(), 10u);
  file.Append(RowFor(10));
  file.Close();
  EXPECT_EQ(RunFile::ReadSeries(path).size(), 11u);
}

TEST_F(RunFileTest, SecondWriterOfTheSameFileIsRefused) {
  const std::string path = Path("run.h5");
  RunFile first = RunFile::Create(path, TestMeta());
  first.Append(RowFor(0));
  first.Flush();
  // Another process (record locks are per process) tries to write the same file.
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int code = 0;
    try {
      RunFile second = RunFile::Create(path, TestMeta());
    } catch (const IoError& e) {
      code = std::string(e.what()).find("another process is writing") != std::string::npos ? 3 : 4;
      if (code == 4) std::fprintf(stderr, "child: %s\n", e.what());
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "0: not refused, 4: refused with another message";
  first.Close();
  EXPECT_EQ(RunFile::ReadSeries(path).size(), 1u) << "the first run's file is untouched";
}

TEST_F(RunFileTest, CannotCreateNamesThePath) {
  const std::string path = Path("no_such_dir/run.h5");
  try {
    RunFile::Create(path, TestMeta());
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("cannot create"));
  }
}

TEST_F(RunFileTest, DiskFullIsAnErrorNamingThePath) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // Every write to /dev/full fails with ENOSPC: creation or the first flush must throw.
  try {
    RunFile file = RunFile::Create("/dev/full", TestMeta());
    for (int k = 0; k < 1000; ++k) file.Append(RowFor(k));
    file.Close();
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/full"));
  }
}

TEST_F(RunFileTest, ReadingANonHdf5FileIsAnIoError) {
  const std::string path = Path("not.h5");
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("this is not HDF5\n", f);
  std::fclose(f);
  EXPECT_THROW(RunFile::ReadSeries(path), IoError);
  EXPECT_THROW(RunFile::SnapshotCount(path), IoError);
  EXPECT_THROW(RunFile::ReadSeries(Path("missing.h5")), IoError);
}

TEST_F(RunFileTest, CloseIsIdempotentAndWritesAfterCloseThrow) {
  RunFile file = RunFile::Create(Path("run.h5"), TestMeta());
  file.Append(RowFor(0));
  file.Close();
  EXPECT_FALSE(file.is_open());
  EXPECT_NO_THROW(file.Close());
  EXPECT_THROW(file.Append(RowFor(1)), IoError);
  EXPECT_THROW(file.WriteSnapshot(TestSnapshot(1, false, 0.0)), IoError);
  EXPECT_EQ(RunFile::ReadSeries(Path("run.h5")).size(), 1u);
}

TEST_F(RunFileTest, MakeRunMetaFlattensTheScene) {
  Scene scene;
  scene.name = "demo";
  scene.seed = 42;
  scene.plate.angle = std::acos(-1.0) / 4.0;
  scene.analysis.fields = {"density", "inertial_number"};
  const std::string path = Path("run.h5");
  RunFile::Create(path, MakeRunMeta(scene, "0.1.0", 6.2e-5, 3000)).Close();
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_name"), AttributeValue("demo"));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "seed"), AttributeValue(int64_t{42}));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "grain_count"), AttributeValue(int64_t{3000}));
  // Degrees at the edge: pi/4 rad is 45 deg within a rounding or two.
  auto angle = RunFile::ReadMetaAttribute(path, "plate.angle", true);
  ASSERT_TRUE(angle && std::holds_alternative<double>(*angle));
  EXPECT_NEAR(std::get<double>(*angle), 45.0, 1e-12);
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "contact.stiffness", true), AttributeValue(1e5));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "analysis.fields", true),
            AttributeValue("density,inertial_number"));
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "plate.relax_steps", true),
            AttributeValue(int64_t{2000}));
}

TEST_F(RunFileTest, SnapshotFileRoundTripsWithAttributes) {
  const std::string path = Path("bed.h5");
  const Snapshot bed = TestSnapshot(50, false, 0.0);
  WriteSnapshotFile(path, bed, {{"key", "0123456789abcdef"}, {"format", "test"}});
  std::map<std::string, std::string> attributes;
  ExpectSnapshotsEqual(ReadSnapshotFile(path, &attributes), bed);
  EXPECT_EQ(attributes["key"], "0123456789abcdef");
  EXPECT_EQ(attributes["format"], "test");
}

// Issue 16: run.h5 is complete from its first byte: a writer killed at once after
// Create() leaves a file that is a readable furrow run file, and nothing is at the path
// before Create() returns.
TEST_F(RunFileTest, TheFileIsCompleteFromItsFirstByte) {
  const std::string path = Path("run.h5");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunFile file = RunFile::Create(path, TestMeta());
    ::raise(SIGKILL);  // no close, no flush: as kill -9
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_NO_THROW(CheckRunFile(path));
  EXPECT_EQ(RunFile::ReadSeries(path).size(), 0u);
  EXPECT_EQ(RunFile::ReadMetaAttribute(path, "scene_name"), AttributeValue("paper_A45_V0.1"));
  // The temporary name it was made under is gone (renamed into place).
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "run.h5");
  }
}

TEST_F(RunFileTest, CheckRunFileTellsWhatIsWrong) {
  const std::string good = Path("good.h5");
  RunFile::Create(good, TestMeta()).Close();
  EXPECT_NO_THROW(CheckRunFile(good));
  std::ofstream(Path("empty.h5")).close();
  std::ofstream(Path("text.h5")) << "not HDF5";
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(Path("cut.h5"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto why = [](const std::string& path) {
    try {
      CheckRunFile(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(why(Path("empty.h5")), HasSubstr("empty, not a furrow run file"));
  EXPECT_THAT(why(Path("text.h5")), HasSubstr("not an HDF5 file"));
  EXPECT_THAT(why(Path("cut.h5")), HasSubstr("truncated or damaged"));
  EXPECT_THAT(why(Path("none.h5")), HasSubstr("no such file"));
  // An HDF5 file of someone else's.
  H5::H5File(Path("other.h5"), H5F_ACC_TRUNC).close();
  EXPECT_THAT(why(Path("other.h5")), HasSubstr("not a furrow run file"));
}

// Issue 1: a file whose writes failed is closed once, with an error and without a crash,
// however the writer ends (here: Close(), then the destructor while nothing else is open).
TEST_F(RunFileTest, AFileThatCannotBeWrittenClosesWithoutACrash) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A file limited to its first 20 kB: its later writes fail as on a full disk.
    ::signal(SIGXFSZ, SIG_IGN);
    const std::string path = Path("limited.h5");
    int code = 0;
    try {
      RunFile file = RunFile::Create(path, TestMeta(), {.buffer_rows = 1});
      struct rlimit limit {};
      limit.rlim_cur = limit.rlim_max = 20000;
      ::setrlimit(RLIMIT_FSIZE, &limit);
      for (int k = 0; k < 200000; ++k) file.Append(RowFor(k));
      code = 4;  // no error at all
    } catch (const IoError& e) {
      code = std::string(e.what()).find(Path("limited.h5")) == 0 ? 0 : 5;
    }
    ::exit(code);  // the exit handlers run (HDF5's H5close too): they must not crash
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "4: no error, 5: an error not naming the path";
}

}  // namespace
}  // namespace furrow
