#include "app/quality_presets.h"

namespace furrow {

const std::vector<QualityPreset>& QualityPresets() {
  // Chosen from, and measured by, `make tradeoff` (scenes/studies/tradeoff_presets.toml, against
  // "paper" on the paper's A = 60 deg case at V = 0.1 and 0.2 m/s, ten seeds each;
  // docs/TRADEOFF.md): "fast" is the largest step the time-step study cannot tell from
  // 0.01 t_c; "preview" adds grains 1.5x the paper's, the cheapest grain size on the front.
  static const std::vector<QualityPreset> presets = {
      {.name = "paper",
       .values = {{"time.dt_fraction", "0.272", [](Scene& s) { s.time.dt_fraction = 0.272; }}}},
      {.name = "fast",
       .values = {{"time.dt_fraction", "0.45", [](Scene& s) { s.time.dt_fraction = 0.45; }}}},
      {.name = "preview",
       .values = {{"time.dt_fraction", "0.45", [](Scene& s) { s.time.dt_fraction = 0.45; }},
                  {"grains.radius", "0.0075", [](Scene& s) { s.grains.mean_radius = 0.0075; }},
                  {"analysis.grid", "[100, 50]",
                   [](Scene& s) {
                     s.analysis.grid_nx = 100;
                     s.analysis.grid_ny = 50;
                   }},
                  {"render.size", "[640, 360]",
                   [](Scene& s) {
                     s.render.width = 640;
                     s.render.height = 360;
                   }}}},
  };
  return presets;
}

const QualityPreset* FindQualityPreset(std::string_view name) {
  for (const QualityPreset& preset : QualityPresets()) {
    if (preset.name == name) return &preset;
  }
  return nullptr;
}

}  // namespace furrow
