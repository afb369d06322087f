// The contact law of paper Eq. (2): a linear normal spring-dashpot and a Cundall-Strack
// tangential spring capped by Coulomb friction. Grain-grain, grain-wall and grain-plate
// contacts all call this one function, so a wall is exactly a grain of infinite radius
// and mass (only the stiffness and the effective mass differ, and they are arguments).
//
// A new law (Hertz-Mindlin, rolling resistance) is another function with this signature
// and another branch where the force loops are instantiated; the loops do not change.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/scene.h"

namespace furrow {

// beta from the coefficient of restitution e: beta = -ln e / sqrt(pi^2 + ln^2 e).
double DampingRatio(double restitution);

// c_n = 2 beta sqrt(m_eff K_n). The paper writes m* = (m1 + m2) / 2; we use the reduced
// mass m1 m2 / (m1 + m2) because it is the one for which a binary collision gives back
// exactly the e that beta was computed from (for a wall, m_eff = m).
// contact.damping_mass = "average" takes the paper's m* instead.
inline double NormalDamping(double beta, double effective_mass, double stiffness) {
  return 2.0 * beta * std::sqrt(effective_mass * stiffness);
}
inline double PairDampingMass(double ma, double mb, bool average) {
  return average ? 0.5 * (ma + mb) : ma * mb / (ma + mb);
}

struct ContactLawParams {
  double kn = 0.0;                  // N/m
  double ks = 0.0;                  // N/m
  double inv_ks = 0.0;              // m/N (saves a division per contact)
  double mu = 0.0;                  // Coulomb cap on |F_s| / F_n
  double tangential_damping = 0.0;  // c_t / c_n (the paper has no tangential dashpot)
};

inline ContactLawParams MakeContactLaw(double kn, double ks, double mu, double tangential_damping) {
  return {kn, ks, 1.0 / ks, mu, tangential_damping};
}

// One contact, evaluated branch-free so that the pair loop vectorises. Each a*b + c that
// is fused is written std::fma, and no other is (engine/pair_kernel.cc is built without
// contraction): every instruction-set path then gives the same numbers.
//   damping:       c_n, N s/m; the tangential dashpot is law.tangential_damping * c_n
//   overlap:       delta_n, m (> 0 when touching; otherwise everything is zeroed)
//   overlap_rate:  d(delta_n)/dt, m/s (> 0 while approaching)
//   slip_velocity: tangential velocity of the other body's surface relative to this one's
//   xi:            tangential spring elongation, m, updated in place (reset when apart)
// Returns F_n (N, repulsive positive) and sets F_s (N, along the tangent).
// The paper writes F_n = K_n delta - c_n d(delta)/dt with the rate taken as the separation
// rate; here the rate is the approach rate, so the dashpot term enters with a plus sign.
// F_n is not clamped at zero: the linear dashpot pulls slightly at the end of a contact,
// which is what the analytic restitution assumes; the Coulomb cap uses max(F_n, 0).
// The cap holds spring + dashpot together; when it bites, the spring keeps what the
// dashpot leaves (as LAMMPS's linear_history does), so sliding is exact Coulomb, and the
// spring alone never holds more than the cap (zero when mu = 0).
inline double LinearContactForce(const ContactLawParams& law, double damping, double overlap,
                                 double overlap_rate, double slip_velocity, double dt, double& xi,
                                 double& fs) {
  const double touching = overlap > 0.0 ? 1.0 : 0.0;
  const double fn = touching * std::fma(law.kn, overlap, damping * overlap_rate);
  const double cap = law.mu * std::max(fn, 0.0);
  const double trial = touching * std::fma(slip_velocity, dt, xi);
  const double dashpot = touching * law.tangential_damping * damping * slip_velocity;
  fs = std::min(std::max(std::fma(law.ks, trial, dashpot), -cap), cap);
  const double xi_cap = cap * law.inv_ks;
  xi = std::min(std::max((fs - dashpot) * law.inv_ks, -xi_cap), xi_cap);
  return fn;
}

// The energy a contact dissipated over one step (J per m of cylinder), by channel:
//   normal      the normal dashpot: c_n rate^2 dt;
//   tangential  the tangential dashpot's share of F_s: (F_s - K_s xi) slip dt;
//   sliding     Coulomb sliding: the spring's force times the slip it did not store,
//               K_s xi (slip dt - (xi - xi_before)); and when the contact opens, the
//               spring's energy K_s xi_before^2 / 2, which the law lets go (xi resets). With the
//               springs' energy (K_n delta^2 / 2 + K_s xi^2 / 2) they balance
// the work of the contact's forces on its two bodies to O(dt^2) a step: the balance
// error of a run (engine/diagnostics.h) measures that and the integrator's error.
struct StepDissipation {
  double normal = 0.0, tangential = 0.0, sliding = 0.0;
};

inline StepDissipation ContactDissipation(const ContactLawParams& law, double damping,
                                          double overlap, double overlap_rate, double slip_velocity,
                                          double dt, double xi_before, double xi, double fs) {
  const double touching = overlap > 0.0 ? 1.0 : 0.0;
  const double spring = law.ks * xi;
  return {touching * damping * overlap_rate * overlap_rate * dt,
          touching * (fs - spring) * slip_velocity * dt,
          touching * spring * std::fma(slip_velocity, dt, -(xi - xi_before)) +
              (1.0 - touching) * 0.5 * law.ks * xi_before * xi_before};
}

}  // namespace furrow
