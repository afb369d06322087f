#include "app/bed_cache.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/run_file.h"
#include "engine/fnv1a.h"
#include "engine/model.h"
#include "tests/app/test_folder.h"

namespace furrow {
namespace {

using ::testing::HasSubstr;

class BedCacheTest : public testing_support::TestFolder {
 protected:
  std::string Dir() const { return (dir_ / "cache").string(); }
};

PreparedBed TestBed(int n) {
  PreparedBed prepared;
  Snapshot& bed = prepared.grains;
  bed.container_width = 0.6;
  bed.container_height = 0.3;
  bed.free_surface = 0.2;
  bed.grain_density = 2550.0;
  for (int k = 0; k < n; ++k) {
    bed.id.push_back(k);
    bed.x.push_back(0.005 + 0.01 * (k % 60));
    bed.y.push_back(0.005 + 0.01 * (k / 60));
    bed.vx.push_back(1e-6 * std::sin(k));
    bed.vy.push_back(-1e-6 * std::cos(k));
    bed.omega.push_back(1e-4 * k);
    bed.radius.push_back(0.004 + 2e-6 * (k % 1000));
    bed.mass.push_back(2550.0 * M_PI * bed.radius.back() * bed.radius.back());
    bed.dx.push_back(0.0);
    bed.dy.push_back(0.0);
    // A loaded contact with the next grain and, for the first row, with the floor.
    if (k + 1 < n) prepared.history.push_back({uint32_t(k), uint32_t(k + 1), 1e-7 * (k % 7)});
    if (k < 60) prepared.history.push_back({uint32_t(k), 0xFFFFFFF3u, -2e-7});
  }
  prepared.settle_time = 1.25;
  prepared.note = "test bed";
  return prepared;
}

void ExpectSameBed(const PreparedBed& pa, const PreparedBed& pb) {
  const Snapshot& a = pa.grains;
  const Snapshot& b = pb.grains;
  ASSERT_EQ(pa.history.size(), pb.history.size());
  for (size_t k = 0; k < pa.history.size(); ++k) {
    EXPECT_EQ(pa.history[k].a, pb.history[k].a);
    EXPECT_EQ(pa.history[k].b, pb.history[k].b);
    EXPECT_EQ(pa.history[k].xi, pb.history[k].xi);
  }
  EXPECT_EQ(pa.settle_time, pb.settle_time);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.free_surface, b.free_surface);
  EXPECT_EQ(a.container_width, b.container_width);
  EXPECT_EQ(a.grain_density, b.grain_density);
}

TEST(Fnv1a64, MatchesPublishedTestVectors) {
  // Reference values of the FNV-1a 64-bit hash (Fowler, Noll, Vo; draft-eastlake-fnv).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(BedCacheKey, IsSixteenHexDigitsAndStable) {
  Scene scene;
  const std::string key = BedCacheKey(scene);
  EXPECT_EQ(key.size(), 16u);
  EXPECT_EQ(key.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(BedCacheKey(Scene{}), key);
  // The canonical text prints every double with 17 significant digits.
  EXPECT_THAT(BedCacheCanonicalText(scene), HasSubstr("grains.radius = 0.0050000000000000001\n"));
  EXPECT_THAT(BedCacheCanonicalText(scene), HasSubstr("seed = 1\n"));
}

TEST(BedCacheKey, ChangesWithWhatShapesTheBed) {
  const std::string base = BedCacheKey(Scene{});
  auto key_with = [](auto change) {
    Scene scene;
    change(scene);
    return BedCacheKey(scene);
  };
  EXPECT_NE(key_with([](Scene& s) { s.seed = 2; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.grains.mean_radius = 0.0050000000000001; }), base)
      << "a change in the 14th significant digit of a grain parameter";
  EXPECT_NE(key_with([](Scene& s) { s.grains.polydispersity = 0.1; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.grains.density = 2500.0; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.contact.normal_stiffness = 2e5; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.contact.restitution = 0.9; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.contact.tangential_damping = 0.0; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.container.width = 0.8; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.bed.depth = 0.15; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.bed.settle_friction = 0.1; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.time.dt = 5e-5; }), base);
  EXPECT_NE(key_with([](Scene& s) { s.time.dt_fraction = 0.05; }), base);
}

TEST(BedCacheKey, IgnoresWhatComesAfterTheBed) {
  const std::string base = BedCacheKey(Scene{});
  auto key_with = [](auto change) {
    Scene scene;
    change(scene);
    return BedCacheKey(scene);
  };
  EXPECT_EQ(key_with([](Scene& s) { s.plate.speed = 0.02; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.plate.angle = 0.5; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.plate.depth = 0.05; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.render.enabled = true; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.render.width = 640; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.render.colormap = "magma"; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.analysis.fields = {"inertial_number"}; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.output.log_interval = 1e-2; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.name = "other"; }), base);
  EXPECT_EQ(key_with([](Scene& s) { s.bed.cache_dir = "/elsewhere"; }), base);
}

TEST_F(BedCacheTest, SaveThenLoadGivesTheSameBed) {
  const PreparedBed bed = TestBed(3000);
  const std::string key = BedCacheKey(Scene{});
  std::ostringstream warnings;
  EXPECT_FALSE(LoadCachedBed(Dir(), key, warnings).has_value()) << "nothing cached yet";
  EXPECT_EQ(warnings.str(), "") << "a missing cache is not worth a warning";
  ASSERT_TRUE(SaveCachedBed(Dir(), key, bed, "settings", warnings)) << warnings.str();
  std::optional<PreparedBed> loaded = LoadCachedBed(Dir(), key, warnings);
  ASSERT_TRUE(loaded.has_value()) << warnings.str();
  ExpectSameBed(*loaded, bed);
  EXPECT_EQ(warnings.str(), "");
  // Only the final file is left: the temporary was renamed.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(Dir())) {
    ++files;
    EXPECT_EQ(entry.path().filename().string(), "bed-" + key + ".h5");
  }
  EXPECT_EQ(files, 1);
}

TEST_F(BedCacheTest, CorruptFileIsIgnoredWithAWarning) {
  const std::string key = "00000000deadbeef";
  std::filesystem::create_directories(Dir());
  {
    std::ofstream out(BedCachePath(Dir(), key));
    out << "garbage, not HDF5";
  }
  std::ostringstream warnings;
  EXPECT_FALSE(LoadCachedBed(Dir(), key, warnings).has_value());
  EXPECT_THAT(warnings.str(), HasSubstr("warning"));
  EXPECT_THAT(warnings.str(), HasSubstr(BedCachePath(Dir(), key)));
  EXPECT_THAT(warnings.str(), HasSubstr("rebuilt"));
  // Rebuilding replaces it.
  ASSERT_TRUE(SaveCachedBed(Dir(), key, TestBed(10), "settings", warnings));
  EXPECT_TRUE(LoadCachedBed(Dir(), key, warnings).has_value());
}

TEST_F(BedCacheTest, TruncatedFileIsIgnoredWithAWarning) {
  const std::string key = "0000000000000abc";
  ASSERT_TRUE(SaveCachedBed(Dir(), key, TestBed(3000), "settings", std::cerr));
  const std::string path = BedCachePath(Dir(), key);
  // Cut the file at several lengths: every one must be refused (or read consistently), none
  // may crash.
  const auto size = std::filesystem::file_size(path);
  std::string bytes(size, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(bytes.data(), static_cast<std::streamsize>(size));
  }
  for (double fraction : {0.0, 0.01, 0.1, 0.5, 0.9, 0.999}) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(size * fraction));
    }
    std::ostringstream warnings;
    std::optional<PreparedBed> loaded = LoadCachedBed(Dir(), key, warnings);
    EXPECT_FALSE(loaded.has_value()) << "fraction " << fraction;
    EXPECT_THAT(warnings.str(), HasSubstr("ignoring")) << "fraction " << fraction;
  }
}

