// The scene file's lists of travel spans ([lesson] notes and playback):
//   notes = [{from = 0.0, to = 0.01, text = "..."}, ...]
// Each element a table with exactly from, to (m of plate travel, 0 <= from < to) and the
// key's own third key (KeySpec::span_key): a non-empty string `text`, or a number in the
// key's range; numeric spans may not overlap (one playback speed for each travel).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

#include "app/scene_schema.h"
#include "engine/scene.h"

namespace furrow {

// One problem, at the value (or key) at fault.
struct SpanIssue {
  toml::source_region where;
  std::string message;
};

// The spans `node` holds, or nothing and every problem in *issues.
std::optional<std::vector<TravelSpan>> ReadTravelSpans(const KeySpec& spec, const toml::node& node,
                                                       std::vector<SpanIssue>* issues);

}  // namespace furrow
