#pragma once
// volumetric_locking: whether linear tets will lock for a material (nu close to 0.5).
//
// A linear (constant-strain) tet has one volumetric strain per element. As nu -> 0.5 the bulk
// modulus K = E / (3 (1 - 2 nu)) grows without bound against the shear modulus mu, and the
// discrete incompressibility constraints (one per tet, more tets than free nodes can satisfy)
// leave too few deformation modes: the body becomes far too stiff, worst in bending (Hughes, The
// Finite Element Method, 1987, §4; Zienkiewicz & Taylor, vol. 1, §12). Its strain energy and
// stresses under an impact are then too low, and so is the fracture. This library uses linear
// tets only (no mixed u-p or selectively reduced integration), so it detects the condition and
// reports it (PreparedBody::warnings) instead of hiding it.

#include <cmath>
#include <cstdio>
#include <string>

#include "fracture/fem/material.hpp"

namespace fracture {

/// How close a material is to incompressible, for linear tets.
struct VolumetricLocking {
  double lambda_over_mu = 0;  ///< lambda / mu = 2 nu / (1 - 2 nu) (dimensionless): 0.67 at nu 0.25, 9 at 0.45, 499 at 0.499
  bool at_risk = false;       ///< lambda / mu >= threshold: expect linear tets to be too stiff
  std::string message;        ///< empty unless at_risk
};

/// lambda / mu above which volumetric_locking() warns: 9, i.e. nu >= 0.45. Measured on
/// tests/stability's linear-tet cantilever (20 x 2 x 2 cubes): tip deflection / Timoshenko 0.50 at
/// nu 0.3, 0.30 at nu 0.45, 0.02 at nu 0.499.
constexpr double kLockingLambdaOverMu = 9.0;

/// Checks `material` for volumetric locking of linear tets. Materials outside [0, 0.5) are left to
/// validate_material (lambda_over_mu is infinity for nu >= 0.5).
inline VolumetricLocking volumetric_locking(const Material& material, double threshold = kLockingLambdaOverMu) {
  VolumetricLocking out;
  const double nu = material.poisson_ratio;
  out.lambda_over_mu = nu < 0.5 ? 2 * nu / (1 - 2 * nu) : INFINITY;
  out.at_risk = out.lambda_over_mu >= threshold;
  if (out.at_risk) {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "volumetric locking: Poisson's ratio %.4g is close to 0.5 (lambda/mu = %.3g >= %.3g); linear tets are too stiff for a "
                  "nearly incompressible material, so strain energy, stresses and fracture will be underestimated",
                  nu, out.lambda_over_mu, threshold);
    out.message = buffer;
  }
  return out;
}

}  // namespace fracture
