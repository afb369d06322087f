#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace furrow {
namespace {

// The sequential maps are matplotlib's 256-entry tables (viridis and magma: van der Walt & Smith,
// CC0; cividis: Nunez, Anderton & Renslow 2018), taken every 8th entry plus the last (33 knots)
// and interpolated linearly: within ~1/255 of the original entries between the knots (tests).
constexpr int kKnots = 33;
using Table = std::array<std::array<float, 3>, kKnots>;

constexpr Table kViridis = {{
    {0.267004f, 0.004874f, 0.329415f}, {0.277018f, 0.050344f, 0.375715f},
    {0.282327f, 0.094955f, 0.417331f}, {0.282884f, 0.135920f, 0.453427f},
    {0.278826f, 0.175490f, 0.483397f}, {0.270595f, 0.214069f, 0.507052f},
    {0.258965f, 0.251537f, 0.524736f}, {0.244972f, 0.287675f, 0.537260f},
    {0.229739f, 0.322361f, 0.545706f}, {0.214298f, 0.355619f, 0.551184f},
    {0.199430f, 0.387607f, 0.554642f}, {0.185556f, 0.418570f, 0.556753f},
    {0.172719f, 0.448791f, 0.557885f}, {0.160665f, 0.478540f, 0.558115f},
    {0.149039f, 0.508051f, 0.557250f}, {0.137770f, 0.537492f, 0.554906f},
    {0.127568f, 0.566949f, 0.550556f}, {0.120565f, 0.596422f, 0.543611f},
    {0.120638f, 0.625828f, 0.533488f}, {0.132268f, 0.655014f, 0.519661f},
    {0.157851f, 0.683765f, 0.501686f}, {0.196571f, 0.711827f, 0.479221f},
    {0.246070f, 0.738910f, 0.452024f}, {0.304148f, 0.764704f, 0.419943f},
    {0.369214f, 0.788888f, 0.382914f}, {0.440137f, 0.811138f, 0.340967f},
    {0.515992f, 0.831158f, 0.294279f}, {0.595839f, 0.848717f, 0.243329f},
    {0.678489f, 0.863742f, 0.189503f}, {0.762373f, 0.876424f, 0.137064f},
    {0.845561f, 0.887322f, 0.099702f}, {0.926106f, 0.897330f, 0.104071f},
    {0.993248f, 0.906157f, 0.143936f},
}};

constexpr Table kMagma = {{
    {0.001462f, 0.000466f, 0.013866f}, {0.013708f, 0.011771f, 0.068667f},
    {0.039608f, 0.031090f, 0.133515f}, {0.074257f, 0.052017f, 0.202660f},
    {0.113094f, 0.065492f, 0.276784f}, {0.159018f, 0.068354f, 0.352688f},
    {0.211718f, 0.061992f, 0.418647f}, {0.265447f, 0.060237f, 0.461840f},
    {0.316654f, 0.071690f, 0.485380f}, {0.366012f, 0.090314f, 0.497960f},
    {0.414709f, 0.110431f, 0.504662f}, {0.463508f, 0.129893f, 0.507652f},
    {0.512831f, 0.148179f, 0.507648f}, {0.562866f, 0.165368f, 0.504692f},
    {0.613617f, 0.181811f, 0.498536f}, {0.664915f, 0.198075f, 0.488836f},
    {0.716387f, 0.214982f, 0.475290f}, {0.767398f, 0.233705f, 0.457755f},
    {0.816914f, 0.255895f, 0.436461f}, {0.863320f, 0.283729f, 0.412403f},
    {0.904281f, 0.319610f, 0.388137f}, {0.937221f, 0.364929f, 0.368567f},
    {0.960949f, 0.418323f, 0.359630f}, {0.976690f, 0.476226f, 0.364466f},
    {0.986700f, 0.535582f, 0.382210f}, {0.992785f, 0.594891f, 0.410283f},
    {0.996096f, 0.653659f, 0.446213f}, {0.997325f, 0.711848f, 0.488154f},
    {0.996898f, 0.769591f, 0.534892f}, {0.995131f, 0.827052f, 0.585701f},
    {0.992440f, 0.884330f, 0.640099f}, {0.989434f, 0.941470f, 0.697519f},
    {0.987053f, 0.991438f, 0.749504f},
}};

constexpr Table kCividis = {{
    {0.000000f, 0.135112f, 0.304751f}, {0.000000f, 0.157932f, 0.357521f},
    {0.000000f, 0.178802f, 0.414764f}, {0.017852f, 0.198528f, 0.441248f},
    {0.103401f, 0.220406f, 0.435790f}, {0.154261f, 0.242475f, 0.430120f},
    {0.195057f, 0.264372f, 0.425924f}, {0.230871f, 0.286134f, 0.423498f},
    {0.263738f, 0.307831f, 0.422789f}, {0.294669f, 0.329531f, 0.423716f},
    {0.324250f, 0.351289f, 0.426250f}, {0.352892f, 0.373153f, 0.430226f},
    {0.380830f, 0.395164f, 0.435653f}, {0.408226f, 0.417357f, 0.442570f},
    {0.435168f, 0.439763f, 0.451134f}, {0.461616f, 0.462405f, 0.461969f},
    {0.488697f, 0.485318f, 0.471008f}, {0.517920f, 0.508454f, 0.472707f},
    {0.547840f, 0.531895f, 0.471704f}, {0.578236f, 0.555673f, 0.468724f},
    {0.609105f, 0.579816f, 0.463638f}, {0.640352f, 0.604354f, 0.456791f},
    {0.671991f, 0.629316f, 0.448018f}, {0.704037f, 0.654731f, 0.437147f},
    {0.736488f, 0.680629f, 0.424028f}, {0.769353f, 0.707035f, 0.408516f},
    {0.802667f, 0.733978f, 0.390153f}, {0.836429f, 0.761483f, 0.368747f},
    {0.870717f, 0.789572f, 0.343333f}, {0.905589f, 0.818257f, 0.312889f},
    {0.941147f, 0.847530f, 0.275815f}, {0.977780f, 0.877281f, 0.227954f},
    {0.995737f, 0.909344f, 0.217772f},
}};

// --- Moreland's diverging map ("Diverging Color Maps for Scientific Visualization", 2009):
// interpolate in Msh (polar CIELAB) between a blue and a red through an unsaturated white.
struct Msh {
  double m, s, h;
};

double ToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double ToSrgb(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

constexpr double kWhite[3] = {0.95047, 1.0, 1.08883};  // D65

double LabF(double t) {
  const double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}
double LabFInv(double t) {
  const double d = 6.0 / 29.0;
  return t > d ? t * t * t : 3.0 * d * d * (t - 4.0 / 29.0);
}

Msh RgbToMsh(double r, double g, double b) {
  const double lr = ToLinear(r), lg = ToLinear(g), lb = ToLinear(b);
  const double x = 0.4124 * lr + 0.3576 * lg + 0.1805 * lb;
  const double y = 0.2126 * lr + 0.7152 * lg + 0.0722 * lb;
  const double z = 0.0193 * lr + 0.1192 * lg + 0.9505 * lb;
  const double fx = LabF(x / kWhite[0]), fy = LabF(y / kWhite[1]), fz = LabF(z / kWhite[2]);
  const double l = 116.0 * fy - 16.0, a = 500.0 * (fx - fy), bb = 200.0 * (fy - fz);
  const double m = std::sqrt(l * l + a * a + bb * bb);
  return {m, std::acos(l / m), std::atan2(bb, a)};
}

std::array<double, 3> MshToRgb(const Msh& c) {
  const double l = c.m * std::cos(c.s);
  const double a = c.m * std::sin(c.s) * std::cos(c.h);
  const double bb = c.m * std::sin(c.s) * std::sin(c.h);
  const double fy = (l + 16.0) / 116.0, fx = fy + a / 500.0, fz = fy - bb / 200.0;
  const double x = kWhite[0] * LabFInv(fx), y = kWhite[1] * LabFInv(fy),
               z = kWhite[2] * LabFInv(fz);
  const double lr = 3.2406 * x - 1.5372 * y - 0.4986 * z;
  const double lg = -0.9689 * x + 1.8758 * y + 0.0415 * z;
  const double lb = 0.0557 * x - 0.2040 * y + 1.0570 * z;
  return {std::clamp(ToSrgb(lr), 0.0, 1.0), std::clamp(ToSrgb(lg), 0.0, 1.0),
          std::clamp(ToSrgb(lb), 0.0, 1.0)};
}

double AdjustHue(const Msh& saturated, double m_unsaturated) {
  if (saturated.m >= m_unsaturated) return saturated.h;
  const double spin = saturated.s *
                      std::sqrt(m_unsaturated * m_unsaturated - saturated.m * saturated.m) /
                      (saturated.m * std::sin(saturated.s));
  return saturated.h > -M_PI / 3.0 ? saturated.h + spin : saturated.h - spin;
}

std::array<double, 3> CoolWarm(double t) {
  Msh c1 = RgbToMsh(59 / 255.0, 76 / 255.0, 192 / 255.0);
  Msh c2 = RgbToMsh(180 / 255.0, 4 / 255.0, 38 / 255.0);
  // The ends differ in hue by more than pi/3: pass through white of the larger magnitude.
  const double m_mid = std::max({c1.m, c2.m, 88.0});
  if (t < 0.5) {
    c2 = {m_mid, 0.0, 0.0};
    t = 2.0 * t;
  } else {
    c1 = {m_mid, 0.0, 0.0};
    t = 2.0 * t - 1.0;
  }
  if (c1.s < 0.05 && c2.s > 0.05) c1.h = AdjustHue(c2, c1.m);
  if (c2.s < 0.05 && c1.s > 0.05) c2.h = AdjustHue(c1, c2.m);
  const Msh mid = {(1 - t) * c1.m + t * c2.m, (1 - t) * c1.s + t * c2.s,
                   (1 - t) * c1.h + t * c2.h};
  return MshToRgb(mid);
}

// The cool-warm map costs a few pow() per call: tabulate it once at 256 entries.
const std::array<std::array<float, 3>, 256>& CoolWarmTable() {
  static const auto table = [] {
    std::array<std::array<float, 3>, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const auto c = CoolWarm(i / 255.0);
      t[i] = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
    }
    return t;
  }();
  return table;
}

// Knot k of a sequential table is entry min(8k, 255) of the 256-entry original; t in [0, 1]
// addresses the original's entries as t * 255, as matplotlib's ListedColormap does.
Rgba InterpolateKnots(const Table& table, double t) {
  const double index = t * 255.0;
  const int k = std::min(static_cast<int>(index / 8.0), kKnots - 2);
  const double lo = 8.0 * k, hi = std::min(8.0 * k + 8.0, 255.0);
  const float f = static_cast<float>((index - lo) / (hi - lo));
  const auto& a = table[k];
  const auto& b = table[k + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), 1.0f};
}

