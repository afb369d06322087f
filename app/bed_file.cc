#include "app/bed_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "app/run_file.h"
#include "app/text_file.h"

namespace furrow {
namespace {

// At most this many problems are spelled out; the rest are counted.
constexpr int kShownProblems = 10;

// Problems found in one file, each "name:line: what".
class Problems {
 public:
  explicit Problems(std::string name) : name_(std::move(name)) {}
  void Add(int line, const std::string& what) {
    if (count_++ >= kShownProblems) return;
    if (!text_.empty()) text_.append("\n");
    text_.append(name_);
    if (line > 0) text_.append(":").append(std::to_string(line));
    text_.append(": ").append(what);
  }
  // Throws when anything was found.
  void ThrowIfAny() const {
    if (count_ == 0) return;
    std::string message = text_;
    if (count_ > kShownProblems) {
      message +=
          "\n" + name_ + ": ... and " + std::to_string(count_ - kShownProblems) + " more problems";
    }
    throw BedFileError(message);
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::string text_;
  int count_ = 0;
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Splits on any of `separators`, dropping empty pieces when `skip_empty`.
std::vector<std::string> Split(const std::string& s, const char* separators, bool skip_empty) {
  std::vector<std::string> out;
  std::string piece;
  for (char c : s) {
    if (std::strchr(separators, c)) {
      if (!skip_empty || !piece.empty()) out.push_back(Trim(piece));
      piece.clear();
    } else {
      piece += c;
    }
  }
  if (!skip_empty || !piece.empty()) out.push_back(Trim(piece));
  return out;
}

// A number, or nothing (the caller names the column in its message).
std::optional<double> ParseNumber(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end) return std::nullopt;
  return value;
}

std::string Format(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

// One grain as read, with the line it came from.
struct RawGrain {
  int line = 0;
  double x = 0.0, y = 0.0, radius = 0.0, vx = 0.0, vy = 0.0, omega = 0.0;
  uint32_t id = 0;
};

// Values must be finite and radii positive; grains inside the container and not overlapping
// one another or the walls beyond options.max_overlap of the smaller radius.
void CheckGrains(const std::vector<RawGrain>& grains, const Scene& scene,
                 const BedFileOptions& options, Problems& problems) {
  const double width = scene.container.width, height = scene.container.height;
  const double f = options.max_overlap > 0.0 ? options.max_overlap : scene.watchdog.max_overlap;
  double r_max = 0.0;
  for (const RawGrain& g : grains) {
    if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.radius) ||
        !std::isfinite(g.vx) || !std::isfinite(g.vy) || !std::isfinite(g.omega)) {
      problems.Add(g.line, "a value is not finite (nan or inf)");
      continue;
    }
    if (g.radius <= 0.0) {
      problems.Add(g.line, "radius " + Format(g.radius) + " m is not > 0");
      continue;
    }
    r_max = std::max(r_max, g.radius);
    if (g.x < 0.0 || g.x > width || g.y < 0.0 || g.y > height) {
      problems.Add(g.line, "grain at (" + Format(g.x) + ", " + Format(g.y) +
                               ") m is outside the container [0, " + Format(width) + "] x [0, " +
                               Format(height) + "] m");
    } else if (g.x - g.radius < -f * g.radius || g.x + g.radius > width + f * g.radius ||
               g.y - g.radius < -f * g.radius) {
      problems.Add(g.line, "grain at (" + Format(g.x) + ", " + Format(g.y) + ") m, radius " +
                               Format(g.radius) + " m, cuts into a wall by more than " + Format(f) +
                               " of its radius");
    }
  }
  if (grains.empty()) problems.Add(0, "no grains");
  problems.ThrowIfAny();
  // Pairs through a grid of cells two largest radii wide: O(N).
  const double cell = 2.0 * r_max;
  std::unordered_map<int64_t, std::vector<int>> cells;
  auto key = [](int64_t cx, int64_t cy) { return cx * 1000003 + cy; };
  for (size_t k = 0; k < grains.size(); ++k) {
    cells[key(int64_t(grains[k].x / cell), int64_t(grains[k].y / cell))].push_back(int(k));
  }
  for (size_t a = 0; a < grains.size(); ++a) {
    const RawGrain& ga = grains[a];
    const int64_t cx = int64_t(ga.x / cell), cy = int64_t(ga.y / cell);
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = cells.find(key(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (int b : it->second) {
          if (b <= int(a)) continue;
          const RawGrain& gb = grains[b];
          const double dist = std::hypot(gb.x - ga.x, gb.y - ga.y);
          const double overlap = ga.radius + gb.radius - dist;
          const double r_min = std::min(ga.radius, gb.radius);
          if (overlap > f * r_min) {
            problems.Add(gb.line, "grain overlaps the grain of line " + std::to_string(ga.line) +
                                      " by " + Format(overlap / r_min) +
                                      " of the smaller radius (allowed: " + Format(f) + ")");
          }
        }
      }
    }
  }
  problems.ThrowIfAny();
}

Snapshot ToSnapshot(const std::vector<RawGrain>& grains, const Scene& scene) {
  Snapshot s;
  s.container_width = scene.container.width;
  s.container_height = scene.container.height;
  s.grain_density = scene.grains.density;
  for (const RawGrain& g : grains) {
    s.id.push_back(g.id);
    s.x.push_back(g.x);
    s.y.push_back(g.y);
    s.radius.push_back(g.radius);
    s.mass.push_back(scene.grains.density * M_PI * g.radius * g.radius);
    s.vx.push_back(g.vx);
    s.vy.push_back(g.vy);
    s.omega.push_back(g.omega);
  }
  s.dx.assign(grains.size(), 0.0);
  s.dy.assign(grains.size(), 0.0);
  s.free_surface = FreeSurfaceHeight(s, scene.container.width, scene.grains.mean_radius);
  return s;
}

// A bed of a million grains is ~100 MB of CSV; a bed file is read with a bound of 1 GB and
// never from a device or a pipe (/dev/zero would be read for ever).
std::string ReadText(const std::string& path) {
  constexpr int64_t kLargestBedFile = int64_t(1) << 30;
  std::string text;
  if (const std::string why = ReadBoundedFile(path, kLargestBedFile, "bed file", &text); !why.empty()) {
    throw BedFileError(path + ": " + why);
  }
  return text;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

Snapshot ParseBedCsv(const std::string& text, const std::string& name, const Scene& scene,
                     const BedFileOptions& options) {
  Problems problems(name);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::map<std::string, int> column;  // name -> index
  size_t columns = 0;
  std::vector<RawGrain> grains;
  const char* const kNames[] = {"x", "y", "radius", "vx", "vy", "omega"};
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = Split(trimmed, ",", false);
    if (column.empty()) {
      for (size_t k = 0; k < fields.size(); ++k) column[fields[k]] = int(k);
      columns = fields.size();
      for (const char* required : {"x", "y", "radius"}) {
        if (!column.count(required)) {
          problems.Add(number, std::string("the header has no column '") + required +
                                   "' (it must name x, y, radius and may name vx, vy, omega)");
        }
      }
      problems.ThrowIfAny();
      continue;
    }
    if (fields.size() != columns) {
      problems.Add(number, std::to_string(fields.size()) + " fields; the header has " +
                               std::to_string(columns));
      continue;
    }
    RawGrain g;
    g.line = number;
    g.id = uint32_t(grains.size());
    double* targets[] = {&g.x, &g.y, &g.radius, &g.vx, &g.vy, &g.omega};
    bool ok = true;
    for (int k = 0; k < 6; ++k) {
      auto it = column.find(kNames[k]);
      if (it == column.end()) continue;
      const std::optional<double> v = ParseNumber(fields[it->second]);
      if (!v) {
        problems.Add(number,
                     std::string(kNames[k]) + ": '" + fields[it->second] + "' is not a number");
        ok = false;
        break;
      }
      *targets[k] = *v;
    }
    if (ok) grains.push_back(g);
  }
  if (column.empty()) problems.Add(0, "no header row (x,y,radius[,vx,vy,omega])");
  problems.ThrowIfAny();
  CheckGrains(grains, scene, options, problems);
  return ToSnapshot(grains, scene);
}

Snapshot ParseLammpsDataBed(const std::string& text, const std::string& name, const Scene& scene,
                            const BedFileOptions& options) {
  Problems problems(name);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  enum class Section { kHeader, kAtoms, kVelocities, kOther } section = Section::kHeader;
  bool saw_atoms = false, header_line = true;
  std::vector<RawGrain> grains;
  std::unordered_map<int64_t, size_t> by_id;  // LAMMPS id -> index in grains
  while (std::getline(in, line)) {
    ++number;
    if (header_line) {  // the first line of a data file is a title
      header_line = false;
      continue;
    }
    std::string content = line.substr(0, line.find('#'));
    const std::string trimmed = Trim(content);
    if (trimmed.empty()) continue;
    const std::vector<std::string> words = Split(trimmed, " \t", true);
    // A section keyword stands alone on its line (with an optional style comment).
    if (std::isalpha(static_cast<unsigned char>(words[0][0])) && words.size() == 1) {
      if (words[0] == "Atoms") {
        const size_t hash = line.find('#');
        const std::string style = hash == std::string::npos ? "" : Trim(line.substr(hash + 1));
        if (!style.empty() && style != "sphere") {
          problems.Add(number, "Atoms section of atom_style '" + style +
                                   "'; furrow reads atom_style sphere");
          problems.ThrowIfAny();
        }
        section = Section::kAtoms;
        saw_atoms = true;
      } else if (words[0] == "Velocities") {
        section = Section::kVelocities;
      } else {
        section = Section::kOther;
      }
      continue;
    }
    if (section == Section::kHeader || section == Section::kOther) continue;
    std::vector<double> v;
    bool ok = true;
    for (const std::string& w : words) {
      const std::optional<double> d = ParseNumber(w);
      if (!d) {
        problems.Add(number, "'" + w + "' is not a number");
        ok = false;
        break;
      }
      v.push_back(*d);
    }
    if (!ok) continue;
    if (section == Section::kAtoms) {
      // id type diameter density x y z [ix iy iz]
      if (v.size() != 7 && v.size() != 10) {
        problems.Add(number, std::to_string(v.size()) +
                                 " columns; atom_style sphere has 7 (id type diameter density "
                                 "x y z) or 10 (with image flags)");
        continue;
      }
      if (v[1] != 1.0) continue;  // not a grain (the plate, other bodies)
      if (v[3] != scene.grains.density) {
        problems.Add(number, "density " + Format(v[3]) +
                                 " kg/m^3 is not the scene's "
                                 "grains.density " +
                                 Format(scene.grains.density) +
                                 " (furrow gives every grain the scene's density)");
        continue;
      }
      RawGrain g;
      g.line = number;
      g.id = uint32_t(v[0] - 1.0);  // LAMMPS ids start at 1
      g.radius = 0.5 * v[2];
      g.x = v[4];
      g.y = v[5];
      if (v[0] < 1.0 || v[0] != std::floor(v[0]) || by_id.count(int64_t(v[0]))) {
        problems.Add(number, "atom id " + Format(v[0]) + " is not a new positive integer");
        continue;
      }
      by_id[int64_t(v[0])] = grains.size();
      grains.push_back(g);
    } else {
      // id vx vy vz wx wy wz
      if (v.size() != 7) {
        problems.Add(number, std::to_string(v.size()) +
                                 " columns; atom_style sphere velocities have 7 (id vx vy vz wx "
                                 "wy wz)");
        continue;
      }
      auto it = by_id.find(int64_t(v[0]));
      if (it == by_id.end()) continue;  // a skipped atom, or an id the Atoms section lacks
      RawGrain& g = grains[it->second];
      g.vx = v[1];
      g.vy = v[2];
      g.omega = v[6];
      if (!std::isfinite(g.vx) || !std::isfinite(g.vy) || !std::isfinite(g.omega)) {
        problems.Add(number, "a velocity is not finite (nan or inf)");
      }
    }
  }
  if (!saw_atoms) problems.Add(0, "no Atoms section (a LAMMPS data file, atom_style sphere)");
  problems.ThrowIfAny();
  CheckGrains(grains, scene, options, problems);
  return ToSnapshot(grains, scene);
}

Snapshot ReadBedFile(const std::string& path, const Scene& scene, const BedFileOptions& options) {
  // "run.h5:N" names snapshot N of a run file.
  std::string file = path;
  int index = -1;
  const size_t colon = path.rfind(':');
  if (colon != std::string::npos && EndsWith(path.substr(0, colon), ".h5")) {
    file = path.substr(0, colon);
    const std::optional<double> n = ParseNumber(path.substr(colon + 1));
    if (!n || *n < 0 || *n != std::floor(*n)) {
      throw BedFileError(path + ": after ':' a snapshot index (0, 1, ...) was expected");
    }
    index = int(*n);
  }
  if (EndsWith(file, ".h5")) {
    Snapshot s;
    try {
      if (index >= 0) {
        s = RunFile::ReadSnapshot(file, index);
      } else {
        try {
          s = ReadSnapshotFile(file, nullptr);
        } catch (const IoError&) {
          s = RunFile::ReadSnapshot(file, 0);  // a run.h5: its first snapshot
        }
      }
    } catch (const std::exception& e) {
      throw BedFileError(path +
                         ": not a furrow snapshot (a bed-cache file or run.h5[:N]): " + e.what());
    }
    std::vector<RawGrain> grains(s.x.size());
    for (size_t k = 0; k < grains.size(); ++k) {
      auto at = [&](const std::vector<double>& v) {
        return v.size() == grains.size() ? v[k] : 0.0;
      };
      grains[k] = {
          int(k + 1), s.x[k],   s.y[k],      s.radius[k],
          at(s.vx),   at(s.vy), at(s.omega), s.id.size() == grains.size() ? s.id[k] : uint32_t(k)};
    }
    // Lines are grain numbers here (1 = the first grain of the snapshot).
    Problems problems(path + " (grain)");
    CheckGrains(grains, scene, options, problems);
    return ToSnapshot(grains, scene);
  }
  const std::string text = ReadText(file);
  if (EndsWith(file, ".csv")) return ParseBedCsv(text, file, scene, options);
  return ParseLammpsDataBed(text, file, scene, options);
}

PreparedBed LoadBedFile(const Scene& scene) {
  PreparedBed bed;
  bed.grains = ReadBedFile(scene.bed.file, scene);
  bed.free_surface = bed.grains.free_surface;
  bed.packing_fraction = BulkPackingFraction(bed.grains, scene.container.width,
                                             scene.grains.mean_radius, bed.free_surface);
  bed.settled = true;
  bed.note = "bed read from " + scene.bed.file;
  return bed;
}

}  // namespace furrow
