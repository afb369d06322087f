// What a render skipped rather than refused: items with non-finite coordinates or sizes.
#pragma once

#include <string>
#include <vector>

namespace furrow {

struct RenderStats {
  int skipped_items = 0;
  std::vector<std::string> warnings;  // one line per kind of problem, with the count
};

}  // namespace furrow
