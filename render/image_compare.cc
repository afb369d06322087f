#include "render/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace furrow {

ImageDiff CompareImages(const Image& actual, const Image& expected, int pixel_delta) {
  ImageDiff d;
  d.same_size = actual.width == expected.width && actual.height == expected.height &&
                actual.rgba.size() == expected.rgba.size();
  if (!d.same_size) return d;
  d.identical = actual.rgba == expected.rgba;
  if (d.identical) return d;
  double sum2 = 0.0;
  const size_t n = actual.rgba.size() / 4;
  for (size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int delta = std::abs(int(actual.rgba[i * 4 + c]) - int(expected.rgba[i * 4 + c]));
      worst = std::max(worst, delta);
      sum2 += double(delta) * delta;
    }
    d.max_channel_delta = std::max(d.max_channel_delta, worst);
    if (worst > pixel_delta) ++d.differing_pixels;
  }
  d.differing_fraction = n ? double(d.differing_pixels) / n : 0.0;
  d.rms = n ? std::sqrt(sum2 / (4.0 * n)) : 0.0;
  return d;
}

bool Matches(const ImageDiff& d, const ImageTolerance& t) {
  if (!d.same_size) return false;
  if (d.identical) return true;
  return d.differing_fraction <= t.max_fraction && d.max_channel_delta <= t.max_delta &&
         d.rms <= t.max_rms;
}

std::string Describe(const ImageDiff& d, const ImageTolerance& t) {
  if (!d.same_size) return "sizes differ";
  if (d.identical) return "identical";
  char buf[200];
  std::snprintf(buf, sizeof buf, "%ld px (%.3f %%) differ by > %d/255, max %d/255, RMS %.3f",
                d.differing_pixels, 100.0 * d.differing_fraction, t.pixel_delta,
                d.max_channel_delta, d.rms);
  return buf;
}

Image DifferenceImage(const Image& actual, const Image& expected, int pixel_delta) {
  Image out;
  if (actual.width != expected.width || actual.height != expected.height) return out;
  out.width = actual.width;
  out.height = actual.height;
  out.rgba.resize(actual.rgba.size());
  for (size_t i = 0; i + 3 < actual.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(int(actual.rgba[i + c]) - int(expected.rgba[i + c])));
    }
    const uint8_t grey = static_cast<uint8_t>(
        (expected.rgba[i] * 3 + expected.rgba[i + 1] * 6 + expected.rgba[i + 2]) / 10 / 3 + 170);
    if (worst > pixel_delta) {
      out.rgba[i] = static_cast<uint8_t>(std::min(255, 128 + worst * 2));
      out.rgba[i + 1] = 0;
      out.rgba[i + 2] = 0;
    } else {
      out.rgba[i] = out.rgba[i + 1] = out.rgba[i + 2] = grey;
    }
    out.rgba[i + 3] = 255;
  }
  return out;
}

}  // namespace furrow
