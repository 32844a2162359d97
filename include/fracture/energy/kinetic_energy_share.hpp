#pragma once
// kinetic_energy_share: how much of the kinetic energy a collision removed a body may store as
// strain energy (the cap of SPEC §3) when the other body is elastic too.

#include <optional>

#include "fracture/fem/hertz_contact.hpp"
#include "fracture/fem/material.hpp"

namespace fracture {

/// This body's share (J) of `removed` (J), the kinetic energy the collision took from both bodies:
/// at a Hertzian contact each body's elastic energy goes as its compliance (1 - nu^2) / E
/// (Johnson, "Contact Mechanics", 1985, ch. 4: the approach of each body is its compliance over
/// their sum), so all of it when the other is rigid or its material unknown (nullopt).
inline double kinetic_energy_share(double removed, const Material& mine, const std::optional<Material>& other) {
  const double c_mine = hertz_compliance(mine.youngs_modulus, mine.poisson_ratio);
  const double c_other = other ? hertz_compliance(other->youngs_modulus, other->poisson_ratio) : 0.0;
  return removed * c_mine / (c_mine + c_other);
}

}  // namespace fracture
