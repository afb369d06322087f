// run.h5: the HDF5 record of one run (scene and settings, force series, snapshots, fields).
//
// Layout (every dataset carries `units` and `description` attributes):
//   /meta                 attributes: scene_name, scene_text, scene_path, version, seed, threads,
//                         dt, grain_count, plus whatever SetAttribute adds (e.g. status)
//   /meta/settings        attributes: the run's settings as key/values
//   /series/<column>      1-D extendible datasets, one per force-log column (app/force_log.h)
//   /snapshots/NNNNN      datasets id, x, y, vx, vy, omega, radius, mass, dx, dy, [contacts];
//                         attributes time, plate_displacement, drag, lift, has_plate, plate_*
//                         (the PlatePose), container_*, free_surface, grain_density
//   /fields/NNNNN/<name>  2-D datasets (ny x nx), attributes x0, y0, cell, nx, ny, units
//
// Nothing already written is lost when a run dies: the file is made under a temporary name
// and renamed into place once /meta and the groups exist, so run.h5 is complete from its
// first byte; every Flush() leaves the file consistent on disk (H5Fflush), and the writer
// flushes by itself every few hundred rows or seconds, and after every snapshot and field.
// The file can be read (h5dump, h5py) while the run writes it; a second process that tries
// to write the same file is refused (IoError). Every HDF5 object is closed exactly once,
// and nothing is thrown from a destructor, whatever failed before (a full disk).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "app/force_log.h"
#include "engine/analysis/field_grid.h"
#include "engine/bed.h"
#include "engine/errors.h"
#include "engine/scene.h"
#include "engine/snapshot.h"

namespace furrow {

// /meta's "format": bumped whenever the layout changes.
inline constexpr const char* kRunFileFormat = "furrow run v2";

// An HDF5 attribute value: text, a floating-point number or an integer.
using AttributeValue = std::variant<std::string, double, int64_t>;

struct RunMeta {
  std::string scene_name;
  std::string scene_path;  // file the scene came from ("" when built in code)
  std::string scene_text;  // the scene file's full text
  std::string version;     // furrow's version
  uint64_t seed = 0;
  int threads = 1;
  double dt = 0.0;  // s
  int64_t grain_count = 0;
  // Settings as key/values in the scene file's units (e.g. {"plate.angle", 45.0}, in
  // degrees), written under /meta/settings.
  std::vector<std::pair<std::string, AttributeValue>> settings;
};

// RunMeta for a scene: name, path, text, seed, threads, and every setting of the scene flattened
// to "table.key" (app/scene_schema.h, SceneSettings: angles in degrees; lists comma-joined;
// booleans 0/1).
RunMeta MakeRunMeta(const Scene& scene, const std::string& version, double dt, int64_t grain_count);

struct RunFileOptions {
  size_t buffer_rows = 256;    // rows kept in memory before they are written and flushed
  double flush_seconds = 2.0;  // wall time after which buffered rows are flushed anyway
};

// A stored field on a FieldGrid (engine/analysis/field_grid.h): cell (ix, iy) has its
// centre at (x0 + (ix + 0.5) cell, y0 + (iy + 0.5) cell).
// Values are stored row by row: values[iy * nx + ix].

struct StoredField {
  FieldGrid grid;
  std::vector<double> values;  // ny * nx, row-major (y slow)
  std::string units;
};

class RunFile {
 public:
  // Creates (truncates) the file and writes /meta. Throws IoError naming the path.
  static RunFile Create(const std::string& path, const RunMeta& meta,
                        const RunFileOptions& options = {});

  RunFile(RunFile&&) noexcept;
  RunFile& operator=(RunFile&&) noexcept;
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;
  // Closes the file (errors are swallowed here: call Close() to see them).
  ~RunFile();

  // Buffers one row; writes and flushes the buffer when it is full or flush_seconds passed.
  void Append(const ForceLogRow& row);
  // Writes the buffered rows and flushes the whole file to disk.
  void Flush();
  // Writes /snapshots/NNNNN (NNNNN = 0, 1, ... in call order) and flushes. Returns the index.
  int WriteSnapshot(const Snapshot& snapshot);
  // Writes /fields/NNNNN/<name> (NNNNN = the snapshot index the field belongs to) and flushes.
  // values.size() must be grid.nx * grid.ny.
  void WriteField(int snapshot_index, const std::string& name, const FieldGrid& grid,
                  const std::vector<double>& values, const std::string& units);
  // Sets (or replaces) an attribute of /meta, e.g. SetAttribute("status", "complete").
  void SetAttribute(const std::string& name, const AttributeValue& value);
  // Flushes and closes; safe to call more than once. Throws IoError if the last write fails.
  void Close();

  bool is_open() const;
  const std::string& path() const;
  int64_t rows_written() const;  // rows appended so far (buffered or not)
  int snapshot_count() const;

  // Readers (each opens the file read-only and closes it again).
  static std::vector<ForceLogRow> ReadSeries(const std::string& path);
  static int SnapshotCount(const std::string& path);
  static Snapshot ReadSnapshot(const std::string& path, int index);
  static std::vector<Snapshot> ReadSnapshots(const std::string& path);
  static StoredField ReadField(const std::string& path, int snapshot_index,
                               const std::string& name);
  // Names of the fields stored for one snapshot (empty if none).
  static std::vector<std::string> FieldNames(const std::string& path, int snapshot_index);
  // An attribute of /meta (or of /meta/settings when settings is true); nullopt if absent.
  static std::optional<AttributeValue> ReadMetaAttribute(const std::string& path,
                                                         const std::string& name,
                                                         bool settings = false);

 private:
  struct Impl;
  explicit RunFile(std::unique_ptr<Impl> impl);
  void WriteBuffer();
  void RequireOpen() const;
  std::unique_ptr<Impl> impl_;
};

// A snapshot as a self-contained HDF5 file (group /snapshot) with extra text attributes on the
// root group: the bed cache's format. Write throws IoError; Read throws IoError when the file
// cannot be read or does not hold a consistent snapshot.
// With `history`, the contacts' springs go in a dataset /snapshot/history (a, b, xi) and
// come back from it (empty when the file has none).
void WriteSnapshotFile(const std::string& path, const Snapshot& snapshot,
                       const std::map<std::string, std::string>& attributes,
                       const std::vector<ContactHistory>* history = nullptr);
Snapshot ReadSnapshotFile(const std::string& path, std::map<std::string, std::string>* attributes,
                          std::vector<ContactHistory>* history = nullptr);

// The name of snapshot group `index` ("00042").
std::string SnapshotGroupName(int index);

// True once HDF5 failed to close a file (its last writes failed: a full disk). HDF5 then
// holds the file half-freed, and its H5close at exit would crash on it: such a process
// leaves without the library's exit handlers (app/h5_io.h, CloseQuietly).
bool Hdf5HoldsUnclosedFile();

// Throws InputError when `path` is not a readable furrow run file: missing, empty, not
// HDF5, truncated or damaged (HDF5 cannot open it), or without /meta's furrow format.
void CheckRunFile(const std::string& path);

// True when a process is writing the run file at `path` (its writer's record lock).
bool RunFileIsBeingWritten(const std::string& path);

}  // namespace furrow
