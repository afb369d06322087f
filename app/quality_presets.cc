#include "app/quality_presets.h"

namespace furrow {

const std::vector<QualityPreset>& QualityPresets() {
  // The numbers in `measured` come from `make tradeoff` (scenes/studies/tradeoff_presets.toml),
  // against "paper" on the paper's A = 60 deg case at V = 0.1 and 0.2 m/s, ten seeds each.
  static const std::vector<QualityPreset> presets = {
      {.name = "paper",
       .measured = "the paper's time step as a fraction of t_c (6.2e-5 s for its grains); "
                   "the reference of the other presets",
       .values = {{"time.dt_fraction", "0.272", [](Scene& s) { s.time.dt_fraction = 0.272; }}}},
      {.name = "fast",
       .measured = "the largest step the time-step study cannot tell from 0.02 t_c at ten "
                   "seeds; see docs/TRADEOFF.md for its measured speed-up and error",
       .values = {{"time.dt_fraction", "0.45", [](Scene& s) { s.time.dt_fraction = 0.45; }}}},
      {.name = "preview",
       .measured = "grains twice the paper's size at the fast step, a coarser field grid and "
                   "smaller frames: for a first look and for teaching, not for numbers; see "
                   "docs/TRADEOFF.md for its measured speed-up and error",
       .values = {{"time.dt_fraction", "0.45", [](Scene& s) { s.time.dt_fraction = 0.45; }},
                  {"grains.radius", "0.01", [](Scene& s) { s.grains.mean_radius = 0.01; }},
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
