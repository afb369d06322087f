#include "app/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "app/printf.h"
#include "engine/errors.h"

namespace furrow {

namespace {

bool Finite(double v) { return std::isfinite(v); }

// Quadrature of two independent standard errors.
double Combined(double a, double b) { return std::sqrt(a * a + b * b); }

// A curve over the travel as one value: the mean of its bins with the mean of their standard
// errors (a bound: the bins of one run move together), and one run's sd in a bin (se sqrt(n)),
// mean over the bins.
struct CurveSummary {
  BinStats mean;
  double bin_sd = kTradeoffNone;
};

CurveSummary Summarise(const EnsembleCurve& curve) {
  CurveSummary out;
  double sum = 0.0, se = 0.0, sd = 0.0;
  int n = 0, with_sd = 0;
  for (const BinStats& b : curve.stats) {
    if (Finite(b.mean)) sum += b.mean, se += b.se, ++n;
    if (Finite(b.se) && b.n > 1) sd += b.se * std::sqrt(double(b.n)), ++with_sd;
  }
  if (n > 0) out.mean = {sum / n, se / n, n};
  if (with_sd > 0) out.bin_sd = sd / with_sd;
  return out;
}

// A curve's error: the case's bins against the reference's, relative to the reference's
// mean over the travel. Bins missing on either side are skipped.
TradeoffError CurveError(const EnsembleCurve& c, const EnsembleCurve& r, bool whole_from_bins) {
  TradeoffError e;
  const double scale = std::fabs(Summarise(r).mean.mean);
  if (!(scale > 0.0)) return e;
  double sum = 0.0, se_sum = 0.0;
  int used = 0;
  for (size_t k = 0; k < std::min(c.stats.size(), r.stats.size()); ++k) {
    const BinStats& a = c.stats[k];
    const BinStats& b = r.stats[k];
    if (!Finite(a.mean) || !Finite(b.mean)) continue;
    const double d = (a.mean - b.mean) / scale;
    const double se = Combined(a.se, b.se) / scale;
    sum += d;
    se_sum += se;
    ++used;
    if (!Finite(e.worst) || std::fabs(d) > std::fabs(e.worst)) {
      e.worst = d;
      e.worst_se = se;
      e.worst_x = k < c.x.size() ? c.x[k] : kTradeoffNone;
    }
  }
  if (whole_from_bins && used > 0) {
    // The bins of one run move together, so their errors are not independent: the mean of
    // their standard errors bounds the mean's from above (fully correlated bins).
    e.mean = sum / used;
    e.mean_se = se_sum / used;
  }
  return e;
}

// A whole-travel (per-run) measure: relative to the reference's value, or in points.
void MeasureError(const BinStats& c, const BinStats& r, bool points, TradeoffError* e) {
  if (!Finite(c.mean) || !Finite(r.mean)) return;
  const double scale = points ? 1.0 : std::fabs(r.mean);
  if (!(scale > 0.0)) return;
  e->mean = (c.mean - r.mean) / scale;
  e->mean_se = Combined(c.se, r.se) / scale;
}

bool Has(const BinStats& b) { return Finite(b.mean); }
bool Has(const EnsembleCurve& c) {
  return std::any_of(c.stats.begin(), c.stats.end(),
                     [](const BinStats& b) { return Finite(b.mean); });
}

std::string Percent(double v) { return Finite(v) ? Printf("%+.1f", 100.0 * v) : "—"; }
std::string Magnitude(double v) { return Finite(v) ? Printf("%.1f", 100.0 * std::fabs(v)) : "—"; }
std::string Ratio(double v) { return Finite(v) ? Printf("%.3g", v) : "—"; }

// "+2.8 % ± 1.9 %" (points: "pt"), or "—".
std::string ErrorText(double mean, double se, bool points) {
  if (!Finite(mean)) return "—";
  const char* unit = points ? " pt" : " %";
  return Percent(mean) + unit + " ± " + (Finite(se) ? Printf("%.1f", 100.0 * se) : "?") + unit;
}

// The reference's own value: "35.6 ± 0.9 N/m", a share "21.2 % ± 1.1 %", or "—".
std::string ValueText(const BinStats& v, const TradeoffQuantity& q) {
  if (!Finite(v.mean)) return "—";
  if (q.points) return Printf("%.1f %% ± %.1f %%", 100.0 * v.mean, 100.0 * v.se);
  const std::string unit = q.unit.empty() ? "" : " " + q.unit;
  return Printf("%.3g ± %.2g", v.mean, v.se) + unit;
}

// "9.6 % (se 5.6 %)": a worst window's |error| and its standard error, or "—".
std::string WorstText(const TradeoffError& e) {
  if (!Finite(e.worst)) return "—";
  return Magnitude(e.worst) + Printf(" %% (se %.1f %%)", 100.0 * e.worst_se);
}

// A Markdown table cell after the ones already in *md.
void Cell(std::string* md, const std::string& text) { md->append(" ").append(text).append(" |"); }

// Whether a mean error is resolved: more than two standard errors from zero.
std::string Verdict(const TradeoffError& e) {
  if (!Finite(e.mean) || !Finite(e.mean_se)) return "";
  return std::fabs(e.mean) > 2.0 * e.mean_se ? " **systematic**" : "";
}

}  // namespace

TradeoffStudy CompareWithReference(const ReportData& data, const StudyIndex& index,
                                   const std::vector<TradeoffCost>& costs,
                                   const std::vector<int>& grains) {
  const StudyPlan& plan = index.plan;
  if (plan.axes.empty()) {
    throw InputError(data.study_dir + ": the study has no axis, so no knob to compare");
  }
  TradeoffStudy out;
  out.name = plan.name;
  out.knob = plan.axes.back();
  const size_t knob = plan.axes.size() - 1;

  // The quantities the study holds: those its first case has.
  const ReportCase* first = data.cases.empty() ? nullptr : &data.cases.front();
  struct Source {
    TradeoffQuantity q;
    const EnsembleCurve ReportCase::*curve;
    int measure;  // -1 = none: the whole travel from the curve's bins
  };
  const std::vector<Source> sources = {
      {{"drag", false, "N/m", true}, &ReportCase::drag, kMeasureDrag},
      {{"lift", false, "N/m", true}, &ReportCase::lift, kMeasureLift},
      {{"pile height", false, "m", true}, &ReportCase::pile_height, -1},
      {{"phi_d", false, "deg"}, nullptr, kMeasurePhiD},
      // The census of the inertial number (the paper's Fig. 8) is taken at x = 6 d.
      {{"bed share I < 1e-3", true, "", false, "x = 6 d"}, nullptr, kMeasureBedBelow},
      {{"far-bed share I < 1e-3", true, "", false, "x = 6 d"}, nullptr, kMeasureFarBelow},
      {{"near-plate median I", false, "", false, "x = 6 d"}, nullptr, kMeasureNearI},
      {{"quasi-static from", false, "d", false, "x = 6 d"}, nullptr, kMeasureQuasiFrom},
  };
  std::vector<const Source*> used;
  for (const Source& s : sources) {
    if (!first) break;
    const bool has = (s.curve && Has(first->*s.curve)) ||
                     (s.measure >= 0 && Has(first->measures[size_t(s.measure)]));
    if (has) {
      used.push_back(&s);
      out.quantities.push_back(s.q);
    }
  }

  // The reference of each case: the first knob value at the same other values.
  auto others = [&](const StudyCase& c) {
    return std::vector<std::string>(c.values.begin(), c.values.begin() + long(knob));
  };
  std::map<std::vector<std::string>, size_t> reference_of;
  for (size_t i = 0; i < plan.cases.size(); ++i) {
    reference_of.emplace(others(plan.cases[i]), i);  // the first case wins
  }
  for (size_t i = 0; i < plan.cases.size(); ++i) {
    const StudyCase& sc = plan.cases[i];
    const size_t ri = reference_of.at(others(sc));
    TradeoffRow row;
    row.value = sc.values[knob];
    for (size_t a = 0; a < knob; ++a) {
      row.context += (row.context.empty() ? "" : " ") + plan.axes[a] + "=" + sc.values[a];
    }
    row.reference = ri == i;
    row.cost = i < costs.size() ? costs[i] : TradeoffCost{};
    row.grains = i < grains.size() ? grains[i] : 0;
    row.seeds = row.cost.runs;
    const TradeoffCost ref_cost = ri < costs.size() ? costs[ri] : TradeoffCost{};
    row.cost_ratio = row.cost.wall_s / ref_cost.wall_s;
    row.cost_ratio_se = row.cost_ratio * Combined(row.cost.wall_se / row.cost.wall_s,
                                                  ref_cost.wall_se / ref_cost.wall_s);
    if (row.reference) row.cost_ratio_se = 0.0;  // a ratio to itself
    row.grain_steps_ratio = row.cost.grain_steps / ref_cost.grain_steps;
    const ReportCase* c = i < data.cases.size() ? &data.cases[i] : nullptr;
    const ReportCase* r = ri < data.cases.size() ? &data.cases[ri] : nullptr;
    for (const Source* s : used) {
      TradeoffError e;
      if (c && r) {
        if (s->curve) e = CurveError(c->*(s->curve), r->*(s->curve), s->measure < 0);
        if (s->measure >= 0) {
          MeasureError(c->measures[size_t(s->measure)], r->measures[size_t(s->measure)],
                       s->q.points, &e);
        }
      }
      row.errors.push_back(e);
      const CurveSummary curve = c && s->curve ? Summarise(c->*(s->curve)) : CurveSummary{};
      row.values.push_back(c && s->measure >= 0 ? c->measures[size_t(s->measure)] : curve.mean);
      row.window_sd.push_back(curve.bin_sd);
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

int QuantityIndex(const TradeoffStudy& study, std::string_view name) {
  for (size_t k = 0; k < study.quantities.size(); ++k) {
    if (study.quantities[k].name == name) return int(k);
  }
  return -1;
}

std::vector<size_t> ParetoFront(const std::vector<std::pair<double, double>>& points) {
  std::vector<size_t> order;
  for (size_t i = 0; i < points.size(); ++i) {
    if (Finite(points[i].first) && Finite(points[i].second)) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return points[a] < points[b];  // by cost, then by error
  });
  std::vector<size_t> front;
  double best = INFINITY;
  for (size_t i : order) {
    // Sorted by cost: a point is on the front when nothing cheaper (or as cheap and listed
    // first) has an error as small.
    if (points[i].second < best) {
      front.push_back(i);
      best = points[i].second;
    }
  }
  return front;
}

std::string TradeoffMarkdown(const std::vector<TradeoffStudy>& studies) {
  std::string md;
  for (const TradeoffStudy& s : studies) {
    md += "### " + s.name + ": " + s.knob + "\n\n";
    md += "| " + s.knob + " |";
    const bool context = std::any_of(s.rows.begin(), s.rows.end(),
                                     [](const TradeoffRow& r) { return !r.context.empty(); });
    if (context) md += " case |";
    md += " seeds | grains | steps | wall s / run | cost vs ref | grain-steps vs ref |";
    for (const TradeoffQuantity& q : s.quantities) {
      md += " " + q.name + ": " + q.over + " |";
      if (q.windows) md += " " + q.name + ": worst window |";
    }
    md += "\n|";
    const size_t columns = 7 + (context ? 1 : 0);
    for (size_t k = 0; k < columns; ++k) md += "---|";
    for (const TradeoffQuantity& q : s.quantities) {
      md += q.windows ? "---|---|" : "---|";
    }
    md += "\n";
    for (const TradeoffRow& r : s.rows) {
      md += "| " + r.value + (r.reference ? " (ref)" : "") + " |";
      if (context) md += " " + r.context + " |";
      md += Printf(" %d | %d | %.0f | %.3g ± %.2g | %s ± %s | %s |", r.seeds, r.grains,
                   r.cost.steps, r.cost.wall_s, r.cost.wall_se, Ratio(r.cost_ratio).c_str(),
                   Ratio(r.cost_ratio_se).c_str(), Ratio(r.grain_steps_ratio).c_str());
      for (size_t k = 0; k < s.quantities.size(); ++k) {
        const TradeoffError& e = r.errors[k];
        const bool points = s.quantities[k].points;
        const bool curve = s.quantities[k].windows;
        if (r.reference) {
          Cell(&md, "ref: " + ValueText(r.values[k], s.quantities[k]));
          if (curve) Cell(&md, "ref");
          continue;
        }
        Cell(&md, ErrorText(e.mean, e.mean_se, points) + Verdict(e));
        if (curve) Cell(&md, WorstText(e));
      }
      md += "\n";
    }
    md += "\n";
  }
  // The ensemble size: what one seed scatters, from each reference's own standard errors
  // (sd = se sqrt(n)), and the standard error n seeds give, sd / sqrt(n), against the cost n.
  md +=
      "### The ensemble size\n\n"
      "One run's scatter (sd over the seeds) of its whole-travel drag and of a window's, from "
      "each reference's ensemble, and the standard error of an ensemble of n seeds, "
      "sd / sqrt(n), relative to the reference's mean force. The cost is n runs.\n\n"
      "| study | case | seeds | one run's sd: drag, whole travel | one run's sd: drag, a "
      "window (mean) | se at 1 / 5 / 10 / 20 / 50 seeds: whole travel | the same: a window |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const TradeoffStudy& s : studies) {
    const int drag = QuantityIndex(s, "drag");
    if (drag < 0) continue;
    const size_t k = size_t(drag);
    for (const TradeoffRow& r : s.rows) {
      if (!r.reference || !Finite(r.values[k].mean) || r.values[k].n < 2) continue;
      const double level = std::fabs(r.values[k].mean);
      const double sd_whole = r.values[k].se * std::sqrt(double(r.values[k].n)) / level;
      const double sd_window = r.window_sd[k] / level;
      auto series = [](double sd) {
        std::string out;
        for (int n : {1, 5, 10, 20, 50}) {
          out += (out.empty() ? "" : " / ") + Printf("%.1f", 100.0 * sd / std::sqrt(double(n)));
        }
        return out + " %";
      };
      md += "| " + s.name + " | " + (r.context.empty() ? "—" : r.context) + " | " +
            std::to_string(r.values[k].n) + " | " + Printf("%.1f %%", 100.0 * sd_whole) + " | " +
            Printf("%.1f %%", 100.0 * sd_window) + " | " + series(sd_whole) + " | " +
            series(sd_window) + " |\n";
    }
  }
  md += "\n";
  // The presets: their speed-up and error, as the scene key's documentation quotes them.
  for (const TradeoffStudy& s : studies) {
    if (s.knob != "quality") continue;
    md += "### The presets\n\n";
    md +=
        "| quality | case | speed-up (wall time) | grain-steps | drag: whole travel | "
        "drag: worst window | lift: whole travel | lift: worst window |\n"
        "|---|---|---|---|---|---|---|---|\n";
    const int drag = QuantityIndex(s, "drag"), lift = QuantityIndex(s, "lift");
    for (const TradeoffRow& r : s.rows) {
      const double speed_up = 1.0 / r.cost_ratio;
      const double speed_up_se = speed_up * r.cost_ratio_se / r.cost_ratio;
      md += "| " + r.value + " | " + r.context + " | " +
            (r.reference ? std::string("1 (reference)")
                         : Printf("%.2fx ± %.2f", speed_up, speed_up_se)) +
            " | " + Printf("1/%.3g", 1.0 / r.grain_steps_ratio) + " |";
      for (int k : {drag, lift}) {
        if (k < 0 || r.reference) {
          md += " — | — |";
          continue;
        }
        const TradeoffError& e = r.errors[size_t(k)];
        Cell(&md, ErrorText(e.mean, e.mean_se, false));
        Cell(&md, WorstText(e));
      }
      md += "\n";
    }
    md += "\n";
  }
  return md;
}

std::string TradeoffCsv(const std::vector<TradeoffStudy>& studies) {
  std::string csv =
      "study,knob,value,case,reference,seeds,grains,steps,wall_s,wall_se_s,cost_ratio,"
      "cost_ratio_se,grain_steps_ratio,quantity,units,whole_error,whole_se,whole_ci95_lo,"
      "whole_ci95_hi,worst_window_error,worst_window_se,worst_window_x_m\n";
  auto field = [](const std::string& text) {
    if (text.find_first_of(",\"") == std::string::npos) return text;
    std::string q = "\"";
    for (char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  auto num = [](double v) { return Finite(v) ? Printf("%.6g", v) : std::string(); };
  for (const TradeoffStudy& s : studies) {
    for (const TradeoffRow& r : s.rows) {
      for (size_t k = 0; k < s.quantities.size(); ++k) {
        const TradeoffError& e = r.errors[k];
        csv += field(s.name) + "," + field(s.knob) + "," + field(r.value) + "," + field(r.context) +
               "," + (r.reference ? "1" : "0") + "," + std::to_string(r.seeds) + "," +
               std::to_string(r.grains) + "," + num(r.cost.steps) + "," + num(r.cost.wall_s) + "," +
               num(r.cost.wall_se) + "," + num(r.cost_ratio) + "," + num(r.cost_ratio_se) + "," +
               num(r.grain_steps_ratio) + "," + field(s.quantities[k].name) + "," +
               (s.quantities[k].points ? "share" : "relative") + "," + num(e.mean) + "," +
               num(e.mean_se) + "," + num(e.mean - 1.96 * e.mean_se) + "," +
               num(e.mean + 1.96 * e.mean_se) + "," + num(e.worst) + "," + num(e.worst_se) + "," +
               num(e.worst_x) + "\n";
      }
    }
  }
  return csv;
}

Canvas TradeoffChart(const std::vector<TradeoffStudy>& studies) {
  // One panel per case of the other axes (e.g. each plate speed), in order of appearance.
  std::vector<std::string> contexts;
  for (const TradeoffStudy& s : studies) {
    for (const TradeoffRow& r : s.rows) {
      if (std::find(contexts.begin(), contexts.end(), r.context) == contexts.end()) {
        contexts.push_back(r.context);
      }
    }
  }
  Canvas canvas;
  canvas.title =
      "Each knob's whole-travel drag error against its study's reference, and the wall time of a "
      "run (error bars 1.96 se)";
  for (const std::string& context : contexts) {
    Chart c;
    c.title = context.empty() ? "every case" : context;
    c.x_label = "wall time of a run";
    c.x_unit = "s";
    c.y_label = "|drag error|";
    c.y_unit = "%";
    c.x_log = true;
    std::vector<std::pair<double, double>> points;
    ChartSeries references{"references", {}, {}};
    references.markers = true;
    references.color = {0.1f, 0.1f, 0.1f, 1.0f};
    for (const TradeoffStudy& s : studies) {
      const int drag = QuantityIndex(s, "drag");
      // Only knobs that change what is simulated (the steps or the grains): the others (the
      // skin, the log, the fields, the frames) run the same runs, their drag error is
      // nothing but the log's sampling, and their table says what they cost.
      const bool changes_runs = std::any_of(s.rows.begin(), s.rows.end(), [](const TradeoffRow& r) {
        return Finite(r.grain_steps_ratio) && r.grain_steps_ratio != 1.0;
      });
      if (drag < 0 || !changes_runs) continue;
      const size_t k = size_t(drag);
      ChartSeries series;
      series.label = s.knob;
      series.markers = true;
      for (const TradeoffRow& r : s.rows) {
        if (r.context != context || !Finite(r.cost.wall_s)) continue;
        if (r.reference) {
          references.x.push_back(r.cost.wall_s);
          references.y.push_back(0.0);
          points.push_back({r.cost.wall_s, 0.0});
          continue;
        }
        const TradeoffError& e = r.errors[k];
        if (!Finite(e.mean)) continue;
        series.x.push_back(r.cost.wall_s);
        series.y.push_back(100.0 * std::fabs(e.mean));
        series.y_err.push_back(Finite(e.mean_se) ? 196.0 * e.mean_se : 0.0);
        points.push_back({r.cost.wall_s, 100.0 * std::fabs(e.mean)});
      }
      if (!series.x.empty()) c.series.push_back(std::move(series));
    }
    if (points.empty()) continue;
    c.series.push_back(references);
    ChartSeries front{"Pareto front", {}, {}};
    front.color = {0.1f, 0.1f, 0.1f, 1.0f};
    front.dashed = true;
    for (size_t i : ParetoFront(points)) {
      front.x.push_back(points[i].first);
      front.y.push_back(points[i].second);
    }
    c.series.push_back(front);
    // Whole decades on the log axis, so that it has ticks at both ends.
    double lo = INFINITY, hi = 0.0;
    for (const auto& [cost, error] : points) lo = std::min(lo, cost), hi = std::max(hi, cost);
    const double first = std::floor(std::log10(lo) + 1e-9);
    const double last = std::ceil(std::log10(hi) - 1e-9);
    c.x_min = std::pow(10.0, std::min(first, last - 1.0));
    c.x_max = std::pow(10.0, last);
    c.y_min = 0.0;
    canvas.charts.push_back(std::move(c));
  }
  canvas.columns = std::max<int>(1, int(canvas.charts.size()));
  return canvas;
}

}  // namespace furrow
