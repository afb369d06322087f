// Disk space held back for a run's last writes. A run on a disk that fills up stops (an
// IoError), and then still has to close run.h5 (HDF5 writes its metadata when it closes)
// and write summary.json: a hidden file of a few hundred kB, made when the outputs are
// created and removed just before those closing writes, leaves them room.
#pragma once

#include <cstdint>
#include <string>

namespace furrow {

// Throws IoError ("path: cannot write WHAT: No space left on device ...") unless the
// file system holding `path` has `bytes` free and a margin for HDF5's metadata. HDF5
// does not recover from a write that fails half done (its metadata, written later, then
// points at data that never reached the disk, and the file no longer reads): run.h5
// asks before every write instead, and the run stops with the file whole.
void RequireFreeSpace(const std::string& path, int64_t bytes, const std::string& what);

class SpaceReserve {
 public:
  static constexpr int64_t kBytes = 512 * 1024;

  // Creates `dir`/.furrow-reserve of kBytes. Throws IoError naming the path when the
  // space is not there (a disk full already: nothing is run).
  explicit SpaceReserve(const std::string& dir);
  ~SpaceReserve();  // releases
  SpaceReserve(const SpaceReserve&) = delete;
  SpaceReserve& operator=(const SpaceReserve&) = delete;

  // Removes the file, giving its space back; safe to call more than once.
  void Release();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool held_ = false;
};

}  // namespace furrow
