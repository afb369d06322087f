// A picture against its golden image in media/golden/ (FURROW_GOLDEN_DIR), for every test
// program that renders: exact match first; else it fails when more than 0.1 % of pixels
// differ by more than 2/255, any by more than 32/255, or the RMS is above 1.0
// (ImageTolerance). On failure the actual picture and a difference image go to
// <cwd>/golden_out/. A missing golden image fails. FURROW_UPDATE_GOLDEN=1 (make
// update-golden) writes the goldens instead of comparing.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image_compare.h"
#include "render/png_io.h"

namespace furrow {

// out_name: the stem of the files written on failure (default: the golden's name).
inline void CheckGolden(const std::string& name, const Image& actual, std::string out_name = "") {
  if (out_name.empty()) out_name = name;
  const std::filesystem::path golden = std::filesystem::path(FURROW_GOLDEN_DIR) / (name + ".png");
  if (std::getenv("FURROW_UPDATE_GOLDEN")) {
    std::filesystem::create_directories(golden.parent_path());
    PngOptions small;
    small.compression_level = 9;
    ASSERT_EQ(WritePng(actual, golden.string(), small), "");
    std::printf("wrote %s\n", golden.string().c_str());
    return;
  }
  Image expected;
  const std::string read_error = ReadPng(golden.string(), &expected);
  const std::filesystem::path out_dir = std::filesystem::current_path() / "golden_out";
  const std::filesystem::path actual_path = out_dir / (out_name + ".actual.png");
  if (!read_error.empty()) {
    std::filesystem::create_directories(out_dir);
    WritePng(actual, actual_path.string());
    FAIL() << "golden image missing: " << read_error << "\n  actual picture: " << actual_path
           << "\n  (make update-golden writes the goldens; review them before committing)";
  }
  const ImageDiff diff = CompareImages(actual, expected);
  if (Matches(diff)) {
    if (!diff.identical)
      std::printf("note: %s is within tolerance, not identical: %s\n", name.c_str(),
                  Describe(diff).c_str());
    return;
  }
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path diff_path = out_dir / (out_name + ".diff.png");
  WritePng(actual, actual_path.string());
  if (diff.same_size) WritePng(DifferenceImage(actual, expected), diff_path.string());
  FAIL() << name << " differs from " << golden << ": " << Describe(diff)
         << "\n  actual: " << actual_path << "\n  difference: " << diff_path;
}

}  // namespace furrow
