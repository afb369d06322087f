// summary.json: what one run gives, in a few numbers. Mean drag and lift over equal windows of
// the plate's travel and over the whole travel, the run's cost, and an open `extra` object the
// caller fills with analysis results (phi_d fit, wedge model, theta, h, alpha_r, ...).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/force_log.h"
#include "engine/pipeline.h"

namespace furrow {

// Averages of the force log over one slice [x_begin, x_end] of plate displacement.
// Means are NaN (null in JSON) for a window without samples.
struct TravelWindow {
  double x_begin = 0.0;         // m
  double x_end = 0.0;           // m
  double mean_drag = 0.0;       // N/m
  double mean_lift = 0.0;       // N/m
  double drag_over_lift = 0.0;  // mean_drag / mean_lift: measured, from the contacts
  double tan_angle = 0.0;       // tan A: what drag / lift is for a force along the face normal
                                // (Eqs. 7, 8), to hold the measured ratio against
  double mean_edge_drag = 0.0;  // N/m, the part of the mean drag and lift on the plate's ...
  double mean_edge_lift = 0.0;  // ... rounded edges
  double edge_share = 0.0;      // |mean edge force| / |mean force|
  int64_t samples = 0;
};

struct TravelAverages {
  std::vector<TravelWindow> windows;  // equal slices of [0, travel], in order
  TravelWindow whole;                 // over [0, travel]
};

// Averages rows with time >= 0 and 0 <= plate_x <= travel into `windows` equal slices of
// [0, travel] (slice k holds k travel / n <= x < (k + 1) travel / n; the last also holds
// x = travel). angle is the plate angle A in radians (for tan A).
// Throws std::invalid_argument if travel <= 0 or windows < 1.
TravelAverages ComputeTravelWindows(const std::vector<ForceLogRow>& rows, double travel,
                                    int windows, double angle);

// The energy budget over the plow (the force log's budget, from its row at t = 0 to its
// last): what the plate put in, where it went, and what is left over.
struct EnergySummary {
  double plate_work = 0.0;                               // J/m
  double kinetic = 0.0, potential = 0.0, elastic = 0.0;  // changes, J/m
  double dissipated_normal = 0.0, dissipated_tangential = 0.0, dissipated_sliding = 0.0;
  double dissipated_drag = 0.0;
  double balance_error = 0.0;           // J/m
  double relative_balance_error = 0.0;  // balance_error / plate_work
};
EnergySummary SummariseEnergy(const std::vector<ForceLogRow>& rows);

struct RunSummary {
  std::string scene_name;
  uint64_t seed = 0;
  std::string version;
  RunStatus status = RunStatus::kComplete;
  std::string status_message;  // why it stopped, when not complete
  int64_t grain_count = 0;
  double packing_fraction = 0.0;  // of the prepared bed
  double dt = 0.0;                // s
  double dt_over_tc = 0.0;        // dt / t_c
  double plate_angle = 0.0;       // rad (written in degrees)
  double plate_speed = 0.0;       // m/s
  double travel = 0.0;            // m asked for
  int64_t steps = 0;
  double wall_time = 0.0;  // s
  double particle_steps_per_second = 0.0;
  TravelAverages forces;
  EnergySummary energy;
  nlohmann::json extra = nlohmann::json::object();
};

nlohmann::json ToJson(const TravelWindow& window);
nlohmann::json ToJson(const RunSummary& summary);

// Writes the summary (pretty-printed) to path.tmp.<pid> then renames it over path, so a reader
// never sees half a file. Throws IoError naming the path.
void WriteSummaryJson(const std::string& path, const RunSummary& summary);

// Writes any JSON document the same atomic way.
void WriteJsonAtomically(const std::string& path, const nlohmann::json& document);

}  // namespace furrow
