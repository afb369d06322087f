// The HDF5 helpers of furrow's files (run.h5, the bed cache's snapshot files): errors
// turned into IoError naming the path, attributes, 1-D arrays, the file-access list every
// open uses, and the one way an HDF5 object is closed (CloseQuietly). The C++ API's
// objects close in their destructors, where a failure (a full disk) cannot be reported;
// the writers hold C ids instead and close each exactly once.
#pragma once

#include <H5Cpp.h>

#include <cerrno>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "app/run_file.h"
#include "engine/errors.h"

namespace furrow::h5io {

// Chunk of the snapshots' arrays (elements).
inline constexpr hsize_t kSnapshotChunk = 16384;

// HDF5 prints its error stack to stderr by default; we turn errors into IoError instead.
void SilenceHdf5();

// An IoError naming the path and the action, with the system's reason when a write
// failed for want of space (errno as the failed call left it).
[[noreturn]] void ThrowIo(const std::string& path, const std::string& what, const H5::Exception& e,
                          int system_error);

// Runs f, turning an HDF5 exception into an IoError that names the path and the action.
template <class F>
auto Guarded(const std::string& path, const std::string& what, F&& f) -> decltype(f()) {
  SilenceHdf5();
  errno = 0;  // what a failed write leaves here is its reason, not an older one
  try {
    return f();
  } catch (const H5::Exception& e) {
    ThrowIo(path, what, e, errno);
  }
}

bool LinkExists(hid_t loc, const std::string& name);

// File locks off, for every open (app/h5_io.cc says why).
H5::FileAccPropList AccessList();
H5::H5File OpenFile(const std::string& path, unsigned flags);

// Closes an HDF5 id of any kind once, errors silenced; returns whether it closed. An id
// whose close failed must not be closed again (HDF5 frees it half-way: a second close,
// or H5close at exit, would crash): the caller forgets it, HDF5 is marked as holding a
// file it could not close (Hdf5HoldsUnclosedFile, app/run_file.h), and the process will
// leave without HDF5's exit handler (an on_exit handler that runs before it).
bool CloseQuietly(hid_t id);

H5::StrType VarString();
void WriteStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value);
void WriteDoubleAttribute(H5::H5Object& object, const std::string& name, double value);
void WriteInt64Attribute(H5::H5Object& object, const std::string& name, int64_t value);
void WriteUint64Attribute(H5::H5Object& object, const std::string& name, uint64_t value);
void WriteAttribute(H5::H5Object& object, const std::string& name, const AttributeValue& value);
AttributeValue ReadAttributeValue(const H5::Attribute& attribute);
double ReadDoubleAttribute(const H5::H5Object& object, const std::string& name);
int64_t ReadInt64Attribute(const H5::H5Object& object, const std::string& name);
std::string ReadStringAttribute(const H5::H5Object& object, const std::string& name);

template <class T>
const H5::PredType& NativeType() {
  if constexpr (std::is_same_v<T, double>) return H5::PredType::NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, int64_t>) return H5::PredType::NATIVE_INT64;
  if constexpr (std::is_same_v<T, uint32_t>) return H5::PredType::NATIVE_UINT32;
  if constexpr (std::is_same_v<T, int32_t>) return H5::PredType::NATIVE_INT32;
}

// One reference to an HDF5 object, closed quietly (CloseQuietly) when it goes. The C++
// API's objects close in their destructors and print to stderr when that fails (a full
// disk): a writer keeps what it creates in one of these and works on C++ views of it
// (H5::DataSet(id.id())), which only drop their own reference.
class QuietId {
 public:
  QuietId() = default;
  explicit QuietId(const H5::IdComponent& object) : id_(object.getId()) { H5Iinc_ref(id_); }
  ~QuietId() { CloseQuietly(id_); }
  QuietId(const QuietId&) = delete;
  QuietId& operator=(const QuietId&) = delete;
  QuietId(QuietId&& other) noexcept : id_(other.id_) { other.id_ = -1; }
  QuietId& operator=(QuietId&& other) noexcept {
    if (this != &other) {
      CloseQuietly(id_);
      id_ = other.id_;
      other.id_ = -1;
    }
    return *this;
  }
  hid_t id() const { return id_; }

 private:
  hid_t id_ = -1;
};

// A 1-D dataset of n elements, chunked and compressed (shuffle + deflate 4) when n > 0.
QuietId CreateArray(H5::Group& group, const std::string& name, const H5::DataType& type, size_t n,
                    const char* units, const char* description);

template <class T>
void WriteArray(H5::Group& group, const std::string& name, const std::vector<T>& values,
                const char* units, const char* description) {
  const QuietId dataset =
      CreateArray(group, name, NativeType<T>(), values.size(), units, description);
  if (!values.empty()) H5::DataSet(dataset.id()).write(values.data(), NativeType<T>());
}

size_t DatasetLength(const H5::DataSet& dataset);

template <class T>
std::vector<T> ReadArray(const H5::Group& group, const std::string& name) {
  H5::DataSet dataset = group.openDataSet(name);
  std::vector<T> values(DatasetLength(dataset));
  if (!values.empty()) dataset.read(values.data(), NativeType<T>());
  return values;
}

}  // namespace furrow::h5io
