#include "app/run_file.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <type_traits>

#include "app/h5_io.h"
#include "app/scene_schema.h"
#include "app/snapshot_h5.h"
#include "app/space_reserve.h"

namespace furrow {

using namespace h5io;

namespace {

constexpr hsize_t kSeriesChunk = 1024;

#ifdef F_OFD_SETLK
// Open-file-description locks: a classic POSIX lock would be dropped as soon as HDF5 closes
// any other descriptor of the file, which it does while creating it.
constexpr int kSetLock = F_OFD_SETLK;
constexpr int kGetLock = F_OFD_GETLK;
#else
constexpr int kSetLock = F_SETLK;
constexpr int kGetLock = F_GETLK;
#endif

// An fcntl write lock on the whole (new, temporary) file, held by the writer and kept
// when the file is renamed into place to `path`. Where the file system has no locks, no
// guard.
int TakeWriterLock(const std::string& temporary, const std::string& path) {
  const int fd = ::open(temporary.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(path + ": cannot create the HDF5 file: " + std::strerror(errno));
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  ::fcntl(fd, kSetLock, &lock);
  return fd;
}

// A second furrow run writing the same run.h5 is refused with a clear message: the file
// in place is write-locked by its writer.
void RefuseIfWritten(const std::string& path) {
  if (RunFileIsBeingWritten(path)) {
    throw IoError(path +
                  ": another process is writing this file (a second run into the same "
                  "folder?)");
  }
}

// "dir/.run.h5.tmp.<pid>.<n>": the file while its structure is written.
std::string TemporaryName(const std::string& path) {
  static std::atomic<int> counter{0};
  const std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()) +
                             "." + std::to_string(counter.fetch_add(1))))
      .string();
}

}  // namespace

void CheckRunFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path + ": no such file, or not a regular file (give the folder a run wrote)");
  }
  if (std::filesystem::file_size(path, error) == 0) {
    throw InputError(path + ": empty, not a furrow run file (a run killed before it wrote it?)");
  }
  SilenceHdf5();
  htri_t hdf5 = -1;
  H5E_BEGIN_TRY { hdf5 = H5Fis_hdf5(path.c_str()); }
  H5E_END_TRY;
  if (hdf5 <= 0) throw InputError(path + ": not an HDF5 file, so not a furrow run file");
  std::string format;
  try {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    if (LinkExists(file.getId(), "/meta")) {
      H5::Group meta = file.openGroup("/meta");
      if (meta.attrExists("format")) format = ReadStringAttribute(meta, "format");
    }
  } catch (const H5::Exception& e) {
    throw InputError(path + ": truncated or damaged, HDF5 cannot open it (" + e.getDetailMsg() +
                     "); not a readable furrow run file");
  }
  if (format.rfind("furrow run", 0) != 0) {
    throw InputError(path + ": not a furrow run file (its /meta has no format \"" + kRunFileFormat +
                     "\")");
  }
}

bool RunFileIsBeingWritten(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // no file there
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  const bool written = ::fcntl(fd, kGetLock, &lock) == 0 && lock.l_type != F_UNLCK;
  ::close(fd);
  return written;
}

RunMeta MakeRunMeta(const Scene& scene, const std::string& version, double dt,
                    int64_t grain_count) {
  RunMeta meta;
  meta.scene_name = scene.name;
  meta.scene_path = scene.source_path;
  meta.scene_text = scene.source_text;
  meta.version = version;
  meta.seed = scene.seed;
  meta.threads = scene.threads;
  meta.dt = dt;
  meta.grain_count = grain_count;
  for (auto& [key, value] : SceneSettings(scene)) {
    std::visit([&](auto& v) { meta.settings.emplace_back(key, AttributeValue(v)); }, value);
  }
  return meta;
}

std::string SnapshotGroupName(int index) {
  char name[16];
  std::snprintf(name, sizeof(name), "%05d", index);
  return name;
}

struct RunFile::Impl {
  std::string path;
  RunFileOptions options;
  // C ids, each closed exactly once by Close() (app/h5_io.h, CloseQuietly); -1 = none.
  hid_t file = -1;
  std::vector<hid_t> series;  // one per ForceLogColumns() entry
  std::vector<ForceLogRow> buffer;
  hsize_t rows_on_disk = 0;
  int64_t rows_appended = 0;
  int snapshots = 0;
  bool open = false;
  int lock_fd = -1;  // holds the writer's record lock while the file is open
  std::chrono::steady_clock::time_point last_flush;

