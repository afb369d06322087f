#include "app/space_reserve.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "engine/errors.h"

namespace furrow {

void RequireFreeSpace(const std::string& path, int64_t bytes, const std::string& what) {
  constexpr int64_t kMetadataMargin = 64 * 1024;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  struct statvfs fs {};
  if (::statvfs(dir.empty() ? "." : dir.c_str(), &fs) != 0) return;  // unknown: let the write say
  const int64_t free = int64_t(fs.f_bavail) * int64_t(fs.f_frsize);
  if (free >= bytes + kMetadataMargin) return;
  throw IoError(path + ": cannot write " + what + ": No space left on device (" +
                std::to_string(free / 1024) + " kB free, about " +
                std::to_string((bytes + kMetadataMargin) / 1024) + " kB needed)");
}

SpaceReserve::SpaceReserve(const std::string& dir) : path_(dir + "/.furrow-reserve") {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path_ + ": cannot create: " + std::strerror(errno));
  held_ = true;
  // Blocks that are really there: posix_fallocate, or zeros where the file system has none.
  int error = ::posix_fallocate(fd, 0, kBytes);
  if (error == EOPNOTSUPP || error == EINVAL) {
    const std::vector<char> zeros(kBytes, 0);
    error = ::write(fd, zeros.data(), zeros.size()) == kBytes ? 0 : (errno ? errno : ENOSPC);
  }
  ::close(fd);
  if (error != 0) {
    Release();
    throw IoError(path_ + ": cannot reserve " + std::to_string(kBytes / 1024) +
                  " kB for the run's last writes: " + std::strerror(error));
  }
}

SpaceReserve::~SpaceReserve() { Release(); }

void SpaceReserve::Release() {
  if (!held_) return;
  held_ = false;
  ::unlink(path_.c_str());
}

}  // namespace furrow
