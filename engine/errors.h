// One error model for every layer: each throws one of these at its boundary, and the
// command line turns them into exit codes (app/exit_codes.h; the README's table):
//   InputError  what was given cannot be used (a bad argument, a file that is not what
//               it should be, a path that cannot be written): exit 2, nothing written;
//   IoError     reading or writing failed part-way (a full disk, a file cut short): the
//               work stops, exit 3, and what was written so far stays readable.
// The renderer, a library of its own, reports with strings; app/frame_recorder.h turns
// them into these.
#pragma once

#include <stdexcept>
#include <string>

namespace furrow {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace furrow
