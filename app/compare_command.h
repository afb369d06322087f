// furrow compare ACTUAL GOLDEN: PNG pictures against golden ones with the tolerance of
// furrow's own golden tests (render/image_compare.h), for a project's own scenes.
// Also what `furrow render RUN_DIR --golden DIR` runs after rendering.
//
// ACTUAL and GOLDEN are two PNG files, two folders (every PNG in GOLDEN against the file
// of the same name in ACTUAL; actual files without a golden are not compared), or a file
// and a folder (the folder's file of the same name). One line per image, then a summary:
//   identical  00001.png
//   within     00002.png  12 px (0.003 %) differ by > 2/255, max 9/255, RMS 0.021
//   DIFFERS    00003.png  1532 px (1.187 %) differ by > 2/255, max 200/255, RMS 9.812; ...
//   BAD INPUT  00004.png  golden/00004.png is 640x360, out/00004.png is 800x450
// Exit: 0 all match, 1 some differ, 2 bad input (a file missing, not a PNG, sizes differ).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "render/image_compare.h"

namespace CLI {
class App;
}

namespace furrow {

// The tolerance options of compare and render --golden, as given on the command line.
struct ToleranceFlags {
  std::string preset = "default";  // "default" (the golden tests') or "exact"
  std::optional<int> pixel_threshold;
  std::optional<double> max_off_percent;
  std::optional<int> max_delta;
  std::optional<double> max_rms;
};

// Registers --tolerance, --pixel-threshold, --max-off-percent, --max-delta, --max-rms.
void AddToleranceOptions(CLI::App* command, ToleranceFlags* flags);
// The tolerance they give: the preset, then each option given over it.
ImageTolerance ToleranceOf(const ToleranceFlags& flags);

struct CompareOptions {
  std::string actual, golden;
  ImageTolerance tolerance;  // the golden tests' by default
  std::string diff_dir;      // difference images; "" = next to each actual picture
};

// One picture against its golden.
struct ImagePair {
  std::string name;    // as printed: the file name
  std::string actual;  // paths
  std::string golden;
};

enum class PairOutcome { kIdentical, kWithinTolerance, kDiffers, kBadInput };

struct PairResult {
  PairOutcome outcome = PairOutcome::kBadInput;
  std::string line;  // what the log shows
};

// The pairs of `options` (files or folders); InputError when a path is missing, a folder
// holds no PNG, or a file and a folder are given the other way round.
std::vector<ImagePair> PairImages(const std::string& actual, const std::string& golden);

// Compares one pair; writes a difference image when they differ.
PairResult ComparePair(const ImagePair& pair, const CompareOptions& options);

// Compares every pair, prints a line each and a summary to `out`; the exit code.
int CompareImageSets(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                     std::ostream& out);

// furrow compare.
int CompareCommand(const CompareOptions& options);

}  // namespace furrow
