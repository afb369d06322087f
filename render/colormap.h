// Perceptual colour maps and the scale that maps a quantity onto one.
#pragma once

#include <string>

namespace furrow {

// sRGB colour with straight (not premultiplied) alpha, components in [0, 1].
struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
};

enum class Colormap {
  kViridis,    // sequential (matplotlib's default)
  kMagma,      // sequential, dark to light through purple
  kCividis,    // sequential, readable with colour-vision deficiency
  kDiverging,  // Moreland's cool-warm, for signed values around a centre
};

// t in [0, 1] (clamped; NaN maps to the low end) -> opaque sRGB colour.
Rgba MapColor(Colormap map, double t);

// "viridis", "magma", "cividis", "diverging" (also "coolwarm"); false if unknown.
bool ParseColormap(const std::string& name, Colormap* map);
const char* ColormapName(Colormap map);

// How values of one quantity become colours, and what its colour bar says.
struct ColorScale {
  Colormap map = Colormap::kViridis;
  double min = 0.0;  // value at the low end of the map; min >= max means "from the data"
  double max = 0.0;
  bool log = false;  // map log10(value); values <= 0 are below the range
  std::string label;  // e.g. "inertial number I"
  std::string unit;   // e.g. "m/s"; empty for dimensionless
};

// Position of `value` along the scale in [0, 1] (clamped); NaN for a NaN value.
double ScalePosition(const ColorScale& scale, double value);

}  // namespace furrow
