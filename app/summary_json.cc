#include "app/summary_json.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "engine/errors.h"
#include "engine/units.h"

namespace furrow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sums of one window, turned into means at the end.
struct WindowSums {
  double drag = 0.0, lift = 0.0, edge_drag = 0.0, edge_lift = 0.0;
  int64_t samples = 0;
  void Add(const ForceLogRow& row) {
    drag += row.drag;
    lift += row.lift;
    edge_drag += row.edge_drag;
    edge_lift += row.edge_lift;
    ++samples;
  }
};

TravelWindow Finish(const WindowSums& sums, double x_begin, double x_end, double angle) {
  TravelWindow w;
  w.x_begin = x_begin;
  w.x_end = x_end;
  w.samples = sums.samples;
  w.tan_angle = std::tan(angle);
  if (sums.samples > 0) {
    const double n = static_cast<double>(sums.samples);
    w.mean_drag = sums.drag / n;
    w.mean_lift = sums.lift / n;
    w.drag_over_lift = w.mean_lift != 0.0 ? w.mean_drag / w.mean_lift : kNaN;
    w.mean_edge_drag = sums.edge_drag / n;
    w.mean_edge_lift = sums.edge_lift / n;
    const double total = std::hypot(w.mean_drag, w.mean_lift);
    w.edge_share = total > 0.0 ? std::hypot(w.mean_edge_drag, w.mean_edge_lift) / total : kNaN;
  } else {
    w.mean_drag = w.mean_lift = w.drag_over_lift = kNaN;
    w.mean_edge_drag = w.mean_edge_lift = w.edge_share = kNaN;
  }
  return w;
}

// JSON has no NaN or infinity: those become null.
nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

TravelAverages ComputeTravelWindows(const std::vector<ForceLogRow>& rows, double travel,
                                    int windows, double angle) {
  if (!(travel > 0.0) || !std::isfinite(travel)) {
    throw std::invalid_argument("travel windows: travel must be > 0 m");
  }
  if (windows < 1) throw std::invalid_argument("travel windows: need at least one window");
  std::vector<WindowSums> sums(windows);
  WindowSums whole;
  const double width = travel / windows;
  for (const ForceLogRow& row : rows) {
    // Relaxation rows (time < 0) and rows outside the asked travel are not averaged.
    if (row.time < 0.0 || !(row.plate_x >= 0.0 && row.plate_x <= travel)) continue;
    int k = static_cast<int>(std::floor(row.plate_x / width));
    if (k >= windows) k = windows - 1;
    // Guard against rounding: x just below k * width must not land in window k.
    while (k > 0 && row.plate_x < k * width) --k;
    while (k + 1 < windows && row.plate_x >= (k + 1) * width) ++k;
    sums[k].Add(row);
    whole.Add(row);
  }
  TravelAverages result;
  for (int k = 0; k < windows; ++k) {
    const double x_end = k + 1 == windows ? travel : (k + 1) * width;
    result.windows.push_back(Finish(sums[k], k * width, x_end, angle));
  }
  result.whole = Finish(whole, 0.0, travel, angle);
  return result;
}

EnergySummary SummariseEnergy(const std::vector<ForceLogRow>& rows) {
  EnergySummary e;
  const ForceLogRow* start = nullptr;
  for (const ForceLogRow& row : rows) {
    if (row.time >= 0.0 && !start) start = &row;
  }
  if (!start) {
    e.plate_work = e.balance_error = e.relative_balance_error = kNaN;
    return e;
  }
  const ForceLogRow& end = rows.back();
  // The kinetic energy is logged as it is; the others count from the relaxation's start.
  e.plate_work = end.plate_work - start->plate_work;
  e.kinetic = end.kinetic_energy - start->kinetic_energy;
  e.potential = end.potential_energy - start->potential_energy;
  e.elastic = end.elastic_energy - start->elastic_energy;
  e.dissipated_normal = end.dissipated_normal - start->dissipated_normal;
  e.dissipated_tangential = end.dissipated_tangential - start->dissipated_tangential;
  e.dissipated_sliding = end.dissipated_sliding - start->dissipated_sliding;
  e.dissipated_drag = end.dissipated_drag - start->dissipated_drag;
  e.balance_error = end.balance_error - start->balance_error;
  e.relative_balance_error = e.plate_work > 0.0 ? e.balance_error / e.plate_work : kNaN;
  return e;
}

