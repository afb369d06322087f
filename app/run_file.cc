#include "app/run_file.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "app/scene_schema.h"

namespace furrow {
namespace {

constexpr hsize_t kSeriesChunk = 1024;
constexpr hsize_t kSnapshotChunk = 16384;

// HDF5 prints its error stack to stderr by default; we turn errors into IoError instead.
void SilenceHdf5() {
  static const bool silenced = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)silenced;
}

[[noreturn]] void ThrowIo(const std::string& path, const std::string& what,
                          const H5::Exception& e) {
  std::string detail = e.getDetailMsg();
  throw IoError(path + ": " + what + (detail.empty() ? "" : ": " + detail));
}

// Runs f, turning an HDF5 exception into an IoError that names the path and the action.
template <class F>
auto Guarded(const std::string& path, const std::string& what, F&& f) -> decltype(f()) {
  SilenceHdf5();
  try {
    return f();
  } catch (const H5::Exception& e) {
    ThrowIo(path, what, e);
  }
}

bool LinkExists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

// HDF5's own file locks are off (for every open, so that opens in one process agree): HDF5
// would hold an exclusive flock while the run lasts and nobody could look at run.h5 (h5dump,
// h5py) mid-run; and a file system without flock (NFS, Lustre under Slurm) would fail every
// open. Every Flush() leaves the file consistent for such a reader. Two writers of one file are
// kept apart by an fcntl record lock instead (TakeWriterLock), which flock readers do not see.
H5::FileAccPropList AccessList() {
  H5::FileAccPropList list;
  H5Pset_file_locking(list.getId(), false, true);
  return list;
}

H5::H5File OpenFile(const std::string& path, unsigned flags) {
  return H5::H5File(path, flags, H5::FileCreatPropList::DEFAULT, AccessList());
}

// An fcntl write lock on the whole file, held by the writer: a second furrow run writing the
// same run.h5 is refused with a clear message. Where the file system has no locks, no guard.
int TakeWriterLock(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw IoError(path + ": cannot create the HDF5 file: " + std::strerror(errno));
  }
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
#ifdef F_OFD_SETLK
  // An open-file-description lock: a classic POSIX lock would be dropped as soon as HDF5 closes
  // any other descriptor of the file, which it does while creating it.
  const int command = F_OFD_SETLK;
#else
  const int command = F_SETLK;
#endif
  if (::fcntl(fd, command, &lock) != 0 && (errno == EACCES || errno == EAGAIN)) {
    ::close(fd);
    throw IoError(path +
                  ": another process is writing this file (a second run into the same "
                  "folder?)");
  }
  return fd;
}

H5::StrType VarString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

void RemoveAttributeIfAny(H5::H5Object& object, const std::string& name) {
  if (object.attrExists(name)) object.removeAttr(name);
}

void WriteStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  RemoveAttributeIfAny(object, name);
  H5::StrType type = VarString();
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

void WriteDoubleAttribute(H5::H5Object& object, const std::string& name, double value) {
  RemoveAttributeIfAny(object, name);
  H5::Attribute attribute =
      object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void WriteInt64Attribute(H5::H5Object& object, const std::string& name, int64_t value) {
  RemoveAttributeIfAny(object, name);
  H5::Attribute attribute =
      object.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_INT64, &value);
}

void WriteUint64Attribute(H5::H5Object& object, const std::string& name, uint64_t value) {
  RemoveAttributeIfAny(object, name);
  H5::Attribute attribute =
      object.createAttribute(name, H5::PredType::NATIVE_UINT64, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_UINT64, &value);
}

void WriteAttribute(H5::H5Object& object, const std::string& name, const AttributeValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) {
    WriteStringAttribute(object, name, *s);
  } else if (const auto* d = std::get_if<double>(&value)) {
    WriteDoubleAttribute(object, name, *d);
  } else {
    WriteInt64Attribute(object, name, std::get<int64_t>(value));
  }
}

