// Stops a run that has gone unstable, at once, with the step, the cause and the setting
// to change: non-finite numbers, energy appearing with no work put in, grains leaving the
// box, or an overlap past a whole radius. An overlap beyond the scene's bound
// (watchdog.max_overlap) while the energy balance holds is not an instability but soft
// grains under load, the linear spring's limit: it is recorded (the run's largest overlap,
// where it was) and stops the run only when watchdog.on_overlap = "stop".
#pragma once

#include <optional>
#include <string>

#include "engine/diagnostics.h"
#include "engine/model.h"
#include "engine/state.h"

namespace furrow {

struct Instability {
  int64_t step = 0;
  double time = 0.0;   // s since the simulation began
  std::string cause;   // what went wrong, with numbers and grain ids
  std::string advice;  // the setting to change
  // "unstable at step N (t = ... s): cause; advice", the time since the simulation began.
  std::string Message() const;
  // The same with `when` in the parentheses, e.g. the time as the force log counts it.
  std::string Message(const std::string& when) const;
};

// The largest overlap the watchdog has seen, and when.
struct OverlapPeak {
  double ratio = 0.0;  // overlap / radius
  int64_t step = 0;
  double plate_x = 0.0;  // m, the plate's displacement then
};

// Past this overlap / radius a grain's centre is inside another grain: no bound may allow it.
inline constexpr double kThroughOverlap = 1.0;

class Watchdog {
 public:
  explicit Watchdog(const Model& model);

  // Takes the current energy as the reference: energy may only fall below it plus the
  // work the plate does from now on. `diagnostics` are the state's (Diagnose), whose highest
  // grain also sets how high a grain may fly.
  void Arm(const State& state, const Diagnostics& diagnostics);

  // Also keeps the largest overlap it is shown (peak()).
  std::optional<Instability> Check(const State& state, const Diagnostics& diagnostics);

  // The largest overlap of every Check so far (not reset by Arm: one run's).
  const OverlapPeak& peak() const { return peak_; }
  double max_overlap() const { return max_overlap_; }
  bool overlap_stops() const { return overlap_stops_; }

 private:
  std::string TimeStepAdvice() const;

  double max_overlap_;
  bool overlap_stops_;
  OverlapPeak peak_;
  double energy_tolerance_;
  double dt_over_tc_;
  double height_, y_limit_ = 0.0;
  double reference_energy_ = 0.0;  // J, KE + PE + elastic when armed
  double reference_work_ = 0.0;    // J, plate work when armed
  double energy_scale_ = 0.0;      // J
};

}  // namespace furrow