  // Views of the ids for the C++ API (each holds a reference of its own).
  H5::H5File File() const { return H5::H5File(file); }
  H5::DataSet Series(size_t c) const { return H5::DataSet(series[c]); }
  void CloseIds() {
    for (hid_t& id : series) {
      CloseQuietly(id);
      id = -1;
    }
    const bool closed = CloseQuietly(file);
    file = -1;
    if (!closed) file_close_failed = true;
  }
  bool file_close_failed = false;
  ~Impl() {
    CloseIds();
    if (lock_fd >= 0) ::close(lock_fd);
  }
};

RunFile::RunFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunFile::RunFile(RunFile&&) noexcept = default;
RunFile& RunFile::operator=(RunFile&& other) noexcept {
  if (this != &other) {
    try {
      Close();
    } catch (...) {
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

RunFile::~RunFile() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: warning: %s\n", e.what());
  }
}

// The file is made under a temporary name and renamed into place once /meta and the
// groups are on disk, so that run.h5 is a complete HDF5 file from its first byte (a run
// killed while it starts leaves no empty or half-made run.h5).
RunFile RunFile::Create(const std::string& path, const RunMeta& meta,
                        const RunFileOptions& options) {
  std::error_code ignored;
  if (std::filesystem::exists(path, ignored) && !std::filesystem::is_regular_file(path, ignored)) {
    throw IoError(path + ": cannot create the HDF5 file: it exists and is not a regular file");
  }
  RefuseIfWritten(path);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  if (impl->options.buffer_rows == 0) impl->options.buffer_rows = 1;
  impl->buffer.reserve(impl->options.buffer_rows);
  const std::string temporary = TemporaryName(path);
  impl->lock_fd = TakeWriterLock(temporary, path);
  try {
    Guarded(path, "cannot create the HDF5 file", [&] {
      H5::H5File file = OpenFile(temporary, H5F_ACC_TRUNC);
      impl->file = file.getId();
      H5Iinc_ref(impl->file);  // ours, beyond the C++ object's
    });
    impl->open = true;
    Guarded(path, "cannot write /meta", [&] {
      H5::H5File file = impl->File();
      H5::Group group = file.createGroup("/meta");
      WriteStringAttribute(group, "format", kRunFileFormat);
      WriteStringAttribute(group, "scene_name", meta.scene_name);
      WriteStringAttribute(group, "scene_path", meta.scene_path);
      WriteStringAttribute(group, "scene_text", meta.scene_text);
      WriteStringAttribute(group, "version", meta.version);
      WriteUint64Attribute(group, "seed", meta.seed);
      WriteInt64Attribute(group, "threads", meta.threads);
      WriteDoubleAttribute(group, "dt", meta.dt);
      WriteInt64Attribute(group, "grain_count", meta.grain_count);
      WriteStringAttribute(group, "sign_convention", kSignConvention);
      H5::Group settings = group.createGroup("settings");
      for (const auto& [key, value] : meta.settings) WriteAttribute(settings, key, value);

      H5::Group series = file.createGroup("/series");
      hsize_t dims[1] = {0};
      hsize_t max_dims[1] = {H5S_UNLIMITED};
      hsize_t chunk[1] = {kSeriesChunk};
      H5::DataSpace space(1, dims, max_dims);
      H5::DSetCreatPropList plist;
      plist.setChunk(1, chunk);
      // Shuffle first: deflate alone barely compresses doubles. Measured here on 100k force
      // rows: 3.22 MB raw, 2.56 MB with deflate 4, 1.78 MB with shuffle + deflate 4, at the
      // same 2.4 us per appended row.
      plist.setShuffle();
      plist.setDeflate(4);
      for (const ForceLogColumn& column : ForceLogColumns()) {
        const H5::PredType& type =
            column.integer() ? H5::PredType::NATIVE_INT64 : H5::PredType::NATIVE_DOUBLE;
        H5::DataSet dataset = series.createDataSet(column.name, type, space, plist);
        WriteStringAttribute(dataset, "units", column.unit);
        WriteStringAttribute(dataset, "description", column.meaning);
        impl->series.push_back(dataset.getId());
        H5Iinc_ref(impl->series.back());
      }
      file.createGroup("/snapshots");
      file.createGroup("/fields");
      file.flush(H5F_SCOPE_GLOBAL);
    });
    RefuseIfWritten(path);
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) throw IoError(path + ": cannot create the HDF5 file: " + error.message());
  } catch (...) {
    impl->open = false;
    impl.reset();  // closes the ids and the lock
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  impl->last_flush = std::chrono::steady_clock::now();
  return RunFile(std::move(impl));
}

bool RunFile::is_open() const { return impl_ && impl_->open; }
const std::string& RunFile::path() const {
  static const std::string kNone;
  return impl_ ? impl_->path : kNone;
}
int64_t RunFile::rows_written() const { return impl_ ? impl_->rows_appended : 0; }
int RunFile::snapshot_count() const { return impl_ ? impl_->snapshots : 0; }

void RunFile::RequireOpen() const {
  if (!is_open()) throw IoError((impl_ ? impl_->path : std::string("run.h5")) + ": file is closed");
}

void RunFile::Append(const ForceLogRow& row) {
  RequireOpen();
  impl_->buffer.push_back(row);
  ++impl_->rows_appended;
  if (impl_->buffer.size() >= impl_->options.buffer_rows) {
    Flush();
    return;
  }
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - impl_->last_flush).count() >=
      impl_->options.flush_seconds) {
    Flush();
  }
}