nlohmann::json ToJson(const TravelWindow& w) {
  return nlohmann::json{{"x_begin_m", w.x_begin},
                        {"x_end_m", w.x_end},
                        {"mean_drag_N_per_m", Number(w.mean_drag)},
                        {"mean_lift_N_per_m", Number(w.mean_lift)},
                        {"drag_over_lift", Number(w.drag_over_lift)},
                        {"tan_A", Number(w.tan_angle)},
                        {"mean_edge_drag_N_per_m", Number(w.mean_edge_drag)},
                        {"mean_edge_lift_N_per_m", Number(w.mean_edge_lift)},
                        {"edge_share", Number(w.edge_share)},
                        {"samples", w.samples}};
}

nlohmann::json ToJson(const RunSummary& s) {
  nlohmann::json windows = nlohmann::json::array();
  for (const TravelWindow& w : s.forces.windows) windows.push_back(ToJson(w));
  nlohmann::json status = {{"state", RunStatusName(s.status)}};
  if (!s.status_message.empty()) status["message"] = s.status_message;
  return nlohmann::json{
      {"scene", s.scene_name},
      {"seed", s.seed},
      {"version", s.version},
      {"status", status},
      {"sign_convention", kSignConvention},
      {"grain_count", s.grain_count},
      {"packing_fraction", Number(s.packing_fraction)},
      {"dt_s", Number(s.dt)},
      {"dt_over_tc", Number(s.dt_over_tc)},
      {"plate_angle_deg", Number(Degrees(s.plate_angle))},
      {"plate_speed_m_per_s", Number(s.plate_speed)},
      {"travel_m", Number(s.travel)},
      {"steps", s.steps},
      {"wall_time_s", Number(s.wall_time)},
      {"particle_steps_per_second", Number(s.particle_steps_per_second)},
      {"travel_windows", windows},
      {"whole_travel", ToJson(s.forces.whole)},
      {"energy",
       {{"what",
         "the energy budget over the plow, J per m of cylinder: the plate's work, the "
         "changes of the grains' energies, what each channel dissipated, and the "
         "balance error left over (relative: divided by the plate's work)"},
        {"plate_work_J_per_m", Number(s.energy.plate_work)},
        {"kinetic_change_J_per_m", Number(s.energy.kinetic)},
        {"potential_change_J_per_m", Number(s.energy.potential)},
        {"elastic_change_J_per_m", Number(s.energy.elastic)},
        {"dissipated_normal_J_per_m", Number(s.energy.dissipated_normal)},
        {"dissipated_tangential_J_per_m", Number(s.energy.dissipated_tangential)},
        {"dissipated_sliding_J_per_m", Number(s.energy.dissipated_sliding)},
        {"dissipated_drag_J_per_m", Number(s.energy.dissipated_drag)},
        {"balance_error_J_per_m", Number(s.energy.balance_error)},
        {"relative_balance_error", Number(s.energy.relative_balance_error)}}},
      {"extra", s.extra},
  };
}

void WriteJsonAtomically(const std::string& path, const nlohmann::json& document) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const std::string text = document.dump(2) + "\n";
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (!file) throw IoError(path + ": cannot write: " + std::strerror(errno));
  bool ok = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  ok = std::fflush(file) == 0 && ok;
  ok = ::fsync(::fileno(file)) == 0 && ok;
  int saved_errno = errno;
  ok = std::fclose(file) == 0 && ok;
  if (!ok) {
    std::remove(temporary.c_str());
    throw IoError(path + ": cannot write: " + std::strerror(saved_errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    saved_errno = errno;
    std::remove(temporary.c_str());
    throw IoError(path + ": cannot rename the temporary file: " + std::strerror(saved_errno));
  }
}

void WriteSummaryJson(const std::string& path, const RunSummary& summary) {
  WriteJsonAtomically(path, ToJson(summary));
}

}  // namespace furrow
