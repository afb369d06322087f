#include "app/report_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "app/printf.h"
#include "app/report_claims.h"  // FormatEstimate, PooledRatioOverTanA
#include "engine/errors.h"
#include "engine/units.h"
#include "render/png_io.h"
#include "render/renderer.h"

namespace furrow {
namespace {

// "22.0 ± 3.8°", or "n/a" without a value.
std::string DegreesText(const BinStats& s) {
  return std::isfinite(s.mean) ? FormatEstimate(s.mean, s.se) + "°" : "n/a";
}

std::string CaseName(const ReportCase& c) {
  return Printf("A = %g°, V = %g m/s", c.angle_deg, c.speed);
}

// A curve's mean as a series (x in mm, y times y_factor), its band mean ± SE; bins without
// a value are left out, so that sparse curves (the pile's snapshots) still join up.
ChartSeries CurveSeries(const std::string& label, const EnsembleCurve& curve, double y_factor,
                        bool band) {
  ChartSeries s;
  s.label = label;
  for (size_t k = 0; k < curve.x.size(); ++k) {
    const BinStats& b = curve.stats[k];
    if (!std::isfinite(b.mean)) continue;
    s.x.push_back(1e3 * curve.x[k]);
    s.y.push_back(y_factor * b.mean);
    if (band) {
      const double se = std::isfinite(b.se) ? b.se : 0.0;
      s.band_lo.push_back(y_factor * (b.mean - se));
      s.band_hi.push_back(y_factor * (b.mean + se));
    }
  }
  return s;
}

Chart ForceChart(const std::string& title, const std::string& quantity) {
  Chart c;
  c.title = title;
  c.x_label = "plate displacement x";
  c.x_unit = "mm";
  c.y_label = quantity;
  c.y_unit = "N/m";
  return c;
}

std::string SeedsText(const ReportData& d) {
  int64_t least = -1, most = 0;
  for (const ReportCase& c : d.cases) {
    least = least < 0 ? c.complete : std::min(least, c.complete);
    most = std::max(most, c.complete);
  }
  return least == most ? Printf("%lld seeds per case", static_cast<long long>(most))
                       : Printf("%lld to %lld seeds per case", static_cast<long long>(least),
                                static_cast<long long>(most));
}

// The cases at one level of one axis, sorted along the other.
std::vector<const ReportCase*> CasesAt(const ReportData& d, bool fixed_angle, double level) {
  std::vector<const ReportCase*> out;
  for (const ReportCase& c : d.cases) {
    const double v = fixed_angle ? c.angle_deg : c.speed;
    if (c.complete > 0 && std::fabs(v - level) < 1e-9) out.push_back(&c);
  }
  std::sort(out.begin(), out.end(), [&](const ReportCase* a, const ReportCase* b) {
    return fixed_angle ? a->speed < b->speed : a->angle_deg < b->angle_deg;
  });
  return out;
}

// Fig. 10's grid: angles across (ascending), speeds down (descending, as Table 1).
void CaseGrid(const ReportData& d, std::vector<double>* angles, std::vector<double>* speeds) {
  std::set<double> a, v;
  for (const ReportCase& c : d.cases) {
    if (c.complete == 0) continue;
    a.insert(c.angle_deg);
    v.insert(c.speed);
  }
  angles->assign(a.begin(), a.end());
  speeds->assign(v.rbegin(), v.rend());
}

// The case's wedge model with its mean alpha_r and phi_d (in degrees); nothing when either
// is missing or out of the model's range.
std::optional<WedgeModelParams> CaseWedge(const ReportCase& c, bool need_phi_d, WedgeForm form) {
  if (!c.wedge) return std::nullopt;
  const double repose = c.measures[kMeasureRepose].mean;
  const double phi_d = c.measures[kMeasurePhiD].mean;
  if (!(repose > 0.0 && repose < 90.0)) return std::nullopt;
  if (need_phi_d && !(phi_d >= 0.0 && phi_d < 90.0)) return std::nullopt;
  WedgeModelParams p = *c.wedge;
  p.repose = Radians(repose);
  if (need_phi_d) p.friction_angle = Radians(phi_d);
  p.form = form;
  return p;
}

ChartSeries ModelSeries(const std::string& label, const WedgeModelParams& p, double travel,
                        bool force) {
  ChartSeries s;
  s.label = label;
  try {
    for (const WedgePoint& w : WedgeModelCurve(p, travel, 51)) {
      const double y = force ? w.force : 1e3 * w.h;
      if (!std::isfinite(y)) continue;
      s.x.push_back(1e3 * w.x);
      s.y.push_back(y);
    }
  } catch (const InputError&) {
    s.x.clear();
    s.y.clear();
  }
  return s;
}

}  // namespace

std::optional<FigureSpec> BuildForceFigure(const ReportData& d, bool fixed_angle, double level,
                                           std::string* why_not) {
  const std::vector<const ReportCase*> cases = CasesAt(d, fixed_angle, level);
  const std::string at = fixed_angle ? Printf("A = %g°", level) : Printf("V = %g m/s", level);
  if (cases.empty()) {
    *why_not = "the study has no case at " + at;
    return std::nullopt;
  }
  FigureSpec f;
  f.file = fixed_angle ? "fig5_speed.png" : "fig6_angle.png";
  f.title = fixed_angle ? "Fig. 5: the effect of the speed V on (a) drag and (b) lift, " + at
                        : "Fig. 6: the effect of the angle A on (a) drag and (b) lift, " + at;
  f.caption =
      "Each line is a case's mean over its seeds in each travel bin of study.h5; the "
      "shaded band is one standard error of that mean (" +
      SeedsText(d) + ").";
  f.width = 1800;
  f.height = 760;
  Chart drag = ForceChart("(a) drag", "drag F_d"), lift = ForceChart("(b) lift", "lift F_l");
  for (const ReportCase* c : cases) {
    const std::string label =
        fixed_angle ? Printf("V = %g m/s", c->speed) : Printf("A = %g°", c->angle_deg);
    drag.series.push_back(CurveSeries(label, c->drag, 1.0, true));
    lift.series.push_back(CurveSeries(label, c->lift, 1.0, true));
  }
  f.canvas.columns = 2;
  f.canvas.title = f.title;
  f.canvas.charts = {drag, lift};
  return f;
}

std::optional<FigureSpec> BuildRatioFigure(const ReportData& d, std::string* why_not) {
  std::vector<double> speeds, angles;
  CaseGrid(d, &angles, &speeds);
  if (speeds.empty()) {
    *why_not = "the study has no complete run";
    return std::nullopt;
  }
  FigureSpec f;
  f.file = "fig7_ratio.png";
  f.title = "Fig. 7: F_d against F_l tan A, every case";
  f.width = 1200;
  f.height = 1000;
  Chart c;
  c.x_label = "F_l tan A";
  c.x_unit = "N/m";
  c.y_label = "F_d";
  c.y_unit = "N/m";
  double top = 0.0;
  for (double v : speeds) {
    ChartSeries s;
    s.label = Printf("V = %g m/s", v);
    s.markers = true;
    for (const ReportCase* rc : CasesAt(d, false, v)) {
      const double tan_a = std::tan(Radians(rc->angle_deg));
      const BinStats& drag = rc->measures[kMeasureDrag];
      const BinStats& lift = rc->measures[kMeasureLift];
      if (!std::isfinite(drag.mean) || !std::isfinite(lift.mean)) continue;
      s.x.push_back(lift.mean * tan_a);
      s.y.push_back(drag.mean);
      s.x_err.push_back(std::isfinite(lift.se) ? lift.se * tan_a : 0.0);
      s.y_err.push_back(std::isfinite(drag.se) ? drag.se : 0.0);
      top = std::max({top, lift.mean * tan_a, drag.mean});
    }
    c.series.push_back(std::move(s));
  }
  ChartSeries equal{"F_d = F_l tan A", {0.0, 1.1 * top}, {0.0, 1.1 * top}};
  equal.color = {0.1f, 0.1f, 0.1f, 1.0f};
  equal.dashed = true;
  c.series.push_back(equal);
  const Estimate k = PooledRatioOverTanA(d);
  if (std::isfinite(k.value)) {
    ChartSeries fit{"measured: F_d = " + FormatEstimate(k.value, k.se) + " F_l tan A",
                    {0.0, 1.1 * top},
                    {0.0, 1.1 * top * k.value}};
    fit.color = {0.8f, 0.1f, 0.1f, 1.0f};
    c.series.push_back(fit);
  }
  c.x_min = 0.0;
  c.title = "whole-travel means over seeds, error bars one standard error";
  f.caption =
      "Each dot is a case: its whole-travel mean drag against its mean lift times "
      "tan A, with error bars of one standard error over seeds (" +
      SeedsText(d) +
      "). Dashed: the paper's F_d = F_l tan A. Red: the measured ratio, the "
      "weighted mean of the cases' (drag / lift) / tan A.";
  f.canvas.title = f.title;
  f.canvas.charts = {c};
  return f;
}

std::optional<FigureSpec> BuildPileFigure(const ReportData& d, std::string* why_not) {
  std::vector<double> angles, speeds;
  CaseGrid(d, &angles, &speeds);
  bool any = false;
  FigureSpec f;
  f.file = "fig10a_pile_height.png";
  f.title = "Fig. 10(a): pile-up height h against x, DEM and Eq. (3)";
  f.width = 1800;
  f.height = std::min(2160, 160 + 430 * static_cast<int>(std::max<size_t>(1, speeds.size())));
  for (double v : speeds) {
    for (double a : angles) {
      const ReportCase* c = FindCase(d, a, v);
      Chart chart;
      chart.x_label = "x";
      chart.x_unit = "mm";
      chart.y_label = "h";
      chart.y_unit = "mm";
      if (!c || c->complete == 0) {
        chart.title = Printf("A = %g°, V = %g m/s: not in the study", a, v);
        f.canvas.charts.push_back(chart);
        continue;
      }
      ChartSeries dem = CurveSeries("DEM", c->pile_height, 1e3, false);
      dem.markers = true;
      for (const BinStats& b : c->pile_height.stats) {
        if (std::isfinite(b.mean)) dem.y_err.push_back(std::isfinite(b.se) ? 1e3 * b.se : 0.0);
      }
      any = any || !dem.x.empty();
      chart.series.push_back(dem);
      const BinStats& alpha = c->measures[kMeasureRepose];
      if (const auto p = CaseWedge(*c, false, WedgeForm::kDerived)) {
        chart.series.push_back(ModelSeries("Eq. 3", *p, c->travel, false));
      }
      chart.title = CaseName(*c) + ", α_r = " + DegreesText(alpha);
      f.canvas.charts.push_back(chart);
    }
  }
  if (!any) {
    *why_not = "no run measured the pile (the study needs analysis.pile = true)";
    return std::nullopt;
  }
  f.canvas.columns = std::max<int>(1, static_cast<int>(angles.size()));
  f.canvas.rows = std::max<int>(1, static_cast<int>(speeds.size()));
  f.canvas.title = f.title;
  f.caption =
      "Dots: the pile height measured at the snapshots, mean over seeds with error "
      "bars of one standard error. Line: Eq. (3) with the case's mean angle of repose "
      "α_r (measured over the second half of each run's travel).";
  return f;
}

std::optional<FigureSpec> BuildTotalForceFigure(const ReportData& d, std::string* why_not) {
  std::vector<double> angles, speeds;
  CaseGrid(d, &angles, &speeds);
  if (speeds.empty()) {
    *why_not = "the study has no complete run";
    return std::nullopt;
  }
  FigureSpec f;
  f.file = "fig10b_total_force.png";
  f.title = "Fig. 10(b): total force F against x, DEM and Eq. (6) with the fitted φ_d";
  f.width = 1800;
  f.height = std::min(2160, 160 + 430 * static_cast<int>(speeds.size()));
  for (double v : speeds) {
    for (double a : angles) {
      const ReportCase* c = FindCase(d, a, v);
      Chart chart = ForceChart("", "F");
      chart.x_label = "x";
      if (!c || c->complete == 0) {
        chart.title = Printf("A = %g°, V = %g m/s: not in the study", a, v);
        f.canvas.charts.push_back(chart);
        continue;
      }
      chart.series.push_back(CurveSeries("DEM", c->total_force, 1.0, true));
      const BinStats& phi = c->measures[kMeasurePhiD];
      if (const auto p = CaseWedge(*c, true, WedgeForm::kDerived)) {
        chart.series.push_back(ModelSeries("Eq. 6 (derived)", *p, c->travel, true));
      }
      if (const auto p = CaseWedge(*c, true, WedgeForm::kPrinted)) {
        ChartSeries printed = ModelSeries("as printed", *p, c->travel, true);
        printed.dashed = true;
        chart.series.push_back(printed);
      }
      chart.title = CaseName(*c) + ", φ_d = " + DegreesText(phi);
      f.canvas.charts.push_back(chart);
    }
  }
  f.canvas.columns = std::max<int>(1, static_cast<int>(angles.size()));
  f.canvas.rows = static_cast<int>(speeds.size());
  f.canvas.title = f.title;
  f.caption =
      "Line and band: the total force |(F_d, F_l)| per travel bin, mean over seeds "
      "and one standard error (each run's force log binned as study.h5 bins drag and "
      "lift). Model: Eq. (6) with the case's mean fitted φ_d and mean α_r, in the "
      "derived form (cos θ − μ sin θ) and as printed (cos θ + μ sin θ), both with the "
      "weight S ρ* g.";
  return f;
}

std::vector<ReportFigure> DrawReportFigures(const ReportData& d, const std::string& dir,
                                            std::vector<std::string>* notes) {
  std::vector<FigureSpec> specs;
  auto add = [&](std::optional<FigureSpec> spec, const std::string& name,
                 const std::string& why_not) {
    if (spec) {
      specs.push_back(std::move(*spec));
    } else {
      notes->push_back(name + " is not drawn: " + why_not + ".");
    }
  };
  std::string why;
  add(BuildForceFigure(d, true, 60.0, &why), "Fig. 5", why);
  add(BuildForceFigure(d, false, 0.1, &why), "Fig. 6", why);
  add(BuildRatioFigure(d, &why), "Fig. 7", why);
  add(BuildInertialFigure(d, &why), "Fig. 8", why);
  add(BuildPileFigure(d, &why), "Fig. 10(a)", why);
  add(BuildTotalForceFigure(d, &why), "Fig. 10(b)", why);

  std::vector<ReportFigure> out;
  for (const FigureSpec& spec : specs) {
    std::string error;
    const std::unique_ptr<Renderer> renderer =
        Renderer::Create(spec.width, spec.height, DefaultFontPath(), &error);
    if (!renderer) throw InputError("the renderer cannot start: " + error);
    Image image;
    if (std::string e = renderer->Render(spec.canvas, &image); !e.empty()) {
      notes->push_back(spec.title + " is not drawn: " + e + " (furrow's fault: please report it).");
      continue;
    }
    const std::string path = (std::filesystem::path(dir) / spec.file).string();
    if (std::string e = WritePng(image, path); !e.empty()) throw IoError(e);
    out.push_back({spec.file, spec.title, spec.caption});
  }
  return out;
}

}  // namespace furrow