void RunFile::WriteBuffer() {
  Impl& m = *impl_;
  if (m.buffer.empty()) return;
  const hsize_t n = m.buffer.size();
  // Every column's last chunk is written again, compressed, with the new rows.
  RequireFreeSpace(m.path, int64_t(ForceLogColumns().size() * (kSeriesChunk + n) * 8),
                   "the force series");
  Guarded(m.path, "cannot write the force series", [&] {
    std::vector<double> doubles(n);
    std::vector<int64_t> integers(n);
    hsize_t new_size[1] = {m.rows_on_disk + n};
    hsize_t offset[1] = {m.rows_on_disk};
    hsize_t count[1] = {n};
    H5::DataSpace memory(1, count);
    const std::span<const ForceLogColumn> columns = ForceLogColumns();
    for (size_t c = 0; c < columns.size(); ++c) {
      const ForceLogColumn& column = columns[c];
      for (hsize_t k = 0; k < n; ++k) {
        if (column.integer()) {
          integers[k] = column.Count(m.buffer[k]);
        } else {
          doubles[k] = column.Real(m.buffer[k]);
        }
      }
      H5::DataSet dataset = m.Series(c);
      dataset.extend(new_size);
      H5::DataSpace file_space = dataset.getSpace();
      file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
      if (column.integer()) {
        dataset.write(integers.data(), H5::PredType::NATIVE_INT64, memory, file_space);
      } else {
        dataset.write(doubles.data(), H5::PredType::NATIVE_DOUBLE, memory, file_space);
      }
    }
  });
  m.rows_on_disk += n;
  m.buffer.clear();
}

void RunFile::Flush() {
  if (!is_open()) return;
  WriteBuffer();
  Guarded(impl_->path, "cannot flush the file to disk",
          [&] { impl_->File().flush(H5F_SCOPE_GLOBAL); });
  impl_->last_flush = std::chrono::steady_clock::now();
}

int RunFile::WriteSnapshot(const Snapshot& snapshot) {
  RequireOpen();
  const int index = impl_->snapshots;
  const std::string name = "/snapshots/" + SnapshotGroupName(index);
  ValidateSnapshot(snapshot);
  // Uncompressed: ids, nine arrays of doubles per grain, and the contacts.
  RequireFreeSpace(impl_->path,
                   int64_t(snapshot.x.size() * (4 + 9 * 8) + snapshot.contacts.size() * 40),
                   "snapshot " + name);
  Guarded(impl_->path, "cannot write snapshot " + name, [&] {
    H5::Group group = impl_->File().createGroup(name);
    WriteSnapshotGroup(group, snapshot);
  });
  ++impl_->snapshots;
  Flush();
  return index;
}

