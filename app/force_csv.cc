#include "app/force_csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <utility>

#include "engine/errors.h"

namespace furrow {
namespace {

void AppendDouble(std::string& out, double value) {
  char buffer[32];
  // Shortest text that parses back to the same double.
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void AppendInt(std::string& out, int64_t value) {
  char buffer[24];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

std::string SystemError() { return std::strerror(errno); }

// A line of the comment header: a scene name may hold anything, but a newline in it would
// end the comment and leave a bare line that no CSV reader expects.
std::string CommentText(const std::string& text) {
  std::string out;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? ' ' : c;
  }
  return out;
}

template <class T>
bool ParseField(const char*& begin, const char* end, T& value) {
  const char* stop = std::find(begin, end, ',');
  auto result = std::from_chars(begin, stop, value);
  if (result.ec != std::errc() || result.ptr != stop) return false;
  begin = stop == end ? end : stop + 1;
  return true;
}

}  // namespace

std::string FormatForceCsvRow(const ForceLogRow& row) {
  std::string line;
  line.reserve(160);
  for (const ForceLogColumn& c : ForceLogColumns()) {
    if (!line.empty()) line += ',';
    if (c.integer()) {
      AppendInt(line, c.Count(row));
    } else {
      AppendDouble(line, c.Real(row));
    }
  }
  return line;
}

ForceCsv ForceCsv::Create(const std::string& path, const ForceCsvHeader& header) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw IoError(path + ": cannot create the CSV file: " + SystemError());
  ForceCsv csv(path, fd);
  std::string text;
  text += "# furrow force log\n";
  text += "# scene: " + CommentText(header.scene_name) + "\n";
  text += "# seed: " + std::to_string(header.seed) + "\n";
  text += "# version: " + CommentText(header.version) + "\n";
  text += std::string("# ") + kSignConvention + "\n";
  for (const ForceLogColumn& c : ForceLogColumns()) {
    text += std::string("# ") + c.csv + " [" + c.unit + "]: " + c.meaning + "\n";
  }
  for (const std::string& line : header.extra_lines) text += "# " + CommentText(line) + "\n";
  text += ForceCsvHeaderRow();
  text += '\n';
  csv.Write(text);
  return csv;
}

ForceCsv::ForceCsv(ForceCsv&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      whole_bytes_(other.whole_bytes_) {}

ForceCsv& ForceCsv::operator=(ForceCsv&& other) noexcept {
  if (this != &other) {
    try {
      Close();
    } catch (...) {
    }
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    whole_bytes_ = other.whole_bytes_;
  }
  return *this;
}

ForceCsv::~ForceCsv() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: warning: %s\n", e.what());
  }
}

void ForceCsv::Write(const std::string& text) {
  if (fd_ < 0) throw IoError(path_ + ": file is closed");
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? SystemError() : std::strerror(ENOSPC);
      // What was written of this text goes again: the file ends with its last whole row.
      if (::ftruncate(fd_, whole_bytes_) == 0) ::lseek(fd_, whole_bytes_, SEEK_SET);
      throw IoError(path_ + ": cannot write: " + why);
    }
    done += size_t(n);
  }
  whole_bytes_ += int64_t(text.size());
}

void ForceCsv::Append(const ForceLogRow& row) {
  std::string line = FormatForceCsvRow(row);
  line += '\n';
  Write(line);
}

// Every row reached the OS when it was written: nothing is held back to flush.
void ForceCsv::Flush() {}

void ForceCsv::Close() {
  if (fd_ < 0) return;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) throw IoError(path_ + ": cannot write: " + SystemError());
}

std::vector<ForceLogRow> ForceCsv::Read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open: " + SystemError());
  std::vector<ForceLogRow> rows;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  const std::string header_row = ForceCsvHeaderRow();
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != header_row) {
        throw IoError(path + ":" + std::to_string(line_number) + ": unexpected header row");
      }
      header_seen = true;
      continue;
    }
    ForceLogRow row;
    const char* p = line.data();
    const char* end = p + line.size();
    bool ok = true;
    for (const ForceLogColumn& c : ForceLogColumns()) {
      ok = ok && (c.integer() ? ParseField(p, end, row.*c.count) : ParseField(p, end, row.*c.real));
    }
    ok = ok && p == end && line.back() != ',';
    if (!ok) {
      throw IoError(path + ":" + std::to_string(line_number) + ": malformed row '" + line +
                    "' (expected " + std::to_string(ForceLogColumns().size()) +
                    " comma-separated numbers)");
    }
    rows.push_back(row);
  }
  if (!header_seen) throw IoError(path + ": no header row");
  return rows;
}

}  // namespace furrow
