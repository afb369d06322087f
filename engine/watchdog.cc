#include "engine/watchdog.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/model.h"
#include "engine/time_step.h"

namespace furrow {

namespace {
std::string Format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}
}  // namespace

std::string Instability::Message() const { return Message(Format("t = %.4g s", time)); }

std::string Instability::Message(const std::string& when) const {
  return "unstable at step " + std::to_string(step) + " (" + when + "): " + cause + "; " + advice;
}

Watchdog::Watchdog(const Model& model)
    : max_overlap_(model.watchdog.max_overlap),
      overlap_stops_(model.watchdog.overlap_stops),
      energy_tolerance_(model.watchdog.energy_tolerance),
      dt_over_tc_(model.dt / model.critical_dt),
      height_(model.height) {}

void Watchdog::Arm(const State& state, const Diagnostics& d) {
  reference_energy_ = d.kinetic_energy + d.potential_energy + d.elastic_energy;
  reference_work_ = state.energy.plate_work;
  // Energy of lifting every grain by one mean radius: a scale that is never zero.
  const Grains& g = state.grains;
  double mass = 0.0, mean_r = 0.0;
  for (size_t k = 0; k < g.size(); ++k) {
    mass += g.Mass(k);
    mean_r += g.radius[k];
  }
  mean_r /= std::max<size_t>(g.size(), 1);
  energy_scale_ = d.kinetic_energy + d.elastic_energy + mass * kGravity * mean_r;
  // Grains may fly above the box's top (it has no lid), but not twice as high.
  y_limit_ = 2.0 * std::max({0.0, d.highest, height_});
}

std::string Watchdog::TimeStepAdvice() const {
  return Format(
      "dt is %.3g t_c; lower time.dt or time.dt_fraction (the stable range is below "
      "%.2g t_c, the paper uses ~0.07 t_c)",
      dt_over_tc_, kMaxStableTimeStepFraction);
}

std::optional<Instability> Watchdog::Check(const State& state, const Diagnostics& d) {
  auto unstable = [&](std::string cause, std::string advice) {
    return Instability{state.step, state.time, std::move(cause), std::move(advice)};
  };
  const Grains& g = state.grains;
  if (!d.finite) {
    const int k = d.first_bad_grain;
    return unstable(Format("grain %u has a non-finite position or velocity", g.id[k]),
                    TimeStepAdvice());
  }
  if (d.max_overlap_ratio > peak_.ratio) {
    peak_ = {d.max_overlap_ratio, state.step, state.plate.displacement};
  }
  // Soft grains under load overlap more without any instability: the stiffness is the
  // setting, not the time step (an unstable step shows as energy appearing, below).
  const char* kStiffer = "raise contact.stiffness (soft grains under load), or lower plate.speed";
  if (d.max_overlap_ratio > kThroughOverlap) {
    return unstable(Format("an overlap reached %.3g of a grain radius: a grain's centre inside "
                           "another's, where the contact law means nothing",
                           d.max_overlap_ratio),
                    std::string(kStiffer) + "; if energy also appears, lower time.dt");
  }
  if (overlap_stops_ && d.max_overlap_ratio > max_overlap_) {
    return unstable(Format("an overlap reached %.3g of a grain radius (bound "
                           "watchdog.max_overlap = %.3g, watchdog.on_overlap = \"stop\")",
                           d.max_overlap_ratio, max_overlap_),
                    kStiffer);
  }
  const int32_t out = d.past_walls > 0.0     ? d.past_walls_grain
                      : d.highest > y_limit_ ? d.highest_grain
                                             : -1;
  if (out >= 0) {
    return unstable(
        Format("grain %u left the box at (%.4g, %.4g) m", g.id[out], g.x[out], g.y[out]),
        TimeStepAdvice() + ", or raise contact.stiffness");
  }
  const double energy = d.kinetic_energy + d.potential_energy + d.elastic_energy;
  const double work = state.energy.plate_work - reference_work_;
  const double excess = energy - reference_energy_ - work;
  const double bound = energy_tolerance_ * (energy_scale_ + std::abs(work));
  if (excess > bound) {
    return unstable(Format("%.3g J of energy appeared beyond the %.3g J of work put in "
                           "(bound %.3g J, watchdog.energy_tolerance = %.3g)",
                           excess, work, bound, energy_tolerance_),
                    TimeStepAdvice());
  }
  return std::nullopt;
}

}  // namespace furrow
