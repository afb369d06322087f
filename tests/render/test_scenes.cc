#include "tests/render/test_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace furrow::test {
namespace {

// splitmix64: the same numbers on every platform (std:: distributions are not portable).
struct Rng {
  uint64_t s;
  double Uniform() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (z >> 11) * (1.0 / 9007199254740992.0);
  }
};

constexpr double kWidth = 0.6, kHeight = 0.3, kSurface = 0.2;
constexpr double kPlateX = 0.20, kPlateY = 0.12, kPlateAngle = 60.0 * M_PI / 180.0;
constexpr double kPlateLength = 0.19;

double PileHeight(double x) {
  // A triangular pile ahead of the plate, 35 mm high, sloping down over 120 mm.
  const double front = kPlateX + (kSurface - kPlateY) / std::tan(kPlateAngle);
  if (x < front - 0.01 || x > front + 0.12) return 0.0;
  if (x < front) return 0.035 * (x - (front - 0.01)) / 0.01;
  return 0.035 * (1.0 - (x - front) / 0.12);
}

double SurfaceAt(double x) {
  // Behind the plate the bed is lower: the furrow it left.
  const double behind = x < kPlateX ? -0.015 * std::exp(-(kPlateX - x) / 0.05) : 0.0;
  return kSurface + PileHeight(x) + behind;
}

double DistanceToPlate(double x, double y) {
  const double ux = std::cos(kPlateAngle), uy = std::sin(kPlateAngle);
  double t = (x - kPlateX) * ux + (y - kPlateY) * uy;
  t = std::clamp(t, 0.0, kPlateLength);
  return std::hypot(x - (kPlateX + t * ux), y - (kPlateY + t * uy));
}

// Ahead of the plate (on its pushing side)?
bool Ahead(double x, double y) {
  return (x - kPlateX) * std::sin(kPlateAngle) - (y - kPlateY) * std::cos(kPlateAngle) > 0.0;
}

double Speed(double x, double y) {
  const double d = DistanceToPlate(x, y);
  return (Ahead(x, y) ? 0.1 : 0.03) * std::exp(-d / 0.035);
}

}  // namespace

Frame BedFrame() {
  Frame f;
  f.world = {-0.01, -0.01, kWidth + 0.01, kHeight + 0.01};
  const Rgba wall = {0.2f, 0.2f, 0.22f, 1.0f};
  f.segments.push_back({0.0, 0.0, kWidth, 0.0, 0.004, wall});
  f.segments.push_back({0.0, 0.0, 0.0, kHeight, 0.004, wall});
  f.segments.push_back({kWidth, 0.0, kWidth, kHeight, 0.004, wall});
  f.segments.push_back({kPlateX,
                        kPlateY,
                        kPlateX + kPlateLength * std::cos(kPlateAngle),
                        kPlateY + kPlateLength * std::sin(kPlateAngle),
                        0.004,
                        {0.75f, 0.12f, 0.1f, 1.0f}});
  Rng rng{12345};
  const double pitch = 0.0112, row = pitch * std::sqrt(3.0) / 2.0;
  for (int j = 0;; ++j) {
    const double y = 0.0055 + j * row;
    if (y > kSurface + 0.04) break;
    for (int i = 0;; ++i) {
      double x = 0.0055 + i * pitch + (j % 2 ? 0.5 * pitch : 0.0);
      if (x > kWidth - 0.0055) break;
      const double r = 0.004 + 0.002 * rng.Uniform();
      const double jx = (rng.Uniform() - 0.5) * 0.0012, jy = (rng.Uniform() - 0.5) * 0.0012;
      const double cx = x + jx, cy = y + jy;
      if (cy > SurfaceAt(cx)) continue;
      if (DistanceToPlate(cx, cy) < r + 0.002) continue;
      if (cx - r < 0.002 || cx + r > kWidth - 0.002) continue;
      Circle c;
      c.x = cx;
      c.y = cy;
      c.r = r;
      // Two-tone horizontal strata (every 4 rows), as in the paper's figures.
      c.color = (j / 4) % 2 ? Rgba{0.80f, 0.72f, 0.55f, 1.0f} : Rgba{0.55f, 0.62f, 0.72f, 1.0f};
      f.circles.push_back(c);
    }
  }
  return f;
}

void AddHeader(Frame* f) {
  f->title = "Inclined plate, A = 60\u00b0, V = 0.1 m/s";
  f->texts.push_back({"t = 0.512 s"});
  f->texts.push_back({"x = 51.2 mm"});
  f->texts.push_back({"drag = 123.4 N/m"});
  f->texts.push_back({"lift = 61.7 N/m"});
}