void RunFile::WriteField(int snapshot_index, const std::string& name, const FieldGrid& grid,
                         const std::vector<double>& values, const std::string& units) {
  RequireOpen();
  if (grid.nx <= 0 || grid.ny <= 0 || !(grid.cell > 0.0) || !std::isfinite(grid.cell)) {
    throw InputError("field '" + name + "': grid must have nx, ny > 0 and cell > 0");
  }
  const size_t expected = static_cast<size_t>(grid.nx) * static_cast<size_t>(grid.ny);
  if (values.size() != expected) {
    throw InputError("field '" + name + "': " + std::to_string(values.size()) + " values for a " +
                     std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " grid");
  }
  if (name.empty() || name.find('/') != std::string::npos) {
    throw InputError("field name '" + name + "' must be non-empty without '/'");
  }
  const std::string group_name = "/fields/" + SnapshotGroupName(snapshot_index);
  RequireFreeSpace(impl_->path, int64_t(values.size() * 8), "field " + group_name + "/" + name);
  Guarded(impl_->path, "cannot write field " + group_name + "/" + name, [&] {
    H5::H5File file = impl_->File();
    H5::Group group = LinkExists(file.getId(), group_name) ? file.openGroup(group_name)
                                                           : file.createGroup(group_name);
    hsize_t dims[2] = {static_cast<hsize_t>(grid.ny), static_cast<hsize_t>(grid.nx)};
    hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 256), std::min<hsize_t>(dims[1], 256)};
    H5::DSetCreatPropList plist;
    plist.setChunk(2, chunk);
    plist.setShuffle();
    plist.setDeflate(4);
    QuietId kept;  // closes last, quietly
    H5::DataSet dataset =
        group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims), plist);
    kept = QuietId(dataset);
    dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
    WriteStringAttribute(dataset, "units", units);
    WriteStringAttribute(dataset, "description",
                         "cell (iy, ix) is centred at (x0 + (ix + 0.5) cell, "
                         "y0 + (iy + 0.5) cell); rows are y");
    WriteDoubleAttribute(dataset, "x0", grid.x0);
    WriteDoubleAttribute(dataset, "y0", grid.y0);
    WriteDoubleAttribute(dataset, "cell", grid.cell);
    WriteInt64Attribute(dataset, "nx", grid.nx);
    WriteInt64Attribute(dataset, "ny", grid.ny);
  });
  Flush();
}

void RunFile::SetAttribute(const std::string& name, const AttributeValue& value) {
  RequireOpen();
  Guarded(impl_->path, "cannot set /meta attribute '" + name + "'", [&] {
    H5::Group group = impl_->File().openGroup("/meta");
    WriteAttribute(group, name, value);
  });
  Flush();
}

void RunFile::Close() {
  if (!is_open()) return;
  // Whatever happens, every id is closed exactly once and the file is never used again.
  std::string error;
  try {
    Flush();
  } catch (const IoError& e) {
    error = e.what();
  }
  impl_->open = false;
  impl_->CloseIds();
  if (impl_->lock_fd >= 0) ::close(impl_->lock_fd);
  impl_->lock_fd = -1;
  if (impl_->file_close_failed && error.empty()) {
    error = impl_->path + ": cannot close the HDF5 file (its last writes failed)";
  }
  if (!error.empty()) throw IoError(error);
}

std::vector<ForceLogRow> RunFile::ReadSeries(const std::string& path) {
  return Guarded(path, "cannot read /series", [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    H5::Group series = file.openGroup("/series");
    const std::span<const ForceLogColumn> columns = ForceLogColumns();
    std::vector<std::vector<double>> reals(columns.size());
    std::vector<std::vector<int64_t>> counts(columns.size());
    // Columns are extended one after another: a run killed mid-write may leave one longer.
    size_t n = SIZE_MAX;
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].integer()) {
        counts[c] = ReadArray<int64_t>(series, columns[c].name);
        n = std::min(n, counts[c].size());
      } else {
        reals[c] = ReadArray<double>(series, columns[c].name);
        n = std::min(n, reals[c].size());
      }
    }
    std::vector<ForceLogRow> rows(n);
    for (size_t c = 0; c < columns.size(); ++c) {
      for (size_t k = 0; k < n; ++k) {
        if (columns[c].integer()) {
          rows[k].*columns[c].count = counts[c][k];
        } else {
          rows[k].*columns[c].real = reals[c][k];
        }
      }
    }
    return rows;
  });
}

