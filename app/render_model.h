// The picture's choices of a scene, compiled once next to the engine's Model
// (engine/model.h): layers as a bit mask, the colour map and the grains' colouring as
// enums. The frame builder (app/frame_builder.h) reads this, never the scene's strings.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.h"
#include "render/colormap.h"

namespace furrow {

enum Layer : uint32_t {
  kLayerGrains = 1u << 0,
  kLayerWalls = 1u << 1,           // the container and the plate
  kLayerArrows = 1u << 2,          // displacement arrows
  kLayerInertialNumber = 1u << 3,  // the coarse-grained inertial number, log scale
  kLayerShearBand = 1u << 4,       // the measured band and the wedge model's
  kLayerPile = 1u << 5,            // the pile's free surface
  kLayerText = 1u << 6,            // time, travel and forces
  kLayerChart = 1u << 7,           // drag and lift against travel
  kLayerScaleBar = 1u << 8,
};
using LayerMask = uint32_t;

// The layers' names, in the order of their bits.
inline constexpr std::array<std::string_view, 9> kLayerNames = {
    "grains", "walls", "arrows", "inertial_number", "shear_band",
    "pile",   "text",  "chart",  "scalebar"};

// The mask of named layers; nothing (and *error says which name) for an unknown one, one
// named twice, or none at all.
std::optional<LayerMask> ParseLayers(const std::vector<std::string>& names, std::string* error);

// A picture size "WxH" (e.g. "1920x1080") within render.size's range, both even; false
// (and *error says why) otherwise.
bool ParseRenderSize(const std::string& text, int* width, int* height, std::string* error);

enum class GrainColoring { kFlat, kSpeed, kDisplacement, kSize };
inline constexpr std::array<std::string_view, 4> kGrainColoringNames = {"flat", "speed",
                                                                        "displacement", "size"};

// A lesson's note: shown while the plate's travel is in [from, to).
struct LessonNote {
  double from = 0.0, to = 0.0;  // m
  std::string text;
  bool operator==(const LessonNote&) const = default;
};

// A playback speed over a span of travel: frames per mm in [from, to).
struct PlaybackSpan {
  double from = 0.0, to = 0.0;  // m
  double frames_per_mm = 0.0;
  bool operator==(const PlaybackSpan&) const = default;
};

struct RenderModel {
  bool enabled = false;
  LayerMask layers = 0;
  int width = 0, height = 0;       // pixels
  double frames_per_mm = 0.0;      // per mm of travel; 0 = frames_per_second
  double frames_per_second = 0.0;  // per s of simulated time
  Colormap colormap = Colormap::kViridis;
  GrainColoring grain_color = GrainColoring::kFlat;
  double arrow_scale = 0.0;  // m drawn per m; 0 = automatic
  bool video = false;
  double video_fps = 0.0;

  // The lesson's ([lesson] table): what the pupils read over the frames and how fast.
  std::string title;                   // "" = the run's own
  std::vector<LessonNote> notes;       // by travel
  std::vector<PlaybackSpan> playback;  // not overlapping, in the file's order
  bool wedge_still = false;
  double still_seconds = 0.0;  // s the video holds the still

  bool Has(Layer layer) const { return (layers & layer) != 0; }
  bool operator==(const RenderModel&) const = default;
};

RenderModel CompileRender(const Scene& scene);

}  // namespace furrow
