#include "app/lammps_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "app/scene_file.h"
#include "app/text_file.h"
#include "engine/model.h"
#include "engine/plate.h"

namespace furrow {
namespace {

[[noreturn]] void Fail(const std::string& name, int line, const std::string& what) {
  throw LammpsImportError(name + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

template <class T>
bool Parse(const std::string& text, T& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end;
}

double Number(const std::string& text, const std::string& name, int line, const char* what) {
  double v = 0.0;
  if (!Parse(text, v)) Fail(name, line, std::string(what) + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) Fail(name, line, std::string(what) + " is not finite (" + text + ")");
  return v;
}

int64_t Integer(const std::string& text, const std::string& name, int line, const char* what) {
  int64_t v = 0;
  if (!Parse(text, v)) Fail(name, line, std::string(what) + ": '" + text + "' is not an integer");
  return v;
}

// LAMMPS's log and dumps of a large run are big, but never a device or a pipe.
std::string ReadText(const std::string& path) {
  constexpr int64_t kLargestLammpsFile = int64_t(4) << 30;  // 4 GB
  std::string text;
  if (const std::string why = ReadBoundedFile(path, kLargestLammpsFile, "LAMMPS output file", &text); !why.empty()) {
    Fail(path, 0, why);
  }
  return text;
}

}  // namespace

LammpsExportInfo ParseLammpsExportInfo(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    Fail(name, 0, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "furrow-lammps-export 1") {
    Fail(name, 0, "not a furrow export (format \"furrow-lammps-export 1\" expected)");
  }
  LammpsExportInfo info;
  try {
    info.furrow_version = j.value("furrow_version", "");
    info.scene_path = j.value("scene_path", "");
    info.scene_text = j.at("scene_text").get<std::string>();
    info.overrides = j.value("overrides", std::vector<std::string>{});
    info.seed = j.at("seed").get<uint64_t>();
    info.dt = j.at("dt").get<double>();
    info.free_surface = j.at("free_surface").get<double>();
    // NaN (a bed too small for a bulk window) is written as null.
    info.packing_fraction = j.contains("packing_fraction") && j["packing_fraction"].is_number()
                                ? j["packing_fraction"].get<double>()
                                : std::numeric_limits<double>::quiet_NaN();
    info.bed_grains = j.at("bed_grains").get<int64_t>();
    info.bed_note = j.value("bed_note", "");
    info.relax_steps = j.at("relax_steps").get<int64_t>();
    info.plow_steps = j.at("plow_steps").get<int64_t>();
    info.log_every = j.at("log_every").get<int64_t>();
    info.snapshot_steps = j.at("snapshot_steps").get<std::vector<int64_t>>();
    info.plate_discs = j.at("plate_discs").get<int>();
  } catch (const nlohmann::json::exception& e) {
    Fail(name, 0, std::string("missing or wrong entry: ") + e.what());
  }
  if (!(info.dt > 0.0)) Fail(name, 0, "dt must be > 0");
  return info;
}

std::vector<ForceLogRow> ParseLammpsRows(const std::string& text, const std::string& name) {
  std::vector<ForceLogRow> rows;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> w = Words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w.size() != 6) {
      Fail(name, number,
           std::to_string(w.size()) +
               " fields; a row has 6 (time plate_x drag lift kinetic_energy step)");
    }
    ForceLogRow row;
    row.time = Number(w[0], name, number, "time");
    row.plate_x = Number(w[1], name, number, "plate_x");
    row.drag = Number(w[2], name, number, "drag");
    row.lift = Number(w[3], name, number, "lift");
    row.kinetic_energy = Number(w[4], name, number, "kinetic_energy");
    row.step = Integer(w[5], name, number, "step");
    row.max_overlap_ratio = std::numeric_limits<double>::quiet_NaN();
    row.contacts = -1;
    if (!rows.empty() && row.step < rows.back().step) {
      Fail(name, number,
           "step " + std::to_string(row.step) + " comes after step " +
               std::to_string(rows.back().step));
    }
    rows.push_back(row);
  }
  if (rows.empty()) Fail(name, 0, "no rows");
  return rows;
}

Snapshot ParseLammpsDump(const std::string& text, const std::string& name, int64_t* step) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  int64_t atoms = -1;
  std::map<std::string, size_t> column;
  struct Grain {
    int64_t id;
    double x, y, vx, vy, omega, radius, mass;
  };
  std::vector<Grain> grains;
  std::string item;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("ITEM:", 0) == 0) {
      item = line.substr(5);
      const std::vector<std::string> w = Words(item);
      if (!w.empty() && w[0] == "ATOMS") {
        for (size_t k = 1; k < w.size(); ++k) column[w[k]] = k - 1;
        for (const char* c : {"id", "x", "y", "vx", "vy", "omegaz", "radius", "mass"}) {
          if (!column.count(c)) {
            Fail(name, number,
                 std::string("no column '") + c +
                     "' (the dump needs id x y vx vy omegaz radius mass)");
          }
        }
        item = "ATOMS";
      }
      continue;
    }
    const std::vector<std::string> w = Words(line);
    if (w.empty()) continue;
    if (item == " TIMESTEP") {
      if (step) *step = Integer(w[0], name, number, "timestep");
    } else if (item == " NUMBER OF ATOMS") {
      atoms = Integer(w[0], name, number, "number of atoms");
    } else if (item == "ATOMS") {
      if (w.size() != column.size()) {
        Fail(name, number,
             std::to_string(w.size()) + " fields; the ITEM: ATOMS line names " +
                 std::to_string(column.size()));
      }
      auto v = [&](const char* c) { return Number(w[column[c]], name, number, c); };
      Grain g{Integer(w[column["id"]], name, number, "id"),
              v("x"),
              v("y"),
              v("vx"),
              v("vy"),
              v("omegaz"),
              v("radius"),
              v("mass")};
      if (g.id < 1) Fail(name, number, "atom id " + std::to_string(g.id) + " is not >= 1");
      if (!(g.radius > 0.0)) Fail(name, number, "radius is not > 0");
      grains.push_back(g);
    }
  }
  if (atoms < 0 || column.empty()) Fail(name, 0, "not a LAMMPS custom dump (no ITEM: ATOMS)");
  if (int64_t(grains.size()) != atoms) {
    Fail(name, number,
         std::to_string(grains.size()) + " atoms listed; the header says " + std::to_string(atoms));
  }
  std::sort(grains.begin(), grains.end(),
            [](const Grain& a, const Grain& b) { return a.id < b.id; });
  Snapshot s;
  for (const Grain& g : grains) {
    s.id.push_back(uint32_t(g.id - 1));
    s.x.push_back(g.x);
    s.y.push_back(g.y);
    s.vx.push_back(g.vx);
    s.vy.push_back(g.vy);
    s.omega.push_back(g.omega);
    s.radius.push_back(g.radius);
    s.mass.push_back(g.mass);
  }
  s.dx.assign(grains.size(), 0.0);
  s.dy.assign(grains.size(), 0.0);
  return s;
}