TEST_F(BedCacheTest, FileUnderAnotherKeyIsIgnored) {
  ASSERT_TRUE(SaveCachedBed(Dir(), "1111111111111111", TestBed(10), "settings", std::cerr));
  std::filesystem::rename(BedCachePath(Dir(), "1111111111111111"),
                          BedCachePath(Dir(), "2222222222222222"));
  std::ostringstream warnings;
  EXPECT_FALSE(LoadCachedBed(Dir(), "2222222222222222", warnings).has_value());
  EXPECT_THAT(warnings.str(), HasSubstr("saved under key 1111111111111111"));
}

TEST_F(BedCacheTest, InconsistentBedIsIgnored) {
  PreparedBed bed = TestBed(10);
  bed.grains.radius[3] = 0.0;
  ASSERT_TRUE(SaveCachedBed(Dir(), "3333333333333333", bed, "settings", std::cerr));
  std::ostringstream warnings;
  EXPECT_FALSE(LoadCachedBed(Dir(), "3333333333333333", warnings).has_value());
  EXPECT_THAT(warnings.str(), HasSubstr("grain 3"));
}

TEST_F(BedCacheTest, UnwritableDirectoryIsAWarningNotAnError) {
  // A directory below a regular file cannot be created.
  std::filesystem::create_directories(dir_);
  { std::ofstream out(dir_ / "file"); }
  std::ostringstream warnings;
  EXPECT_FALSE(SaveCachedBed((dir_ / "file" / "cache").string(), "4444444444444444", TestBed(5),
                             "settings", warnings));
  EXPECT_THAT(warnings.str(), HasSubstr("not cached"));
}

