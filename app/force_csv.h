// forces.csv: the force log as text for a spreadsheet. '#' comment lines first (scene name,
// seed, version, the sign convention, each column's unit and meaning: app/force_log.h), then
// a header row, then one row per log entry with doubles printed shortest round-trip (they
// parse back to the same bits).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "app/force_log.h"

namespace furrow {

struct ForceCsvHeader {
  std::string scene_name;
  uint64_t seed = 0;
  std::string version;
  std::vector<std::string> extra_lines;  // more comment lines (written after '# ')
};

class ForceCsv {
 public:
  // Creates (truncates) the file and writes the comment lines and the header row.
  // Throws IoError naming the path.
  static ForceCsv Create(const std::string& path, const ForceCsvHeader& header);

  ForceCsv(ForceCsv&& other) noexcept;
  ForceCsv& operator=(ForceCsv&& other) noexcept;
  ForceCsv(const ForceCsv&) = delete;
  ForceCsv& operator=(const ForceCsv&) = delete;
  ~ForceCsv();  // closes; errors are reported on stderr (call Close() to get them)

  // Writes one row, whole: each row reaches the OS as it is written (one write(2)), and a
  // write that fails part-way (a full disk) is cut back to the last whole row before the
  // IoError, so the file never ends mid-row.
  void Append(const ForceLogRow& row);
  void Flush();
  // Safe to call more than once. Throws IoError if the final write fails.
  void Close();

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

  // Reads a forces.csv back (comment lines and the header row skipped). Throws IoError with
  // path:line on a malformed row.
  static std::vector<ForceLogRow> Read(const std::string& path);

 private:
  ForceCsv(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  void Write(const std::string& text);
  std::string path_;
  int fd_ = -1;
  int64_t whole_bytes_ = 0;  // the file's length after the last whole write
};

// One data row as written (no newline), exposed for tests.
std::string FormatForceCsvRow(const ForceLogRow& row);

}  // namespace furrow
