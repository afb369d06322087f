// `furrow bed SCENE`: prepares a scene's bed into the cache (or finds it there) and runs
// nothing else. A study prepares each distinct bed once this way before its runs, in
// parallel processes; the bed cache's lock makes concurrent preparations of one bed safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace furrow {

struct BedOptions {
  std::string scene_path;
  std::vector<std::string> overrides;  // --set key=value
  std::optional<uint64_t> seed;        // overrides the scene's seed
  bool quiet = false;                  // no progress, no closing line
};

// Exit codes: 0 the bed is in the cache; 2 bad scene, or a scene without a cache
// (bed.cache = false, or no cache folder); 3 settling was interrupted or did not settle.
int BedCommand(const BedOptions& options);

}  // namespace furrow
