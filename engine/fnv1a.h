// 64-bit FNV-1a: a small, stable hash of bytes, the same on every machine and compiler
// (the checkpoint's checksum, the bed cache's key).
#pragma once

#include <cstdint>
#include <string_view>

namespace furrow {

constexpr uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace furrow
