#include "app/h5_io.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace furrow::h5io {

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

// HDF5 prints its error stack to stderr by default; we turn errors into IoError instead.
void SilenceHdf5() {
  static const bool silenced = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)silenced;
}

[[noreturn]] void ThrowIo(const std::string& path, const std::string& what, const H5::Exception& e,
                          int system_error) {
  const std::string detail = e.getDetailMsg();
  // HDF5 says only "H5Fflush failed"; the system's reason is the one a user can act on.
  const bool disk = system_error == ENOSPC || system_error == EDQUOT || system_error == EFBIG ||
                    system_error == EIO || system_error == EROFS;
  throw IoError(path + ": " + what + (detail.empty() ? "" : ": " + detail) +
                (disk ? std::string(" (") + std::strerror(system_error) + ")" : ""));
}

namespace {

std::atomic<bool> g_unclosed{false};

// Runs first of the exit handlers (it is registered last): a process that holds a file
// HDF5 could not close leaves before the library's own handler (H5close, from libhdf5_cpp's
// destructors) would crash on it, with the exit status it was given.
void LeaveBeforeHdf5Terminates(int status, void*) {
  if (!g_unclosed) return;
  std::fflush(nullptr);
  std::_Exit(status);
}

}  // namespace

bool CloseQuietly(hid_t id) {
  if (id < 0) return true;
  SilenceHdf5();
  herr_t status = -1;
  H5E_BEGIN_TRY {
    switch (H5Iget_type(id)) {
      case H5I_FILE:
        status = H5Fclose(id);
        break;
      case H5I_DATASET:
        status = H5Dclose(id);
        break;
      case H5I_GROUP:
        status = H5Gclose(id);
        break;
      default:
        status = H5Idec_ref(id) >= 0 ? 0 : -1;
        break;
    }
  }
  H5E_END_TRY;
  if (status < 0 && !g_unclosed.exchange(true)) ::on_exit(LeaveBeforeHdf5Terminates, nullptr);
  return status >= 0;
}

bool LinkExists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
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

QuietId CreateArray(H5::Group& group, const std::string& name, const H5::DataType& type, size_t n,
                    const char* units, const char* description) {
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
  QuietId kept(dataset);
  WriteStringAttribute(dataset, "units", units);
  WriteStringAttribute(dataset, "description", description);
  return kept;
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

}  // namespace furrow::h5io

namespace furrow {

bool Hdf5HoldsUnclosedFile() { return h5io::g_unclosed; }

}  // namespace furrow