Rgba InterpolateUniform(const std::array<std::array<float, 3>, 256>& table, double t) {
  const double x = t * 255.0;
  const int i = std::min(static_cast<int>(x), 254);
  const float f = static_cast<float>(x - i);
  const auto& a = table[i];
  const auto& b = table[i + 1];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), 1.0f};
}

}  // namespace

Rgba MapColor(Colormap map, double t) {
  if (!(t >= 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  switch (map) {
    case Colormap::kViridis: return InterpolateKnots(kViridis, t);
    case Colormap::kMagma: return InterpolateKnots(kMagma, t);
    case Colormap::kCividis: return InterpolateKnots(kCividis, t);
    case Colormap::kDiverging: return InterpolateUniform(CoolWarmTable(), t);
  }
  return InterpolateKnots(kViridis, t);
}

bool ParseColormap(const std::string& name, Colormap* map) {
  if (name == "viridis") *map = Colormap::kViridis;
  else if (name == "magma") *map = Colormap::kMagma;
  else if (name == "cividis") *map = Colormap::kCividis;
  else if (name == "diverging" || name == "coolwarm") *map = Colormap::kDiverging;
  else return false;
  return true;
}

const char* ColormapName(Colormap map) {
  switch (map) {
    case Colormap::kViridis: return "viridis";
    case Colormap::kMagma: return "magma";
    case Colormap::kCividis: return "cividis";
    case Colormap::kDiverging: return "diverging";
  }
  return "viridis";
}

double ScalePosition(const ColorScale& scale, double value) {
  if (std::isnan(value)) return value;
  double t;
  if (scale.log) {
    if (value <= 0.0 || scale.min <= 0.0) return 0.0;
    t = (std::log10(value) - std::log10(scale.min)) /
        (std::log10(scale.max) - std::log10(scale.min));
  } else {
    t = (value - scale.min) / (scale.max - scale.min);
  }
  if (!(t >= 0.0)) return 0.0;
  return std::min(t, 1.0);
}

}  // namespace furrow