int RunFile::SnapshotCount(const std::string& path) {
  return Guarded(path, "cannot read /snapshots", [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    if (!LinkExists(file.getId(), "/snapshots")) return 0;
    return static_cast<int>(file.openGroup("/snapshots").getNumObjs());
  });
}

Snapshot RunFile::ReadSnapshot(const std::string& path, int index) {
  const std::string name = "/snapshots/" + SnapshotGroupName(index);
  return Guarded(path, "cannot read snapshot " + name, [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    if (!LinkExists(file.getId(), "/snapshots") || !LinkExists(file.getId(), name)) {
      throw IoError(path + ": no snapshot " + name);
    }
    return ReadSnapshotGroup(file.openGroup(name));
  });
}

std::vector<Snapshot> RunFile::ReadSnapshots(const std::string& path) {
  const int count = SnapshotCount(path);
  std::vector<Snapshot> snapshots;
  snapshots.reserve(count);
  for (int i = 0; i < count; ++i) snapshots.push_back(ReadSnapshot(path, i));
  return snapshots;
}

StoredField RunFile::ReadField(const std::string& path, int snapshot_index,
                               const std::string& name) {
  const std::string full = "/fields/" + SnapshotGroupName(snapshot_index) + "/" + name;
  return Guarded(path, "cannot read field " + full, [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    const std::string group_name = "/fields/" + SnapshotGroupName(snapshot_index);
    if (!LinkExists(file.getId(), "/fields") || !LinkExists(file.getId(), group_name) ||
        !LinkExists(file.getId(), full)) {
      throw IoError(path + ": no field " + full);
    }
    H5::DataSet dataset = file.openDataSet(full);
    StoredField field;
    field.grid.x0 = ReadDoubleAttribute(dataset, "x0");
    field.grid.y0 = ReadDoubleAttribute(dataset, "y0");
    field.grid.cell = ReadDoubleAttribute(dataset, "cell");
    field.grid.nx = static_cast<int>(ReadInt64Attribute(dataset, "nx"));
    field.grid.ny = static_cast<int>(ReadInt64Attribute(dataset, "ny"));
    field.units = ReadStringAttribute(dataset, "units");
    H5::DataSpace space = dataset.getSpace();
    hsize_t dims[2] = {0, 0};
    if (space.getSimpleExtentNdims() != 2) throw IoError(path + ": " + full + " is not 2-D");
    space.getSimpleExtentDims(dims);
    if (dims[0] != static_cast<hsize_t>(field.grid.ny) ||
        dims[1] != static_cast<hsize_t>(field.grid.nx)) {
      throw IoError(path + ": " + full + " shape does not match its nx, ny attributes");
    }
    field.values.resize(dims[0] * dims[1]);
    dataset.read(field.values.data(), H5::PredType::NATIVE_DOUBLE);
    return field;
  });
}

std::vector<std::string> RunFile::FieldNames(const std::string& path, int snapshot_index) {
  return Guarded(path, "cannot list fields", [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    const std::string group_name = "/fields/" + SnapshotGroupName(snapshot_index);
    std::vector<std::string> names;
    if (!LinkExists(file.getId(), "/fields") || !LinkExists(file.getId(), group_name)) {
      return names;
    }
    H5::Group group = file.openGroup(group_name);
    for (hsize_t k = 0; k < group.getNumObjs(); ++k) names.push_back(group.getObjnameByIdx(k));
    return names;
  });
}

std::optional<AttributeValue> RunFile::ReadMetaAttribute(const std::string& path,
                                                         const std::string& name, bool settings) {
  return Guarded(path, "cannot read /meta attribute '" + name + "'",
                 [&]() -> std::optional<AttributeValue> {
                   H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
                   H5::Group group = file.openGroup(settings ? "/meta/settings" : "/meta");
                   if (!group.attrExists(name)) return std::nullopt;
                   return ReadAttributeValue(group.openAttribute(name));
                 });
}

}  // namespace furrow
