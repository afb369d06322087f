#include "app/text_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace furrow {

std::string ReadBoundedFile(const std::string& path, int64_t max_bytes, const std::string& what,
                            std::string* text) {
  const std::string too_large = "a " + what + " is at most " + std::to_string(max_bytes) + " bytes";
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    return "cannot open the " + what + ": " + std::strerror(errno);
  }
  if (S_ISDIR(info.st_mode)) return "is a directory, not a " + what;
  if (!S_ISREG(info.st_mode)) {
    return "is not a regular file (a device, a pipe or a socket); give a " + what;
  }
  if (info.st_size > max_bytes)
    return "is " + std::to_string(info.st_size) + " bytes; " + too_large;
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open the " + what + ": " + std::strerror(errno);
  // Read up to one byte past the bound: a file that grows while it is read is refused too.
  text->assign(static_cast<size_t>(max_bytes) < static_cast<size_t>(info.st_size) + 1
                   ? static_cast<size_t>(max_bytes) + 1
                   : static_cast<size_t>(info.st_size) + 1,
               '\0');
  in.read(text->data(), static_cast<std::streamsize>(text->size()));
  text->resize(static_cast<size_t>(in.gcount()));
  char buffer[65536];
  while (!in.eof() && !in.bad() && static_cast<int64_t>(text->size()) <= max_bytes) {
    in.read(buffer, sizeof buffer);
    text->append(buffer, static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) return "cannot read the " + what + ": " + std::strerror(errno);
  if (static_cast<int64_t>(text->size()) > max_bytes) return "grew while it was read; " + too_large;
  return "";
}

}  // namespace furrow