AttributeValue ReadAttributeValue(const H5::Attribute& attribute) {
  H5T_class_t type_class = attribute.getTypeClass();
  if (type_class == H5T_STRING) {
    std::string value;
    attribute.read(attribute.getStrType(), value);
    return value;
  }
  if (type_class == H5T_FLOAT) {
    double value = 0.0;
    attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
    return value;
  }
  if (type_class == H5T_INTEGER) {
    // An unsigned 64-bit attribute (the seed) comes back with its bits unchanged.
    if (attribute.getIntType().getSign() == H5T_SGN_NONE) {
      uint64_t value = 0;
      attribute.read(H5::PredType::NATIVE_UINT64, &value);
      return static_cast<int64_t>(value);
    }
    int64_t value = 0;
    attribute.read(H5::PredType::NATIVE_INT64, &value);
    return value;
  }
  throw H5::AttributeIException("ReadAttributeValue", "unsupported attribute type");
}

double ReadDoubleAttribute(const H5::H5Object& object, const std::string& name) {
  double value = 0.0;
  object.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

int64_t ReadInt64Attribute(const H5::H5Object& object, const std::string& name) {
  int64_t value = 0;
  object.openAttribute(name).read(H5::PredType::NATIVE_INT64, &value);
  return value;
}

std::string ReadStringAttribute(const H5::H5Object& object, const std::string& name) {
  H5::Attribute attribute = object.openAttribute(name);
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

template <class T>
const H5::PredType& NativeType() {
  if constexpr (std::is_same_v<T, double>) return H5::PredType::NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, int64_t>) return H5::PredType::NATIVE_INT64;
  if constexpr (std::is_same_v<T, uint32_t>) return H5::PredType::NATIVE_UINT32;
  if constexpr (std::is_same_v<T, int32_t>) return H5::PredType::NATIVE_INT32;
}

H5::CompType HistoryType() {
  H5::CompType type(sizeof(ContactHistory));
  type.insertMember("a", HOFFSET(ContactHistory, a), H5::PredType::NATIVE_UINT32);
  type.insertMember("b", HOFFSET(ContactHistory, b), H5::PredType::NATIVE_UINT32);
  type.insertMember("xi", HOFFSET(ContactHistory, xi), H5::PredType::NATIVE_DOUBLE);
  return type;
}

H5::CompType ContactType() {
  H5::CompType type(sizeof(ContactForce));
  type.insertMember("i", HOFFSET(ContactForce, i), H5::PredType::NATIVE_INT32);
  type.insertMember("j", HOFFSET(ContactForce, j), H5::PredType::NATIVE_INT32);
  type.insertMember("fx", HOFFSET(ContactForce, fx), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("fy", HOFFSET(ContactForce, fy), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("cx", HOFFSET(ContactForce, cx), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("cy", HOFFSET(ContactForce, cy), H5::PredType::NATIVE_DOUBLE);
  return type;
}

// A 1-D dataset of n elements, chunked and compressed (shuffle + deflate 4) when n > 0.
H5::DataSet CreateArray(H5::Group& group, const std::string& name, const H5::DataType& type,
                        size_t n, const char* units, const char* description) {
  hsize_t dims[1] = {static_cast<hsize_t>(n)};
  H5::DataSpace space(1, dims);
  H5::DSetCreatPropList plist;
  if (n > 0) {
    hsize_t chunk[1] = {std::min<hsize_t>(n, kSnapshotChunk)};
    plist.setChunk(1, chunk);
    plist.setShuffle();
    plist.setDeflate(4);
  }
  H5::DataSet dataset = group.createDataSet(name, type, space, plist);
  WriteStringAttribute(dataset, "units", units);
  WriteStringAttribute(dataset, "description", description);
  return dataset;
}

template <class T>
void WriteArray(H5::Group& group, const std::string& name, const std::vector<T>& values,
                const char* units, const char* description) {
  H5::DataSet dataset =
      CreateArray(group, name, NativeType<T>(), values.size(), units, description);
  if (!values.empty()) dataset.write(values.data(), NativeType<T>());
}

size_t DatasetLength(const H5::DataSet& dataset) {
  H5::DataSpace space = dataset.getSpace();
  if (space.getSimpleExtentNdims() != 1) {
    throw H5::DataSetIException("DatasetLength", "dataset is not one-dimensional");
  }
  hsize_t dims[1] = {0};
  space.getSimpleExtentDims(dims);
  return static_cast<size_t>(dims[0]);
}

template <class T>
std::vector<T> ReadArray(const H5::Group& group, const std::string& name) {
  H5::DataSet dataset = group.openDataSet(name);
  std::vector<T> values(DatasetLength(dataset));
  if (!values.empty()) dataset.read(values.data(), NativeType<T>());
  return values;
}

// Refuses a snapshot whose arrays differ in length, before anything is written.
void ValidateSnapshot(const Snapshot& s) {
  const size_t n = s.x.size();
  const std::pair<const char*, size_t> sizes[] = {
      {"id", s.id.size()},     {"y", s.y.size()},         {"vx", s.vx.size()},
      {"vy", s.vy.size()},     {"omega", s.omega.size()}, {"radius", s.radius.size()},
      {"mass", s.mass.size()}, {"dx", s.dx.size()},       {"dy", s.dy.size()}};
  for (const auto& [name, size] : sizes) {
    if (size != n) {
      throw InputError(std::string("snapshot array '") + name + "' has " + std::to_string(size) +
                       " values, x has " + std::to_string(n));
    }
  }
}

struct PoseField {
  const char* name;
  double PlatePose::*member;
};
constexpr PoseField kPoseFields[] = {
    {"plate_angle", &PlatePose::angle},
    {"plate_lower_x", &PlatePose::lower_x},
    {"plate_lower_y", &PlatePose::lower_y},
    {"plate_upper_x", &PlatePose::upper_x},
    {"plate_upper_y", &PlatePose::upper_y},
    {"plate_ux", &PlatePose::ux},
    {"plate_uy", &PlatePose::uy},
    {"plate_length", &PlatePose::length},
    {"plate_half_thickness", &PlatePose::half_thickness},
};

void WriteSnapshotGroup(H5::Group& group, const Snapshot& s) {
  ValidateSnapshot(s);
  const size_t n = s.x.size();
  WriteDoubleAttribute(group, "time", s.time);
  WriteDoubleAttribute(group, "plate_displacement", s.plate_displacement);
  WriteDoubleAttribute(group, "drag", s.drag);
  WriteDoubleAttribute(group, "lift", s.lift);
  // The plate's pose, whole (engine/plate_pose.h), so that a read snapshot is the one
  // written bit for bit.
  WriteInt64Attribute(group, "has_plate", s.has_plate ? 1 : 0);
  for (const PoseField& f : kPoseFields) WriteDoubleAttribute(group, f.name, s.plate.*f.member);
  WriteDoubleAttribute(group, "container_width", s.container_width);
  WriteDoubleAttribute(group, "container_height", s.container_height);
  WriteDoubleAttribute(group, "free_surface", s.free_surface);
  WriteDoubleAttribute(group, "grain_density", s.grain_density);
  WriteInt64Attribute(group, "grain_count", static_cast<int64_t>(n));
  WriteStringAttribute(group, "sign_convention", kSignConvention);

  WriteArray(group, "id", s.id, "1", "stable grain id (array order is the grain index)");
  WriteArray(group, "x", s.x, "m", "grain centre x (left wall at x = 0)");
  WriteArray(group, "y", s.y, "m", "grain centre y (bottom at y = 0)");
  WriteArray(group, "vx", s.vx, "m/s", "grain velocity x");
  WriteArray(group, "vy", s.vy, "m/s", "grain velocity y");
  WriteArray(group, "omega", s.omega, "rad/s", "grain angular velocity, counter-clockwise +");
  WriteArray(group, "radius", s.radius, "m", "grain radius");
  WriteArray(group, "mass", s.mass, "kg", "grain mass (disk standing for a 1 m cylinder)");
  WriteArray(group, "dx", s.dx, "m", "displacement x since the plate started moving");
  WriteArray(group, "dy", s.dy, "m", "displacement y since the plate started moving");
  if (!s.contacts.empty()) {
    H5::CompType type = ContactType();
    H5::DataSet dataset =
        CreateArray(group, "contacts", type, s.contacts.size(), "i, j: 1; fx, fy: N; cx, cy: m",
                    "contact forces on grain i (array index); j >= 0 another grain's index, "
                    "j < 0 a wall or the plate: -1 left wall, -2 right wall, -3 bottom, -4 plate "
                    "(engine/boundary.h)");
    dataset.write(s.contacts.data(), type);
  }
}

Snapshot ReadSnapshotGroup(const H5::Group& group) {
  Snapshot s;
  s.time = ReadDoubleAttribute(group, "time");
  s.plate_displacement = ReadDoubleAttribute(group, "plate_displacement");
  s.drag = ReadDoubleAttribute(group, "drag");
  s.lift = ReadDoubleAttribute(group, "lift");
  s.has_plate = ReadInt64Attribute(group, "has_plate") != 0;
  for (const PoseField& f : kPoseFields) s.plate.*f.member = ReadDoubleAttribute(group, f.name);
  s.container_width = ReadDoubleAttribute(group, "container_width");
  s.container_height = ReadDoubleAttribute(group, "container_height");
  s.free_surface = ReadDoubleAttribute(group, "free_surface");
  s.grain_density = ReadDoubleAttribute(group, "grain_density");
  s.id = ReadArray<uint32_t>(group, "id");
  s.x = ReadArray<double>(group, "x");
  s.y = ReadArray<double>(group, "y");
  s.vx = ReadArray<double>(group, "vx");
  s.vy = ReadArray<double>(group, "vy");
  s.omega = ReadArray<double>(group, "omega");
  s.radius = ReadArray<double>(group, "radius");
  s.mass = ReadArray<double>(group, "mass");
  s.dx = ReadArray<double>(group, "dx");
  s.dy = ReadArray<double>(group, "dy");
  const size_t n = s.x.size();
  for (size_t size : {s.id.size(), s.y.size(), s.vx.size(), s.vy.size(), s.omega.size(),
                      s.radius.size(), s.mass.size(), s.dx.size(), s.dy.size()}) {
    if (size != n) {
      throw H5::GroupIException("ReadSnapshot", "snapshot arrays have different lengths");
    }
  }
  if (LinkExists(group.getId(), "contacts")) {
    H5::DataSet dataset = group.openDataSet("contacts");
    s.contacts.resize(DatasetLength(dataset));
    if (!s.contacts.empty()) dataset.read(s.contacts.data(), ContactType());
  }
  return s;
}

}  // namespace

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
  H5::H5File file;
  std::vector<H5::DataSet> series;  // one per ForceLogColumns() entry
  std::vector<ForceLogRow> buffer;
  hsize_t rows_on_disk = 0;
  int64_t rows_appended = 0;
  int snapshots = 0;
  bool open = false;
  int lock_fd = -1;  // holds the writer's record lock while the file is open
  std::chrono::steady_clock::time_point last_flush;
  ~Impl() {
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

RunFile RunFile::Create(const std::string& path, const RunMeta& meta,
                        const RunFileOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  if (impl->options.buffer_rows == 0) impl->options.buffer_rows = 1;
  impl->buffer.reserve(impl->options.buffer_rows);
  impl->lock_fd = TakeWriterLock(path);
  Guarded(path, "cannot create the HDF5 file", [&] { impl->file = OpenFile(path, H5F_ACC_TRUNC); });
  impl->open = true;
  Guarded(path, "cannot write /meta", [&] {
    H5::Group group = impl->file.createGroup("/meta");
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

    H5::Group series = impl->file.createGroup("/series");
    hsize_t dims[1] = {0};
    hsize_t max_dims[1] = {H5S_UNLIMITED};
    hsize_t chunk[1] = {kSeriesChunk};
    H5::DataSpace space(1, dims, max_dims);
    H5::DSetCreatPropList plist;
    plist.setChunk(1, chunk);
    // Shuffle first: deflate alone barely compresses doubles (PLATFORM.md section 6).
    plist.setShuffle();
    plist.setDeflate(4);
    for (const ForceLogColumn& column : ForceLogColumns()) {
      const H5::PredType& type =
          column.integer() ? H5::PredType::NATIVE_INT64 : H5::PredType::NATIVE_DOUBLE;
      H5::DataSet& dataset =
          impl->series.emplace_back(series.createDataSet(column.name, type, space, plist));
      WriteStringAttribute(dataset, "units", column.unit);
      WriteStringAttribute(dataset, "description", column.meaning);
    }
    impl->file.createGroup("/snapshots");
    impl->file.createGroup("/fields");
    impl->file.flush(H5F_SCOPE_GLOBAL);
  });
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
      m.series[c].extend(new_size);
      H5::DataSpace file_space = m.series[c].getSpace();
      file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
      if (column.integer()) {
        m.series[c].write(integers.data(), H5::PredType::NATIVE_INT64, memory, file_space);
      } else {
        m.series[c].write(doubles.data(), H5::PredType::NATIVE_DOUBLE, memory, file_space);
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
          [&] { impl_->file.flush(H5F_SCOPE_GLOBAL); });
  impl_->last_flush = std::chrono::steady_clock::now();
}

int RunFile::WriteSnapshot(const Snapshot& snapshot) {
  RequireOpen();
  const int index = impl_->snapshots;
  const std::string name = "/snapshots/" + SnapshotGroupName(index);
  ValidateSnapshot(snapshot);
  Guarded(impl_->path, "cannot write snapshot " + name, [&] {
    H5::Group group = impl_->file.createGroup(name);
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
  Guarded(impl_->path, "cannot write field " + group_name + "/" + name, [&] {
    H5::Group group = LinkExists(impl_->file.getId(), group_name)
                          ? impl_->file.openGroup(group_name)
                          : impl_->file.createGroup(group_name);
    hsize_t dims[2] = {static_cast<hsize_t>(grid.ny), static_cast<hsize_t>(grid.nx)};
    hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 256), std::min<hsize_t>(dims[1], 256)};
    H5::DSetCreatPropList plist;
    plist.setChunk(2, chunk);
    plist.setShuffle();
    plist.setDeflate(4);
    H5::DataSet dataset =
        group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims), plist);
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
    H5::Group group = impl_->file.openGroup("/meta");
    WriteAttribute(group, name, value);
  });
  Flush();
}

void RunFile::Close() {
  if (!is_open()) return;
  // Whatever happens below, the file is closed exactly once.
  struct Closer {
    Impl& m;
    ~Closer() {
      m.open = false;
      try {
        for (H5::DataSet& d : m.series) d.close();
        m.file.close();
      } catch (const H5::Exception&) {
      }
      if (m.lock_fd >= 0) ::close(m.lock_fd);
      m.lock_fd = -1;
    }
  } closer{*impl_};
  Flush();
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

void WriteSnapshotFile(const std::string& path, const Snapshot& snapshot,
                       const std::map<std::string, std::string>& attributes,
                       const std::vector<ContactHistory>* history) {
  Guarded(path, "cannot write the snapshot file", [&] {
    H5::H5File file = OpenFile(path, H5F_ACC_TRUNC);
    H5::Group root = file.openGroup("/");
    for (const auto& [key, value] : attributes) WriteStringAttribute(root, key, value);
    H5::Group group = file.createGroup("/snapshot");
    WriteSnapshotGroup(group, snapshot);
    if (history) {
      H5::CompType type = HistoryType();
      H5::DataSet dataset = CreateArray(
          group, "history", type, history->size(), "a, b: 1; xi: m",
          "tangential spring elongation of each loaded contact: a, b the grain ids, or b a "
          "wall's key id 0xFFFFFFF0 + k (k = 1 left, 2 right, 3 bottom)");
      if (!history->empty()) dataset.write(history->data(), type);
    }
    file.flush(H5F_SCOPE_GLOBAL);
    file.close();
  });
}

Snapshot ReadSnapshotFile(const std::string& path, std::map<std::string, std::string>* attributes,
                          std::vector<ContactHistory>* history) {
  return Guarded(path, "cannot read the snapshot file", [&] {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw IoError(path + ": not an HDF5 file");
    H5::H5File file = OpenFile(path, H5F_ACC_RDONLY);
    if (attributes) {
      attributes->clear();
      H5::Group root = file.openGroup("/");
      const int count = root.getNumAttrs();
      for (int k = 0; k < count; ++k) {
        H5::Attribute attribute = root.openAttribute(static_cast<unsigned>(k));
        if (attribute.getTypeClass() != H5T_STRING) continue;
        std::string value;
        attribute.read(attribute.getStrType(), value);
        (*attributes)[attribute.getName()] = value;
      }
    }
    const H5::Group group = file.openGroup("/snapshot");
    if (history) {
      history->clear();
      if (LinkExists(group.getId(), "history")) {
        H5::DataSet dataset = group.openDataSet("history");
        history->resize(DatasetLength(dataset));
        if (!history->empty()) dataset.read(history->data(), HistoryType());
      }
    }
    return ReadSnapshotGroup(group);
  });
}

}  // namespace furrow
