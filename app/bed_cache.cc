#include "app/bed_cache.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <system_error>
#include <thread>

#include "app/bed_file.h"
#include "app/interrupt.h"
#include "app/run_file.h"
#include "app/scene_schema.h"
#include "engine/fnv1a.h"

namespace furrow {
namespace {

// Bumped whenever the saved layout or the meaning of a cached bed changes.
// v3: the bed keeps every contact's spring (PreparedBed::history), seated under the run's
// friction; v2 beds (positions only) are prepared again.
// v4: the pair kernel's fused multiply-adds are explicit and the pour's grains are stored
// column by column (engine/bed.cc): beds of v3 are the same physics, other round-off.
constexpr const char* kBedCacheFormat = "furrow bed v4";

void Line(std::string& out, const char* name, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", value);
  out += name;
  out += " = ";
  out += text;
  out += '\n';
}

void Line(std::string& out, const char* name, const std::string& value) {
  out += name;
  out += " = \"";
  out += value;
  out += "\"\n";
}

void Line(std::string& out, const char* name, int64_t value) {
  out += name;
  out += " = ";
  out += std::to_string(value);
  out += '\n';
}

// What makes a cached bed usable: arrays of one length, finite, positive radii and masses.
std::string CheckBed(const Snapshot& bed) {
  const size_t n = bed.x.size();
  if (n == 0) return "no grains";
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(bed.x[k]) || !std::isfinite(bed.y[k]) || !std::isfinite(bed.vx[k]) ||
        !std::isfinite(bed.vy[k]) || !std::isfinite(bed.omega[k])) {
      return "grain " + std::to_string(k) + " has a non-finite position or velocity";
    }
    if (!(bed.radius[k] > 0.0) || !(bed.mass[k] > 0.0)) {
      return "grain " + std::to_string(k) + " has a radius or mass <= 0";
    }
  }
  return "";
}

}  // namespace

// Every setting that shapes the prepared bed: the seed and the grain, contact, container,
// bed and time tables (from the scene schema, so a new setting cannot be forgotten),
// without the cache's own location and switch.
std::string BedCacheCanonicalText(const Scene& s) {
  std::string text;
  Line(text, "format", std::string(kBedCacheFormat));
  Line(text, "version", std::string(FURROW_VERSION));
  for (const auto& [key, value] : SceneSettings(s)) {
    const std::string table = key.substr(0, key.find('.'));
    const bool shapes_bed = key == "seed" || table == "grains" || table == "contact" ||
                            table == "container" || table == "bed" || table == "time";
    if (!shapes_bed || key == "bed.cache" || key == "bed.cache_dir") continue;
    std::visit([&](const auto& v) { Line(text, key.c_str(), v); }, value);
  }
  return text;
}

std::string BedCacheKey(const Scene& scene) {
  char text[24];
  std::snprintf(text, sizeof(text), "%016llx",
                static_cast<unsigned long long>(Fnv1a64(BedCacheCanonicalText(scene))));
  return text;
}

std::string BedCacheDir(const Model& model) {
  if (!model.bed.cache_dir.empty()) return model.bed.cache_dir;
  // XDG base directory spec: a relative XDG_CACHE_HOME is invalid and ignored.
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && xdg[0] == '/') return std::string(xdg) + "/furrow";
  const char* home = std::getenv("HOME");
  if (home && home[0] != '\0') return std::string(home) + "/.cache/furrow";
  return "";
}

std::string BedCachePath(const std::string& dir, const std::string& key) {
  return (std::filesystem::path(dir) / ("bed-" + key + ".h5")).string();
}

std::optional<PreparedBed> LoadCachedBed(const std::string& dir, const std::string& key,
                                         std::ostream& warnings) {
  if (dir.empty()) return std::nullopt;
  const std::string path = BedCachePath(dir, key);
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return std::nullopt;
  try {
    std::map<std::string, std::string> attributes;
    PreparedBed prepared;
    prepared.grains = ReadSnapshotFile(path, &attributes, &prepared.history);
    const Snapshot& bed = prepared.grains;
    if (attributes["format"] != kBedCacheFormat) {
      warnings << "furrow: warning: ignoring the cached bed " << path << ": format '"
               << attributes["format"] << "', expected '" << kBedCacheFormat
               << "'; the bed is rebuilt\n";
      return std::nullopt;
    }
    if (attributes["key"] != key) {
      warnings << "furrow: warning: ignoring the cached bed " << path << ": it was saved under key "
               << attributes["key"] << "; the bed is rebuilt\n";
      return std::nullopt;
    }
    if (std::string problem = CheckBed(bed); !problem.empty()) {
      warnings << "furrow: warning: ignoring the cached bed " << path << ": " << problem
               << "; the bed is rebuilt\n";
      return std::nullopt;
    }
    prepared.free_surface = bed.free_surface;
    prepared.settled = true;
    prepared.from_cache = true;
    prepared.settle_time = std::strtod(attributes["settle_time_s"].c_str(), nullptr);
    prepared.note = "prepared bed from the cache " + path + " (" + attributes["note"] + ")";
    return prepared;
  } catch (const std::exception& e) {
    warnings << "furrow: warning: ignoring the unreadable cached bed (" << e.what()
             << "); the bed is rebuilt\n";
    return std::nullopt;
  }
}

