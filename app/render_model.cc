#include "app/render_model.h"

#include <algorithm>

namespace furrow {

std::optional<LayerMask> ParseLayers(const std::vector<std::string>& names, std::string* error) {
  LayerMask mask = 0;
  for (const std::string& name : names) {
    const auto it = std::find(kLayerNames.begin(), kLayerNames.end(), name);
    if (it == kLayerNames.end()) {
      if (error) *error = "unknown layer \"" + name + "\"";
      return std::nullopt;
    }
    mask |= 1u << (it - kLayerNames.begin());
  }
  return mask;
}

RenderModel CompileRender(const Scene& scene) {
  const RenderSpec& r = scene.render;
  RenderModel m;
  m.enabled = r.enabled;
  // The scene parser accepted only known names.
  m.layers = ParseLayers(r.layers, nullptr).value_or(0);
  m.width = r.width;
  m.height = r.height;
  m.frames_per_mm = r.frames_per_mm;
  m.frames_per_second = r.frames_per_second;
  ParseColormap(r.colormap, &m.colormap);
  const auto coloring =
      std::find(kGrainColoringNames.begin(), kGrainColoringNames.end(), r.grain_color);
  if (coloring != kGrainColoringNames.end()) {
    m.grain_color = GrainColoring(coloring - kGrainColoringNames.begin());
  }
  m.arrow_scale = r.arrow_scale;
  m.video = r.video;
  m.video_fps = r.video_fps;
  const LessonSpec& lesson = scene.lesson;
  m.title = lesson.title;
  for (const TravelSpan& n : lesson.notes) m.notes.push_back({n.from, n.to, n.text});
  for (const TravelSpan& p : lesson.playback) m.playback.push_back({p.from, p.to, p.value});
  m.wedge_still = lesson.wedge_still;
  m.still_seconds = lesson.still_seconds;
  return m;
}

}  // namespace furrow
