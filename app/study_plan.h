// A study expanded into its runs. The cases are every combination of the axes' values (the
// first axis varies slowest); the runs are every case for every seed, in the canonical order
// (seeds in the study file's order, then cases), which fixes shards and folders. Each run gets
// the exact scene file it runs: the base scene with the study's values set, printed whole.
// Every run's scene is checked by the scene parser before anything runs; a problem points at
// the study file's value that caused it and names the cases it affects.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/scene_file.h"
#include "app/study_file.h"

namespace furrow {

struct StudyCase {
  int index = 0;
  std::string dir;                  // "case-003", under runs/
  std::string label;                // "plate.angle=30 plate.speed=0.02"; "base" without axes
  std::vector<std::string> values;  // TOML text, one per axis
  double travel = 0.0;              // m, plate.travel
  int windows = 1;                  // output.windows
  double angle = 0.0;               // rad, plate.angle
};

struct StudyRun {
  int case_index = 0;
  uint64_t seed = 0;
  std::string path;        // in the study folder: "runs/case-003/seed-0007"
  std::string scene_text;  // the scene file the run runs
  std::string scene_hash;  // FNV-1a 64 of scene_text, 16 hex digits: recognises a finished run
  std::string bed_key;     // its bed in the cache (BedCacheKey); "" when bed.cache is false
  std::string bed_path;    // the cached bed's file (BedCachePath); "" when bed.cache is false
  int threads = 1;         // the scene's threads
};

struct StudyPlan {
  std::string name;
  std::string study_hash;         // of the study file, its base scene and furrow's version
  std::vector<std::string> axes;  // the axes' scene keys
  std::vector<uint64_t> seeds;
  double bin_width = kDefaultStudyBinWidth;  // m
  std::vector<StudyCase> cases;
  std::vector<StudyRun> runs;  // canonical order: runs[s * cases + c] is seed s, case c
};

struct StudyPlanResult {
  std::optional<StudyPlan> plan;  // set when no generated scene has an error
  std::vector<SceneIssue> errors;
  std::vector<SceneIssue> warnings;
};

StudyPlanResult PlanStudy(const StudySpec& spec);

// 16 hex digits of FNV-1a 64 over the study file, its base scene and furrow's version: the
// identity of a study, which `furrow merge` compares.
std::string StudyHash(const StudySpec& spec);

// The base scene with each (dotted key, TOML text) set, in order, as --set would (setting
// time.dt drops the file's time.dt_fraction and vice versa), printed whole by toml++ after
// the comment lines `header` (each line without '#'). Throws toml::parse_error on bad TOML.
std::string GenerateSceneText(const std::string& base_text,
                              const std::vector<std::pair<std::string, std::string>>& values,
                              const std::vector<std::string>& header);

// Shard K of N of a study: K in [0, N).
struct Shard {
  int index = 0;
  int count = 1;
};

// "K/N" with 0 <= K < N; nullopt and *error set otherwise.
std::optional<Shard> ParseShard(const std::string& text, std::string* error);

// The runs of a shard, [begin, end) in the canonical order: the runs are cut into N
// contiguous blocks, block K from floor(K R / N) to floor((K + 1) R / N) for R runs. So the
// shards are disjoint and together hold every run, and a shard holds whole seeds but at its
// two ends, so it prepares few beds.
std::pair<size_t, size_t> ShardRange(size_t runs, Shard shard);

}  // namespace furrow
