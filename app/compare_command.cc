#include "app/compare_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "app/exit_codes.h"
#include "engine/errors.h"
#include "render/png_io.h"

namespace furrow {

namespace fs = std::filesystem;

namespace {

bool IsPng(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png";
}

// The PNG files of a folder by name, without the difference images compare writes.
std::map<std::string, std::string> PngFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !IsPng(e.path())) continue;
    if (name.size() > 9 && name.compare(name.size() - 9, 9, ".diff.png") == 0) continue;
    files[name] = e.path().string();
  }
  return files;
}

std::string Tolerance(const ImageTolerance& t) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "tolerance: at most %.3f %% of pixels off by > %d/255, none by > %d/255, RMS <= "
                "%.3f",
                100.0 * t.max_fraction, t.pixel_delta, t.max_delta, t.max_rms);
  return buf;
}

std::string Size(const Image& i) {
  return std::to_string(i.width) + "x" + std::to_string(i.height);
}

}  // namespace

void AddToleranceOptions(CLI::App* command, ToleranceFlags* flags) {
  command
      ->add_option("--tolerance", flags->preset,
                   "default (furrow's golden tests: at most 0.1 % of pixels off by more than "
                   "2/255, none by more than 32/255, RMS <= 1) or exact (the same bytes)")
      ->check(CLI::IsMember({"default", "exact"}));
  command
      ->add_option("--pixel-threshold", flags->pixel_threshold,
                   "a pixel is off when a channel differs by more than this (0-255)")
      ->check(CLI::Range(0, 255));
  command
      ->add_option("--max-off-percent", flags->max_off_percent,
                   "largest share of pixels off allowed, percent")
      ->check(CLI::Range(0.0, 100.0));
  command
      ->add_option("--max-delta", flags->max_delta,
                   "largest difference of any channel allowed (0-255)")
      ->check(CLI::Range(0, 255));
  command
      ->add_option("--max-rms", flags->max_rms,
                   "largest RMS difference over all channels allowed (0-255 units)")
      ->check(CLI::NonNegativeNumber);
}

ImageTolerance ToleranceOf(const ToleranceFlags& flags) {
  ImageTolerance t;
  if (flags.preset == "exact") t = {0, 0.0, 0, 0.0};
  if (flags.pixel_threshold) t.pixel_delta = *flags.pixel_threshold;
  if (flags.max_off_percent) t.max_fraction = *flags.max_off_percent / 100.0;
  if (flags.max_delta) t.max_delta = *flags.max_delta;
  if (flags.max_rms) t.max_rms = *flags.max_rms;
  return t;
}

std::vector<ImagePair> PairImages(const std::string& actual, const std::string& golden) {
  for (const std::string& p : {actual, golden}) {
    if (!fs::exists(p)) throw InputError(p + ": no such file or folder");
  }
  const bool actual_dir = fs::is_directory(actual), golden_dir = fs::is_directory(golden);
  std::vector<ImagePair> pairs;
  if (!actual_dir && !golden_dir) {
    pairs.push_back({fs::path(actual).filename().string(), actual, golden});
  } else if (!actual_dir && golden_dir) {
    const std::string name = fs::path(actual).filename().string();
    pairs.push_back({name, actual, (fs::path(golden) / name).string()});
  } else if (actual_dir && golden_dir) {
    const std::map<std::string, std::string> goldens = PngFiles(golden);
    if (goldens.empty()) throw InputError(golden + ": no PNG files to compare with");
    for (const auto& [name, path] : goldens) {
      pairs.push_back({name, (fs::path(actual) / name).string(), path});
    }
  } else {
    throw InputError(actual + " is a folder and " + golden +
                     " a file: give two files, two folders, or a file and a folder of goldens");
  }
  return pairs;
}

PairResult ComparePair(const ImagePair& pair, const CompareOptions& options) {
  PairResult r;
  auto bad = [&](const std::string& why) {
    r.outcome = PairOutcome::kBadInput;
    r.line = "BAD INPUT  " + pair.name + "  " + why;
    return r;
  };
  Image actual, golden;
  if (!fs::exists(pair.golden)) return bad(pair.golden + ": no such file (no golden)");
  if (!fs::exists(pair.actual)) return bad(pair.actual + ": no such file (nothing rendered)");
  if (std::string e = ReadPng(pair.golden, &golden); !e.empty()) return bad(e);
  if (std::string e = ReadPng(pair.actual, &actual); !e.empty()) return bad(e);
  if (actual.width != golden.width || actual.height != golden.height) {
    return bad(pair.actual + " is " + Size(actual) + ", " + pair.golden + " is " + Size(golden) +
               ": pictures of different sizes are not compared");
  }
  const ImageTolerance& t = options.tolerance;
  const ImageDiff d = CompareImages(actual, golden, t.pixel_delta);
  if (d.identical) {
    r.outcome = PairOutcome::kIdentical;
    r.line = "identical  " + pair.name;
    return r;
  }
  if (Matches(d, t)) {
    r.outcome = PairOutcome::kWithinTolerance;
    r.line = "within     " + pair.name + "  " + Describe(d, t);
    return r;
  }
  r.outcome = PairOutcome::kDiffers;
  r.line = "DIFFERS    " + pair.name + "  " + Describe(d, t) + " (" + Tolerance(t) + ")";
  // The difference image: next to the actual picture, or in the folder asked for.
  const fs::path actual_path(pair.actual);
  const std::string stem = actual_path.stem().string() + ".diff.png";
  fs::path diff = options.diff_dir.empty() ? actual_path.parent_path() / stem
                                           : fs::path(options.diff_dir) / stem;
  std::error_code ec;
  if (!options.diff_dir.empty()) fs::create_directories(options.diff_dir, ec);
  if (std::string e = WritePng(DifferenceImage(actual, golden, t.pixel_delta), diff.string());
      !e.empty()) {
    r.line += "; no difference image: " + e;
  } else {
    r.line += "; difference: " + diff.string();
  }
  return r;
}

int CompareImageSets(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                     std::ostream& out) {
  int counts[4] = {0, 0, 0, 0};
  for (const ImagePair& pair : pairs) {
    const PairResult r = ComparePair(pair, options);
    ++counts[int(r.outcome)];
    out << r.line << "\n";
  }
  const int identical = counts[0], within = counts[1], differs = counts[2], bad = counts[3];
  out << "furrow compare: " << pairs.size() << " image" << (pairs.size() == 1 ? "" : "s") << ": "
      << identical << " identical, " << within << " within tolerance, " << differs << " differ"
      << (differs == 1 ? "s" : "") << ", " << bad << " bad input\n";
  out.flush();
  if (bad) return kExitBadInput;
  return differs ? kExitDiffers : kExitOk;
}

int CompareCommand(const CompareOptions& options) {
  return CompareImageSets(PairImages(options.actual, options.golden), options, std::cout);
}

}  // namespace furrow
