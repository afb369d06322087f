// The analysis's choices as plain values: which coarse-grained fields, which kernel,
// which form of the wedge model's Eq. (6). The compiled Model (engine/model.h) holds
// them; the analysis reads them. No dependencies, so both sides may include it.
#pragma once

#include <cstdint>

namespace furrow {

// Which fields to compute (a bit set); the grainer adds their dependencies.
enum FieldFlag : uint32_t {
  kFieldPackingFraction = 1u << 0,
  kFieldDensity = 1u << 1,
  kFieldVelocity = 1u << 2,          // needs density
  kFieldVelocityGradient = 1u << 3,  // needs velocity
  kFieldStrainRate = 1u << 4,        // needs velocity gradient
  kFieldVorticity = 1u << 5,         // needs velocity gradient
  kFieldShearRate = 1u << 6,         // needs strain rate
  kFieldStress = 1u << 7,            // needs velocity (kinetic part) and the contacts
  kFieldPressure = 1u << 8,          // needs stress
  kFieldInertialNumber = 1u << 9,    // needs shear rate and pressure
  kFieldPrincipalStress = 1u << 10,  // the most compressive principal axis; needs stress
  kFieldAll = (1u << 11) - 1,
};
using FieldMask = uint32_t;

// The mask with every dependency of `asked` added (and the packing fraction and density
// that the mask of empty cells needs, whatever was asked).
constexpr FieldMask WithDependencies(FieldMask m) {
  if (m & kFieldInertialNumber) m |= kFieldShearRate | kFieldPressure;
  if (m & kFieldPrincipalStress) m |= kFieldStress;
  if (m & kFieldPressure) m |= kFieldStress;
  if (m & kFieldStress) m |= kFieldVelocity;
  if (m & kFieldShearRate) m |= kFieldStrainRate;
  if (m & (kFieldStrainRate | kFieldVorticity)) m |= kFieldVelocityGradient;
  if (m & kFieldVelocityGradient) m |= kFieldVelocity;
  if (m & kFieldVelocity) m |= kFieldDensity;
  return m | kFieldPackingFraction | kFieldDensity;
}

enum class KernelShape {
  kGaussian,  // product of 1D Gaussians of standard deviation w, cut at |dx|, |dy| <= c w
  kLucy,      // Lucy's quartic (1 + 3q)(1 - q)^3, support radius c w (c = cutoff)
};

enum class WedgeForm {
  kDerived,  // F = W (sin t + mu cos t) / [sin A (cos t - mu sin t) - cos A (sin t + mu cos t)]
  kPrinted,  // F = W (sin t + mu cos t) / [sin A (cos t + mu sin t) - cos A (sin t + mu cos t)]
};

}  // namespace furrow