LammpsTiming ParseLammpsLog(const std::string& text, const std::string& name) {
  LammpsTiming t;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool plow = false;
  while (std::getline(in, line)) {
    ++number;
    if (t.version.empty() && line.rfind("LAMMPS (", 0) == 0) {
      t.version = line.substr(
          8, line.find(')') == std::string::npos ? std::string::npos : line.find(')') - 8);
    }
    if (line == "furrow: phase plow") plow = true;
    if (line == "furrow: phase done") plow = false;
    if (!plow || line.rfind("Loop time of ", 0) != 0) continue;
    // Loop time of T on P procs for N steps with M atoms
    const std::vector<std::string> w = Words(line);
    if (w.size() < 12) Fail(name, number, "unexpected loop-time line");
    const double seconds = Number(w[3], name, number, "loop time");
    const int64_t procs = Integer(w[5], name, number, "procs");
    const int64_t steps = Integer(w[8], name, number, "steps");
    const int64_t atoms = Integer(w[11], name, number, "atoms");
    t.plow_seconds += seconds;
    t.plow_steps += steps;
    t.plow_atom_steps += double(steps) * double(atoms);
    t.procs = int(procs);
  }
  return t;
}

LammpsRun ReadLammpsRun(const std::string& dir) {
  namespace fs = std::filesystem;
  LammpsRun run;
  const std::string info_path = (fs::path(dir) / "export.json").string();
  run.info = ParseLammpsExportInfo(ReadText(info_path), info_path);
  SceneLoad load =
      ParseSceneText(run.info.scene_text, info_path + ":scene_text", run.info.overrides);
  if (!load.scene) {
    std::string message = "the exported scene does not load:";
    for (const SceneIssue& e : load.errors) message += "\n  " + e.Format();
    Fail(info_path, 0, message);
  }
  run.scene = *load.scene;
  run.scene.source_path = run.info.scene_path;
  const std::string rows_path = (fs::path(dir) / "rows.txt").string();
  run.rows = ParseLammpsRows(ReadText(rows_path), rows_path);

  // The plate starts where the export put it and moves by V per step, summed as the engine does.
  const PlatePose start = PlacePlate(PlateShapeOf(run.scene.plate), run.info.free_surface);
  // The plow starts at the row of time 0 (the deck prints one there whatever the schedule).
  int64_t plow0 = -1;
  for (const ForceLogRow& row : run.rows) {
    if (std::abs(row.time) < 0.5 * run.info.dt) plow0 = row.step;
  }
  if (plow0 < 0) Fail(rows_path, 0, "no row at time 0: LAMMPS stopped before plowing");
  std::vector<double> displacement(size_t(run.info.plow_steps) + 1, 0.0);
  for (size_t k = 1; k < displacement.size(); ++k) {
    displacement[k] = displacement[k - 1] + run.scene.plate.speed * run.info.dt;
  }
  for (size_t i = 0; i < run.info.snapshot_steps.size(); ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "snap_%05zu.dump", i);
    const std::string path = (fs::path(dir) / file).string();
    if (!fs::exists(path)) {
      if (i == 0) Fail(path, 0, "missing: LAMMPS stopped before plowing (see log.lammps)");
      break;  // the run stopped early: keep what there is
    }
    int64_t step = 0;
    Snapshot s = ParseLammpsDump(ReadText(path), path, &step);
    const int64_t k = step - plow0;
    if (k != run.info.snapshot_steps[i]) {
      Fail(path, 0,
           "taken at plow step " + std::to_string(k) + "; export.json expects " +
               std::to_string(run.info.snapshot_steps[i]));
    }
    s.time = double(k) * run.info.dt;
    s.plate_displacement = displacement[size_t(k)];
    for (const ForceLogRow& row : run.rows) {
      if (row.step == step) s.drag = row.drag, s.lift = row.lift;
    }
    s.has_plate = true;
    s.plate = start.Shifted(s.plate_displacement);
    s.container_width = run.scene.container.width;
    s.container_height = run.scene.container.height;
    s.free_surface = run.info.free_surface;
    s.grain_density = run.scene.grains.density;
    // Displacements since the plate started: against the first snapshot, grain by grain.
    if (!run.snapshots.empty()) {
      const Snapshot& ref = run.snapshots.front();
      std::map<uint32_t, size_t> at;
      for (size_t g = 0; g < ref.id.size(); ++g) at[ref.id[g]] = g;
      for (size_t g = 0; g < s.id.size(); ++g) {
        auto it = at.find(s.id[g]);
        if (it == at.end()) Fail(path, 0, "grain " + std::to_string(s.id[g] + 1) + " is new");
        s.dx[g] = s.x[g] - ref.x[it->second];
        s.dy[g] = s.y[g] - ref.y[it->second];
      }
    }
    run.snapshots.push_back(std::move(s));
  }
  run.grains_plowed = run.snapshots.empty() ? 0 : int64_t(run.snapshots.front().id.size());

  const std::string log_path = (fs::path(dir) / "log.lammps").string();
  if (fs::exists(log_path)) {
    run.timing = ParseLammpsLog(ReadText(log_path), log_path);
    if (run.timing.plow_seconds > 0.0 && run.timing.plow_steps > 0) {
      // Grain-steps: the atoms of the loop lines less the plate's disks.
      const double grain_steps =
          run.timing.plow_atom_steps - double(run.timing.plow_steps) * run.info.plate_discs;
      run.grain_steps_per_second = grain_steps / run.timing.plow_seconds;
    }
  }
  return run;
}

}  // namespace furrow
