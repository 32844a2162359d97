#pragma once
// Hertz contact of two elastic bodies: effective modulus, reduced mass, duration of an impact
// and radius of the contact patch. K. L. Johnson, "Contact Mechanics", Cambridge University
// Press 1985: ch. 4 (Hertz theory of elastic contact of spheres) and §11.4 (impact of elastic
// bodies: the duration of a Hertzian impact).

#include <cmath>
#include <limits>

namespace fracture {

/// A body's contact compliance (1 - nu^2) / E (1/Pa); 0 for E = +infinity (rigid).
inline double hertz_compliance(double E, double nu) { return std::isinf(E) ? 0.0 : (1 - nu * nu) / E; }

/// Effective contact modulus E* = ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)^-1 (Pa). E2 = +infinity is a
/// rigid counterpart (its term vanishes).
inline double hertz_effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1 / (hertz_compliance(E1, nu1) + hertz_compliance(E2, nu2));
}

/// Effective radius of curvature R* = (1/R1 + 1/R2)^-1 (m); an infinite radius is a flat surface.
inline double hertz_effective_radius(double R1, double R2) {
  const double k = (std::isinf(R1) ? 0.0 : 1 / R1) + (std::isinf(R2) ? 0.0 : 1 / R2);
  return k > 0 ? 1 / k : std::numeric_limits<double>::infinity();
}

/// Reduced mass M* = m1 m2 / (m1 + m2) (kg); m2 = +infinity (static ground) gives m1.
inline double reduced_mass(double m1, double m2) { return std::isinf(m2) ? m1 : m1 * m2 / (m1 + m2); }

/// Duration of a Hertzian impact t_c = 2.868 (M*^2 / (E*^2 R* v))^(1/5) (s), v the normal
/// approach speed (m/s) (Johnson 1985, §11.4). Infinite for v = 0 (no impact).
inline double hertz_contact_time(double reduced_mass, double effective_modulus, double effective_radius, double approach_speed) {
  return 2.868 * std::pow(reduced_mass * reduced_mass / (effective_modulus * effective_modulus * effective_radius * approach_speed), 0.2);
}

/// Radius of the Hertzian contact circle a = (3 F R* / (4 E*))^(1/3) (m) under the normal force
/// F (N) (Johnson 1985, ch. 4).
inline double hertz_contact_radius(double normal_force, double effective_radius, double effective_modulus) {
  return std::cbrt(3 * normal_force * effective_radius / (4 * effective_modulus));
}

}  // namespace fracture
