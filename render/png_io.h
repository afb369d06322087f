// PNG files through libpng: opaque pictures are written as RGB (smaller and ~3x faster).
#pragma once

#include <string>

#include "render/image.h"

namespace furrow {

struct PngOptions {
  // zlib level 0..9. 1 (default) is fast: 1920x1080 in ~40 ms; 9 is for small golden files.
  int compression_level = 1;
  // Drop the alpha channel when every pixel is opaque (the renderer's pictures are).
  bool strip_opaque_alpha = true;
};

// Writes `image` to `path`. Returns "" or a message naming the path and the cause.
std::string WritePng(const Image& image, const std::string& path,
                     const PngOptions& options = PngOptions());

// Reads an 8-bit PNG (grey, RGB, RGBA, palette: converted) into RGBA. "" or a message.
std::string ReadPng(const std::string& path, Image* image);

}  // namespace furrow
