// The `quality` presets: named sets of the knobs that trade accuracy for speed (the time step,
// the grain size, the field grid, the frame size), chosen from the measured trade in
// docs/TRADEOFF.md. A preset supplies a value only where the scene gives none: any key the
// scene (or --set, or a study) gives overrides the preset's.
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "engine/scene.h"

namespace furrow {

struct PresetValue {
  std::string_view key;   // dotted scene key: "time.dt_fraction"
  std::string_view text;  // the value as a scene file would give it: "0.45"
  std::function<void(Scene&)> set;
};

struct QualityPreset {
  std::string_view name;  // "preview"
  std::vector<PresetValue> values;
};

// Every preset, in order from the most faithful to the fastest.
const std::vector<QualityPreset>& QualityPresets();

// The preset called `name`, or nullptr.
const QualityPreset* FindQualityPreset(std::string_view name);

}  // namespace furrow
