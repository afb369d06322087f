// libFuzzer target of the scene files (make fuzz): any bytes as a scene file, and, after a
// line "--set", one --set override a line. Parsed, validated and compiled as `furrow run`
// does; what must hold is checked and a violation aborts (a crash for libFuzzer): every
// issue has a position and a message, an accepted scene compiles into a model a run can
// take (steps that fit, a positive time step, grains), and nothing crashes or hits
// undefined behaviour (the target is built with ASan and UBSan).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/render_model.h"
#include "app/scene_file.h"
#include "app/scene_schema.h"
#include "engine/model.h"

namespace {

void Require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "scene_fuzzer: violated: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace furrow;
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string text = input;
  std::vector<std::string> overrides;
  const std::string separator = "\n--set\n";
  if (const size_t at = input.find(separator); at != std::string::npos) {
    text = input.substr(0, at);
    size_t begin = at + separator.size();
    while (begin <= input.size()) {
      size_t end = input.find('\n', begin);
      if (end == std::string::npos) end = input.size();
      if (end > begin) overrides.push_back(input.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  const SceneLoad load = ParseSceneText(text, "fuzz.toml", overrides);
  for (const std::vector<SceneIssue>* issues : {&load.errors, &load.warnings}) {
    for (const SceneIssue& issue : *issues) {
      Require(issue.line >= 1 && issue.column >= 1, "an issue has a position");
      Require(!issue.message.empty(), "an issue says what is wrong");
      Require(!issue.Format().empty(), "an issue formats");
    }
  }
  Require(load.scene.has_value() == load.errors.empty(), "a scene exactly when no error");
  if (!load.scene) return 0;

  const Scene& scene = *load.scene;
  const Model model = CompileModel(scene);
  const RenderModel render = CompileRender(scene);
  Require(model.dt > 0.0 && std::isfinite(model.dt), "a positive, finite time step");
  Require(std::isfinite(model.critical_dt) && model.critical_dt > 0.0, "a critical time step");
  Require(model.dt <= 0.5 * model.critical_dt * (1 + 1e-12), "dt in the stable range");
  Require(model.plan.plow_steps >= 1 && model.plan.plow_steps <= int64_t(1e9),
          "1 .. 1e9 steps of plowing");
  Require(model.plan.log_every >= 1 && model.plan.log_every <= model.plan.plow_steps,
          "a log interval inside the plow");
  Require(model.plan.relax_steps >= 0 && model.plan.relax_steps <= int64_t(1e6),
          "relaxation steps in range");
  if (scene.bed.file.empty()) {
    Require(model.bed.grain_count >= 1, "a bed with a grain");
    Require(model.plan.settle_steps_max >= model.plan.settle_steps_min &&
                model.plan.settle_steps_max <= int64_t(1e9),
            "settling that lands and fits");
  }
  Require(model.threads >= 1 && model.threads <= kMaxThreads, "threads in range");
  Require(model.grains.min_radius > 0.0, "grains of positive radius");
  Require(model.plate.shape.thickness <
              model.plate.shape.depth + model.plate.shape.height_above_surface,
          "a plate with a length");
  if (render.enabled) Require(render.video_fps >= 1.0, "a video of at least 1 frame a second");
  Require(!SceneSettings(scene).empty(), "settings to record");
  return 0;
}
