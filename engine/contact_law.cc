#include "engine/contact_law.h"

#include <numbers>

namespace furrow {

double DampingRatio(double restitution) {
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

}  // namespace furrow