bool SaveCachedBed(const std::string& dir, const std::string& key, const PreparedBed& bed,
                   const std::string& settings, std::ostream& warnings) {
  if (dir.empty()) {
    warnings << "furrow: warning: no cache directory (set bed.cache_dir, XDG_CACHE_HOME or "
                "HOME); the prepared bed is not cached\n";
    return false;
  }
  static std::atomic<int> counter{0};
  const std::string path = BedCachePath(dir, key);
  const std::string temporary =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  try {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw IoError(dir + ": cannot create the cache directory: " + error.message());
    char settle_time[32];
    std::snprintf(settle_time, sizeof settle_time, "%.17g", bed.settle_time);
    WriteSnapshotFile(temporary, bed.grains,
                      {{"format", kBedCacheFormat},
                       {"key", key},
                       {"version", FURROW_VERSION},
                       {"settings", settings},
                       {"settle_time_s", settle_time},
                       {"note", bed.note}},
                      &bed.history);
    // rename() is atomic on one file system: readers see the old file or the whole new one.
    std::filesystem::rename(temporary, path, error);
    if (error) throw IoError(path + ": cannot rename the cache file: " + error.message());
    return true;
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    warnings << "furrow: warning: the prepared bed is not cached: " << e.what() << "\n";
    return false;
  }
}

std::string BedCacheLockPath(const std::string& dir, const std::string& key) {
  return (std::filesystem::path(dir) / ("bed-" + key + ".lock")).string();
}

BedCacheLock::BedCacheLock(const std::string& dir, const std::string& key, std::ostream& warnings) {
  if (dir.empty()) return;
  const std::string path = BedCacheLockPath(dir, key);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    warnings << "furrow: warning: cannot open the bed lock " << path << ": " << std::strerror(errno)
             << "; settling without it\n";
    return;
  }
  // Polled rather than blocking, so that Ctrl-C stops a process waiting for another's bed.
  constexpr auto kPoll = std::chrono::milliseconds(20);
  while (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK && errno != EINTR) {
      warnings << "furrow: warning: cannot lock " << path << ": " << std::strerror(errno)
               << "; settling without the lock\n";
      ::close(fd);
      return;
    }
    if (InterruptRequested()) {
      ::close(fd);
      return;
    }
    std::this_thread::sleep_for(kPoll);
  }
  fd_ = fd;
}

BedCacheLock::~BedCacheLock() {
  // Closing the only descriptor releases the flock.
  if (fd_ >= 0) ::close(fd_);
}

PreparedBed ObtainBed(const Scene& scene, const Model& model, const SettleProgress& progress) {
  if (!model.bed.file.empty()) return LoadBedFile(scene);  // neither settled nor cached
  const std::string dir = model.bed.cache ? BedCacheDir(model) : "";
  const std::string key = BedCacheKey(scene);
  // Of several processes that need this bed at once, one settles it, the others wait, then read.
  std::optional<BedCacheLock> lock;
  if (!dir.empty()) lock.emplace(dir, key);
  if (!dir.empty()) {
    if (std::optional<PreparedBed> cached = LoadCachedBed(dir, key)) {
      cached->packing_fraction = BulkPackingFraction(
          cached->grains, model.width, model.grains.mean_radius, cached->free_surface);
      return std::move(*cached);
    }
  }
  PreparedBed bed = PrepareBed(model, progress);
  if (!dir.empty() && bed.settled) SaveCachedBed(dir, key, bed, BedCacheCanonicalText(scene));
  return bed;
}

BedSource CachedBedSource(const Scene& scene) {
  return [scene](const Model& model, const SettleProgress& progress) {
    return ObtainBed(scene, model, progress);
  };
}

}  // namespace furrow
