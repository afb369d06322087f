// Image comparison for golden-image tests: exact first, then a stated small tolerance.
#pragma once

#include <string>

#include "render/image.h"

namespace furrow {

struct ImageDiff {
  bool same_size = false;
  bool identical = false;
  long differing_pixels = 0;  // pixels with some channel off by more than the per-pixel bound
  double differing_fraction = 0.0;
  int max_channel_delta = 0;  // 0..255, over all RGBA channels
  double rms = 0.0;           // over all RGBA channels, in 0..255 units
};

// The tolerance the golden tests use: at most 0.1 % of pixels off by more than 2/255, none
// off by more than 32/255, RMS at most 1.0 (in 0..255 units).
struct ImageTolerance {
  int pixel_delta = 2;
  double max_fraction = 0.001;
  int max_delta = 32;
  double max_rms = 1.0;
};

ImageDiff CompareImages(const Image& actual, const Image& expected, int pixel_delta = 2);

// Identical, or within the tolerance.
bool Matches(const ImageDiff& d, const ImageTolerance& t = ImageTolerance());

// One line: "identical" or "312 px (0.14 %) differ by > 2/255, max 40/255, RMS 1.3".
std::string Describe(const ImageDiff& d, const ImageTolerance& t = ImageTolerance());

// Where the images differ: grey copy of `expected`, pixels off by more than `pixel_delta` in
// red (brighter = larger difference).
Image DifferenceImage(const Image& actual, const Image& expected, int pixel_delta = 2);

}  // namespace furrow
