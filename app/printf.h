// printf-style formatting into a std::string (GCC 12 has no <format>), for captions and
// labels made of numbers.
#pragma once

#include <cstdio>
#include <string>

namespace furrow {

template <typename... Args>
std::string Printf(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  if (n <= 0) return "";
  std::string out(size_t(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), format, args...);
  out.resize(size_t(n));
  return out;
}

}  // namespace furrow
