#pragma once
// cap_strain_energy: energy consistency (SPEC §3): the strain energy used for fracture may not
// exceed the kinetic energy the collision removed from the body, so fracture never creates energy.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"

namespace fracture {

/// The outcome of the cap.
struct EnergyCap {
  double energy = 0;              ///< capped E_S (J): min(E_S, kinetic energy removed), never negative
  double energy_scale = 1;        ///< energy / E_S (1 when not capped)
  double displacement_scale = 1;  ///< sqrt(energy_scale): scale displacements, strains and stresses by this (E_S is quadratic in them)
  bool capped = false;            ///< E_S exceeded the removed kinetic energy
};

/// Caps `strain_energy` (J) at `kinetic_energy_removed` (J; a negative value counts as 0).
/// A non-finite or non-positive strain energy is returned unscaled.
inline EnergyCap cap_strain_energy(double strain_energy, double kinetic_energy_removed) {
  EnergyCap cap;
  const double budget = std::max(kinetic_energy_removed, 0.0);
  if (!(strain_energy > 0) || !std::isfinite(strain_energy)) {
    cap.energy = strain_energy > 0 ? strain_energy : 0.0;
    return cap;
  }
  if (strain_energy <= budget) {
    cap.energy = strain_energy;
    return cap;
  }
  cap.capped = true;
  cap.energy = budget;
  cap.energy_scale = budget / strain_energy;
  cap.displacement_scale = std::sqrt(cap.energy_scale);
  return cap;
}

/// Scales an energy field by the cap: energies by energy_scale (total to cap.energy), strains and
/// stresses (principal ones included) by displacement_scale. Nothing when the cap did not bite.
template <class Scalar>
void apply_energy_cap(const EnergyCap& cap, StrainEnergy<Scalar>& e) {
  if (!cap.capped) return;
  e.energy *= cap.energy_scale;
  e.energy_density *= cap.energy_scale;
  e.total = cap.energy;
  for (auto& s : e.stress) s *= cap.displacement_scale;
  for (auto& s : e.strain) s *= cap.displacement_scale;
  e.principal_stresses *= cap.displacement_scale;
  e.max_principal_stress *= cap.displacement_scale;
}

/// Kinetic energy (J) this body lost to the impulses of `input`: with v+ = v + sum J / m and
/// w+ = w + I^-1 sum (p - c) × J, KE(v, w) - KE(v+, w+), KE = m|v|^2/2 + w·I w/2 (velocities
/// relative to the other body, body frame). +infinity when the input has no velocity (only an
/// impulse): the loss is then unknown and cap_strain_energy leaves E_S alone; give the velocity.
template <class Scalar>
double body_kinetic_energy_loss(const PreparedBody<Scalar>& body, const ImpactInput& input) {
  const double m = static_cast<double>(body.mass.mass);
  const Eigen::Matrix3d I = body.mass.inertia.template cast<double>();
  const Eigen::Vector3d c = body.mass.center.template cast<double>();
  Eigen::Vector3d J = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
  for (const Contact& k : input.contacts) {
    J += k.impulse;
    L += (k.point - c).cross(k.impulse);
  }
  const Eigen::Vector3d v0 = input.body_velocity, w0 = input.body_angular_velocity;
  if (v0.squaredNorm() == 0 && w0.squaredNorm() == 0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d v1 = v0 + J / m, w1 = w0 + I.inverse() * L;
  auto ke = [&](const Eigen::Vector3d& v, const Eigen::Vector3d& w) { return 0.5 * m * v.squaredNorm() + 0.5 * w.dot(I * w); };
  return ke(v0, w0) - ke(v1, w1);
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM double body_kinetic_energy_loss<double>(const PreparedBody<double>&, const ImpactInput&);
}  // namespace fracture
#endif
