// What a knob costs and what it buys: each case of a one-knob study against the study's
// reference case, as plain rows for a table, a CSV and a chart (`furrow tradeoff`,
// app/tradeoff_command.h).
//
// The knob is the study's last axis; its first value is the reference. With more axes
// (e.g. plate.speed, then the knob), each case is compared with the reference case at the
// same values of the others. Every error is the difference of two independent ensembles
// (their own seeds and beds): its standard error is sqrt(se_case^2 + se_reference^2).
// - Whole travel: each run's mean force over the travel, averaged over seeds. A mean several
//   standard errors from zero is a systematic error the knob makes; within about two it is
//   not resolved at this ensemble size.
// - Worst window: the largest |case - reference| over the study's travel bins (2 cm in the
//   tradeoff studies), with that bin's standard error.
// Forces and the pile height are relative to the reference's mean over the travel (a window
// near x = 0 holds almost no force); phi_d and the near-plate inertial number relative to the
// reference's value; the shares of the bed below I = 1e-3 (all of it, and beyond 10 d of the
// plate) in absolute percentage points.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/report_data.h"
#include "app/study_folder.h"
#include "render/canvas.h"

namespace furrow {

inline constexpr double kTradeoffNone = std::numeric_limits<double>::quiet_NaN();

// A case's cost: means over its complete runs (summary.json).
struct TradeoffCost {
  double wall_s = kTradeoffNone;       // the run's wall time, all phases but the bed's preparation
  double wall_se = kTradeoffNone;      // its standard error over the runs
  double steps = kTradeoffNone;        // time steps of the run
  double grain_steps = kTradeoffNone;  // steps x grains
  int runs = 0;
};

// Case minus reference, in the units the header above says (a fraction: 0.05 is 5 %).
struct TradeoffError {
  double mean = kTradeoffNone, mean_se = kTradeoffNone;
  double worst = kTradeoffNone, worst_se = kTradeoffNone;
  double worst_x = kTradeoffNone;  // m, the worst bin's centre
};

struct TradeoffQuantity {
  std::string name;      // "drag"
  bool points = false;   // an absolute difference of a share (percentage points), not relative
  std::string unit;      // of its own value: "N/m", "m"; "" for a share or a number
  bool windows = false;  // a curve over travel: it has a worst window
  std::string over = "whole travel";  // what a run's value is taken over
};

struct TradeoffRow {
  std::string value;    // the knob's value, as the study file writes it
  std::string context;  // the other axes: "plate.speed=0.2"; "" with one axis
  bool reference = false;
  int seeds = 0;  // complete runs
  TradeoffCost cost;
  double cost_ratio = kTradeoffNone;         // wall time / the reference's
  double cost_ratio_se = kTradeoffNone;      // from both cases' wall-time se
  double grain_steps_ratio = kTradeoffNone;  // grain-steps / the reference's
  int grains = 0;                            // the first run's, after insertion
  std::vector<TradeoffError> errors;         // one per TradeoffStudy::quantities
  // The case's own whole-travel value of each quantity (mean and se over its seeds), which
  // the reference's row shows.
  std::vector<BinStats> values;
  // One run's sd over the seeds in a travel window, mean over the windows (curves only).
  std::vector<double> window_sd;
};

struct TradeoffStudy {
  std::string name;  // the study's
  std::string knob;  // its last axis: "time.dt"
  std::vector<TradeoffQuantity> quantities;
  std::vector<TradeoffRow> rows;  // in the study's case order
};

// The rows of one study folder's data. costs[i] is case i's; grains[i] its grain count.
// Throws InputError when the study has no axis.
TradeoffStudy CompareWithReference(const ReportData& data, const StudyIndex& index,
                                   const std::vector<TradeoffCost>& costs,
                                   const std::vector<int>& grains);

// The index of the quantity called `name` in study.quantities, or -1.
int QuantityIndex(const TradeoffStudy& study, std::string_view name);

// Indices into `points` (cost, error) of those no other point beats in both (lower or
// equal in both, lower in one), in order of cost. Points with a NaN are never on it.
std::vector<size_t> ParetoFront(const std::vector<std::pair<double, double>>& points);

// The tables in Markdown, one per study, then the presets' summary when a study's knob is
// `quality`.
std::string TradeoffMarkdown(const std::vector<TradeoffStudy>& studies);
// One line per row and quantity.
std::string TradeoffCsv(const std::vector<TradeoffStudy>& studies);
// The chart, one panel per case of the other axes (e.g. each plate speed): the
// whole-travel drag error of every row against the wall time of its runs (log axis), one
// colour per study, error bars of 1.96 standard errors, each study's reference at zero
// error, and the Pareto front over them all. Studies whose cases all run the same
// grain-steps (the same runs) are left out.
Canvas TradeoffChart(const std::vector<TradeoffStudy>& studies);

}  // namespace furrow