void ColorBySpeed(Frame* f, Colormap map) {
  for (Circle& c : f->circles) c.value = Speed(c.x, c.y);
  f->circle_scale = {map, 0.0, 0.1, false, "speed", "m/s"};
}

void AddDisplacementArrows(Frame* f) {
  for (const Circle& c : f->circles) {
    const double d = DistanceToPlate(c.x, c.y);
    const double m = (Ahead(c.x, c.y) ? 0.012 : 0.004) * std::exp(-d / 0.04);
    // Pushed forward and up ahead of the plate, falling in behind it.
    const double ang = Ahead(c.x, c.y) ? 0.5 : -0.6;
    f->arrows.items.push_back({c.x, c.y, m * std::cos(ang), m * std::sin(ang)});
  }
  f->arrows.scale = 2.0;
  f->arrows.legend_length = 0.01;
}

void AddInertialNumberGrid(Frame* f) {
  ScalarGrid g;
  g.nx = 120;
  g.ny = 60;
  g.x0 = 0.0;
  g.y0 = 0.0;
  g.cell_w = kWidth / g.nx;
  g.cell_h = kHeight / g.ny;
  g.values.resize(g.nx * g.ny);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x0 + (i + 0.5) * g.cell_w, y = g.y0 + (j + 0.5) * g.cell_h;
      double v = kNoValue;
      if (y <= SurfaceAt(x) && DistanceToPlate(x, y) > 0.003) {
        const double d = DistanceToPlate(x, y);
        v = std::pow(10.0, -5.0 + 4.5 * std::exp(-d / (Ahead(x, y) ? 0.05 : 0.025)));
      }
      g.values[j * g.nx + i] = v;
    }
  }
  g.scale = {Colormap::kMagma, 1e-5, 1.0, true, "inertial number I", ""};
  g.contour_level = 1e-3;
  g.contour_label = "I = 10\u207b\u00b3";
  f->grid = g;
}

void AddVerticalVelocityGrid(Frame* f) {
  ScalarGrid g;
  g.nx = 150;
  g.ny = 75;
  g.cell_w = kWidth / g.nx;
  g.cell_h = kHeight / g.ny;
  g.values.resize(g.nx * g.ny);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double x = (i + 0.5) * g.cell_w, y = (j + 0.5) * g.cell_h;
      double v = kNoValue;
      if (y <= SurfaceAt(x)) {
        const double s = Speed(x, y);
        v = Ahead(x, y) ? 0.6 * s : -0.8 * s;
      }
      g.values[j * g.nx + i] = v;
    }
  }
  g.scale = {Colormap::kDiverging, -0.06, 0.06, false, "vertical velocity", "m/s"};
  f->grid = g;
}

void AddOverlayLines(Frame* f) {
  Polyline band;
  const double theta = 32.0 * M_PI / 180.0;
  band.points = {{kPlateX, kPlateY}};
  for (double s = 0.01; s <= 0.2; s += 0.01) {
    const double x = kPlateX + s * std::cos(theta), y = kPlateY + s * std::sin(theta);
    band.points.push_back({x, y});
    if (y >= SurfaceAt(x)) break;
  }
  band.color = {0.1f, 0.75f, 0.95f, 1.0f};
  band.width_px = 3.0;
  band.dashed = true;
  band.label = "shear band, \u03b8 = 32\u00b0";
  f->polylines.push_back(band);

  Polyline pile;
  const double front = kPlateX + (kSurface - kPlateY) / std::tan(kPlateAngle);
  for (double x = front; x <= front + 0.13; x += 0.005) pile.points.push_back({x, SurfaceAt(x)});
  pile.color = {0.95f, 0.55f, 0.0f, 1.0f};
  pile.width_px = 3.0;
  pile.label = "pile surface";
  f->polylines.push_back(pile);
}

void AddForceChart(Frame* f, ChartPlacement placement) {
  Chart c;
  ChartSeries drag{"drag", {}, {}}, lift{"lift", {}, {}};
  for (int k = 0; k <= 200; ++k) {
    const double x = 0.5 * k;  // mm
    const double wiggle = 6.0 * std::sin(0.9 * x) + 4.0 * std::sin(2.3 * x + 1.0);
    drag.x.push_back(x);
    drag.y.push_back(118.0 * (1.0 - std::exp(-x / 14.0)) + wiggle);
    lift.x.push_back(x);
    lift.y.push_back(64.0 * (1.0 - std::exp(-x / 18.0)) + 0.6 * wiggle - 4.0);
  }
  c.series = {drag, lift};
  c.x_label = "plate displacement x";
  c.x_unit = "mm";
  c.y_label = "force";
  c.y_unit = "N/m";
  c.placement = placement;
  f->chart = c;
}

