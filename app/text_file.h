// A whole file read with a bound: a regular file of at most `max_bytes`, never a device
// (/dev/zero would be read for ever), a pipe, a socket or a folder. For every text furrow
// reads whole: scene and study files, beds from files, LAMMPS output, a study's records.
#pragma once

#include <cstdint>
#include <string>

namespace furrow {

// Sets *text and returns "", or returns why not as a sentence about `what` ("scene file"),
// without the path (the caller names it): "cannot open the scene file: No such file or
// directory", "is a directory, not a scene file", "is 3000000000 bytes; a scene file is at
// most 1048576 bytes".
std::string ReadBoundedFile(const std::string& path, int64_t max_bytes, const std::string& what,
                            std::string* text);

}  // namespace furrow