TEST_F(BedCacheTest, ParallelWritersNeverExposeAHalfWrittenFile) {
  const std::string key = "5555555555555555";
  const PreparedBed bed = TestBed(5000);
  ASSERT_TRUE(SaveCachedBed(Dir(), key, bed, "settings", std::cerr));
  // Two other processes rewrite the same entry while this one keeps reading it.
  pid_t writers[2];
  for (pid_t& writer : writers) {
    writer = fork();
    ASSERT_GE(writer, 0);
    if (writer == 0) {
      bool ok = true;
      for (int k = 0; k < 15; ++k) ok = SaveCachedBed(Dir(), key, bed, "settings", std::cerr) && ok;
      _exit(ok ? 0 : 1);
    }
  }
  int reads = 0;
  int running = 2;
  while (running > 0) {
    std::ostringstream warnings;
    std::optional<PreparedBed> loaded = LoadCachedBed(Dir(), key, warnings);
    ASSERT_TRUE(loaded.has_value()) << warnings.str();
    ASSERT_EQ(loaded->grains.x.size(), bed.grains.x.size());
    ASSERT_EQ(loaded->grains.x, bed.grains.x);
    ++reads;
    running = 0;
    for (pid_t writer : writers) {
      if (writer > 0 && waitpid(writer, nullptr, WNOHANG) == 0) ++running;
    }
  }
  EXPECT_GT(reads, 1);
}

TEST(BedCacheDir, OverrideThenXdgThenHome) {
  const char* old_xdg = std::getenv("XDG_CACHE_HOME");
  const char* old_home = std::getenv("HOME");
  const std::string saved_xdg = old_xdg ? old_xdg : "";
  const std::string saved_home = old_home ? old_home : "";
  Scene scene;
  setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(BedCacheDir(CompileModel(scene)), "/tmp/xdg/furrow");
  setenv("XDG_CACHE_HOME", "relative/is/ignored", 1);
  EXPECT_EQ(BedCacheDir(CompileModel(scene)), "/home/someone/.cache/furrow");
  unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(BedCacheDir(CompileModel(scene)), "/home/someone/.cache/furrow");
  scene.bed.cache_dir = "my_cache";
  EXPECT_EQ(BedCacheDir(CompileModel(scene)), "my_cache");
  scene.bed.cache_dir = "";
  unsetenv("HOME");
  EXPECT_EQ(BedCacheDir(CompileModel(scene)), "");
  if (old_xdg) setenv("XDG_CACHE_HOME", saved_xdg.c_str(), 1);
  if (old_home) setenv("HOME", saved_home.c_str(), 1);
}

}  // namespace
}  // namespace furrow