void AddWedgePolygon(Frame* f) {
  const double top_y = kSurface + 0.035;
  const double top_x = kPlateX + (top_y - kPlateY) / std::tan(kPlateAngle);
  Polygon wedge;
  wedge.points = {{kPlateX, kPlateY}, {top_x + 0.035 / std::tan(0.5), kSurface}, {top_x, top_y}};
  wedge.label = "wedge model";
  f->polygons.push_back(wedge);
}

Canvas GoldenCanvas() {
  Canvas c;
  c.columns = 3;
  c.rows = 1;
  c.title = "Three plates side by side";
  c.texts.push_back({"plate travel x = 51.2 mm"});
  c.notes = {"The wedge forms ahead of the plate"};
  c.note_lines = 1;
  const char* captions[] = {"A = 30\u00b0", "A = 45\u00b0", "A = 60\u00b0"};
  for (int i = 0; i < 3; ++i) {
    Frame f = BedFrame();
    ColorBySpeed(&f, Colormap::kViridis);
    f.title = captions[i];
    f.texts.push_back({"drag = " + std::to_string(40 + 40 * i) + " N/m"});
    if (i == 1) AddDisplacementArrows(&f);
    if (i == 2) {
      AddWedgePolygon(&f);
      AddOverlayLines(&f);
    }
    c.panels.push_back(f);
  }
  Chart chart;
  const Rgba colors[] = {
      {0.0f, 0.447f, 0.698f, 1.0f}, {0.835f, 0.369f, 0.0f, 1.0f}, {0.0f, 0.62f, 0.451f, 1.0f}};
  for (int i = 0; i < 3; ++i) {
    ChartSeries drag{captions[i], {}, {}, colors[i], false};
    ChartSeries lift{"", {}, {}, colors[i], true};
    for (int k = 0; k <= 100; ++k) {
      const double x = 0.5 * k;
      drag.x.push_back(x);
      drag.y.push_back((40 + 40 * i) * (1.0 - std::exp(-x / 14.0)) + 3.0 * std::sin(0.9 * x));
      lift.x.push_back(x);
      lift.y.push_back((60 - 15 * i) * (1.0 - std::exp(-x / 18.0)));
    }
    chart.series.push_back(drag);
    chart.series.push_back(lift);
  }
  chart.x_label = "plate displacement x";
  chart.x_unit = "mm";
  chart.y_label = "drag (solid), lift (dashed)";
  chart.y_unit = "N/m";
  chart.x_min = 0.0;
  chart.x_max = 100.0;
  chart.y_max = 150.0;
  c.chart = chart;
  return c;
}

Frame GoldenScene(const std::string& name) {
  Frame f = BedFrame();
  if (name == "flat_grains") {
    AddHeader(&f);
  } else if (name == "viridis_speed") {
    AddHeader(&f);
    ColorBySpeed(&f, Colormap::kViridis);
  } else if (name == "arrows_magma") {
    f.title = "Displacement since the plate started";
    ColorBySpeed(&f, Colormap::kMagma);
    f.circle_alpha = 0.55;
    AddDisplacementArrows(&f);
  } else if (name == "grid_log_magma") {
    f.title = "Inertial number";
    AddInertialNumberGrid(&f);
    f.circle_alpha = 0.3;
    for (Circle& c : f.circles) c.color = {1.0f, 1.0f, 1.0f, 1.0f};
    AddOverlayLines(&f);
  } else if (name == "diverging_grid") {
    f.title = "Vertical velocity (grid only, smoothed)";
    f.circles.clear();
    AddVerticalVelocityGrid(&f);
    f.grid->smooth = true;
    AddOverlayLines(&f);
  } else if (name == "chart_16x9" || name == "layout_4x3") {
    AddHeader(&f);
    ColorBySpeed(&f, Colormap::kCividis);
    AddOverlayLines(&f);
    AddForceChart(&f, ChartPlacement::kAuto);
  } else {
    throw std::invalid_argument("unknown scene " + name);
  }
  return f;
}

}  // namespace furrow::test
