// A rendered picture: 8-bit RGBA, rows top-down, no padding. The renderer's only output type.
#pragma once

#include <cstdint>
#include <vector>

namespace furrow {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes, row 0 = top of the picture

  const uint8_t* Pixel(int x, int y) const {
    return rgba.data() + (static_cast<size_t>(y) * width + x) * 4;
  }
  uint8_t* Pixel(int x, int y) { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

}  // namespace furrow
