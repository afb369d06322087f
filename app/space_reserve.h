// Disk space held back for a run's last writes. A run on a disk that fills up stops (an
// IoError), and then still has to close run.h5 (HDF5 writes its metadata when it closes)
// and write summary.json: a hidden file of a few hundred kB, made when the outputs are
// created and removed just before those closing writes, leaves them room.
#pragma once

#include <cstdint>
#include <string>

namespace furrow {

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
