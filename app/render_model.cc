#include "app/render_model.h"

#include <algorithm>
#include <charconv>

#include "app/scene_schema.h"

namespace furrow {

std::optional<LayerMask> ParseLayers(const std::vector<std::string>& names, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) {
      std::string allowed;
      for (std::string_view n : kLayerNames)
        allowed += (allowed.empty() ? "" : ", ") + std::string(n);
      *error = why + "; allowed: " + allowed;
    }
    return std::nullopt;
  };
  if (names.empty()) return fail("no layer given");
  LayerMask mask = 0;
  for (const std::string& name : names) {
    const auto it = std::find(kLayerNames.begin(), kLayerNames.end(), name);
    if (it == kLayerNames.end()) return fail("unknown layer \"" + name + "\"");
    const LayerMask bit = 1u << (it - kLayerNames.begin());
    if (mask & bit) return fail("layer \"" + name + "\" is given twice");
    mask |= bit;
  }
  return mask;
}

bool ParseRenderSize(const std::string& text, int* width, int* height, std::string* error) {
  const KeySpec* spec = FindSceneKey("render.size");
  const auto fail = [&](const std::string& why) {
    if (error) *error = why + "; allowed: " + DescribeAllowed(*spec) + ", e.g. 1920x1080";
    return false;
  };
  const size_t x = text.find('x');
  if (x == std::string::npos) return fail("\"" + text + "\" is not WxH");
  int values[2] = {0, 0};
  const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
  const ValueRange* ranges[2] = {&spec->range, &spec->range2};
  for (int k = 0; k < 2; ++k) {
    const char* begin = parts[k].data();
    const char* end = begin + parts[k].size();
    const auto [ptr, ec] = std::from_chars(begin, end, values[k]);
    if (parts[k].empty() || ec == std::errc::invalid_argument ||
        (ptr != end && ec == std::errc())) {
      return fail("\"" + text + "\" is not WxH");
    }
    if (ec == std::errc::result_out_of_range || !ranges[k]->Contains(values[k])) {
      return fail(std::string(k == 0 ? "width " : "height ") + parts[k] + " is out of range");
    }
    if (values[k] % 2 != 0) {
      return fail(std::string(k == 0 ? "width " : "height ") + parts[k] +
                  " is odd (H.264 video in yuv420p needs even sizes)");
    }
  }
  *width = values[0];
  *height = values[1];
  return true;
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
