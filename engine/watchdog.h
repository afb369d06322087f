// Stops a run that has gone unstable, at once, with the step, the cause and the setting
// to change: non-finite numbers, an overlap beyond the scene's bound, energy appearing
// with no work put in, or grains leaving the box.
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

class Watchdog {
 public:
  explicit Watchdog(const Model& model);

  // Takes the current energy as the reference: energy may only fall below it plus the
  // work the plate does from now on.
  void Arm(const State& state, const Diagnostics& diagnostics);

  std::optional<Instability> Check(const State& state, const Diagnostics& diagnostics) const;

 private:
  std::string TimeStepAdvice() const;

  double max_overlap_;
  double energy_tolerance_;
  double dt_over_tc_;
  double width_, height_, y_limit_ = 0.0;
  double reference_energy_ = 0.0;  // J, KE + PE + elastic when armed
  double reference_work_ = 0.0;    // J, plate work when armed
  double energy_scale_ = 0.0;      // J
};

}  // namespace furrow
