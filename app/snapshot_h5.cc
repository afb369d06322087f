#include "app/snapshot_h5.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "app/h5_io.h"
#include "app/run_file.h"
#include "engine/errors.h"

namespace furrow {
namespace h5io {

namespace {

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

H5::CompType HistoryType() {
  H5::CompType type(sizeof(ContactHistory));
  type.insertMember("a", HOFFSET(ContactHistory, a), H5::PredType::NATIVE_UINT32);
  type.insertMember("b", HOFFSET(ContactHistory, b), H5::PredType::NATIVE_UINT32);
  type.insertMember("xi", HOFFSET(ContactHistory, xi), H5::PredType::NATIVE_DOUBLE);
  return type;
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

}  // namespace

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
    const QuietId dataset =
        CreateArray(group, "contacts", type, s.contacts.size(), "i, j: 1; fx, fy: N; cx, cy: m",
                    "contact forces on grain i (array index); j >= 0 another grain's index, "
                    "j < 0 a wall or the plate: -1 left wall, -2 right wall, -3 bottom, -4 plate "
                    "(engine/boundary.h)");
    H5::DataSet(dataset.id()).write(s.contacts.data(), type);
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

}  // namespace h5io

namespace {

// Writes `bytes` to `path` (created or truncated); a failure (a full disk) removes what
// was written and throws IoError naming the path.
void WriteWholeFile(const std::string& path, const std::vector<char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(path + ": cannot create the snapshot file: " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      ::unlink(path.c_str());
      throw IoError(path +
                    ": cannot write the snapshot file: " + std::strerror(n < 0 ? saved : ENOSPC));
    }
    done += size_t(n);
  }
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(path.c_str());
    throw IoError(path + ": cannot write the snapshot file: " + std::strerror(saved));
  }
}

}  // namespace

using namespace h5io;

// The file is built in memory (HDF5's core driver, no backing store) and written with
// write(2): a full disk is an IoError here, never an HDF5 file the library cannot close.
void WriteSnapshotFile(const std::string& path, const Snapshot& snapshot,
                       const std::map<std::string, std::string>& attributes,
                       const std::vector<ContactHistory>* history) {
  ValidateSnapshot(snapshot);
  const std::vector<char> image = Guarded(path, "cannot write the snapshot file", [&] {
    H5::FileAccPropList access = AccessList();
    H5Pset_fapl_core(access.getId(), 1 << 20, false);
    H5::H5File file(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    {
      H5::Group root = file.openGroup("/");
      for (const auto& [key, value] : attributes) WriteStringAttribute(root, key, value);
      H5::Group group = file.createGroup("/snapshot");
      WriteSnapshotGroup(group, snapshot);
      if (history) {
        const H5::CompType type = HistoryType();
        const QuietId dataset = CreateArray(
            group, "history", type, history->size(), "a, b: 1; xi: m",
            "tangential spring elongation of each loaded contact: a, b the grain ids, or b a "
            "wall's key id 0xFFFFFFF0 + k (k = 1 left, 2 right, 3 bottom)");
        if (!history->empty()) H5::DataSet(dataset.id()).write(history->data(), type);
      }
    }
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size <= 0) throw H5::FileIException("WriteSnapshotFile", "no file image");
    std::vector<char> bytes(static_cast<size_t>(size));
    if (H5Fget_file_image(file.getId(), bytes.data(), bytes.size()) != size) {
      throw H5::FileIException("WriteSnapshotFile", "the file image is incomplete");
    }
    file.close();
    return bytes;
  });
  WriteWholeFile(path, image);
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
