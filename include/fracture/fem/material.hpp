#pragma once
// Material: isotropic linear elasticity (E, nu), density, fracture toughness Gc, tensile
// strength and the material length, with validation and SI presets for common brittle materials.

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "fracture/result.hpp"

namespace fracture {

/// An isotropic, linear-elastic, brittle material. All fields SI.
struct Material {
  double youngs_modulus = 0;  ///< E (Pa), > 0
  double poisson_ratio = 0;   ///< nu (dimensionless), 0 <= nu < 0.5
  double density = 0;         ///< rho (kg/m^3), > 0
  double toughness = 0;       ///< Gc (J/m^2): energy per unit crack area (area counted once), > 0
  /// Tensile strength (Pa), >= 0: a crack starts only where the largest principal stress exceeds
  /// it (0: no stress criterion, the energy alone decides, as in the thesis).
  double tensile_strength = 0;
  /// Material length l (m), >= 0: the size of the region whose stress decides fracture. The
  /// presets give the critical distance of the theory of critical distances, L = (1/pi)
  /// (K_IC / sigma_t)^2 (Taylor, "The Theory of Critical Distances", Elsevier 2007, ch. 2).
  /// break_body averages the strength's stress and the crack energy density over a sphere of this
  /// radius and never loads a patch smaller than it (energy/nonlocal_average.hpp); while it is
  /// under the tets' size nothing is averaged. A length far under any game mesh (glass's
  /// 0.09 mm) leaves the results mesh-dependent; a length the mesh resolves (concrete's 0.18 m, or
  /// a larger one chosen for a glass body) makes them converge under refinement. 0: none.
  double length = 0;
};

/// The critical distance L = (1/pi) (K_IC / sigma_t)^2 (m) of a material with fracture toughness
/// K_IC (Pa m^(1/2)) and tensile strength sigma_t (Pa) (Taylor 2007, ch. 2).
inline double critical_distance(double k_ic, double tensile_strength) {
  const double ratio = k_ic / tensile_strength;
  return ratio * ratio / 3.14159265358979323846;
}

/// Checks E > 0, 0 <= nu < 0.5, rho > 0, Gc > 0, strength >= 0, length >= 0, every field finite. The first violated
/// condition is reported (InvalidArgument, or NonFiniteValue for NaN/Inf) with its value.
/// @param name  what to call the material in the message
inline Status validate_material(const Material& m, const std::string& name = "material") {
  auto bad = [&](const char* what, double value, const char* rule) {
    const ErrorCode code = std::isfinite(value) ? ErrorCode::InvalidArgument : ErrorCode::NonFiniteValue;
    char number[32];
    std::snprintf(number, sizeof number, "%g", value);
    return Status(code, name + ": " + what + " = " + number + "; " + rule);
  };
  if (!std::isfinite(m.youngs_modulus) || !(m.youngs_modulus > 0)) return bad("Young's modulus E", m.youngs_modulus, "must be finite and > 0 (Pa)");
  if (!std::isfinite(m.poisson_ratio) || !(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5))
    return bad("Poisson's ratio nu", m.poisson_ratio, "must be finite and in [0, 0.5)");
  if (!std::isfinite(m.density) || !(m.density > 0)) return bad("density rho", m.density, "must be finite and > 0 (kg/m^3)");
  if (!std::isfinite(m.toughness) || !(m.toughness > 0)) return bad("fracture toughness Gc", m.toughness, "must be finite and > 0 (J/m^2)");
  if (!std::isfinite(m.tensile_strength) || !(m.tensile_strength >= 0))
    return bad("tensile strength", m.tensile_strength, "must be finite and >= 0 (Pa; 0: no stress criterion)");
  if (!std::isfinite(m.length) || !(m.length >= 0)) return bad("material length", m.length, "must be finite and >= 0 (m; 0: none)");
  return {};
}

/// Lamé parameters (Pa) of an isotropic material.
struct LameParameters {
  double lambda = 0;  ///< first Lamé parameter, E nu / ((1 + nu)(1 - 2 nu)) (Pa)
  double mu = 0;      ///< shear modulus G, E / (2 (1 + nu)) (Pa)
};

/// Lamé parameters of `m` (assumed valid).
inline LameParameters lame_parameters(const Material& m) {
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  return {E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))};
}

/// Energy release rate of a mode-I crack from the fracture toughness: Gc = K_IC^2 / E (J/m^2),
/// K_IC in Pa·m^(1/2), E in Pa (plane stress, the convention of the presets below).
inline double toughness_from_kic(double k_ic, double youngs_modulus) { return k_ic * k_ic / youngs_modulus; }

/// SI presets. Representative room-temperature values, not certified data: real batches vary
/// (often by tens of per cent for K_IC). Gc = K_IC^2 / E where a K_IC is quoted; the length is
/// the critical distance of the preset's own K_IC and strength (critical_distance).
namespace materials {

/// Soda-lime glass: E = 69 GPa, nu = 0.23, rho = 2500 kg/m^3, K_IC = 0.75 MPa·m^(1/2)
/// (Gc = 8.2 J/m^2). Source: Callister & Rethwisch, "Materials Science and Engineering: An
/// Introduction", 9th ed., Wiley 2014, Appendix B (tables of density, modulus, Poisson's ratio
/// and plane-strain fracture toughness, "glass, soda-lime"). Tensile strength 45 MPa: the
/// characteristic bending strength of annealed float glass in EN 572-1. Length 0.088 mm.
inline Material glass() { return {69e9, 0.23, 2500, toughness_from_kic(0.75e6, 69e9), 45e6, critical_distance(0.75e6, 45e6)}; }

/// Porcelain (triaxial, hard paste): E = 70 GPa, nu = 0.22, rho = 2400 kg/m^3,
/// K_IC = 1.2 MPa·m^(1/2) (Gc = 20.6 J/m^2). Representative of the values reviewed by Carty &
/// Senapati, "Porcelain — raw materials, processing, phase evolution, and mechanical behavior",
/// J. Am. Ceram. Soc. 81(1):3–20, 1998 (moduli of 60–100 GPa and K_IC of about 1–1.5 are typical;
/// strength 60 MPa, the low end of the flexural strengths reviewed there). Length 0.13 mm.
inline Material porcelain() { return {70e9, 0.22, 2400, toughness_from_kic(1.2e6, 70e9), 60e6, critical_distance(1.2e6, 60e6)}; }

/// Normal-weight concrete C30/37: E = 33.5 GPa, nu = 0.2, rho = 2400 kg/m^3, Gc = 141 J/m^2.
/// Source: fib Model Code for Concrete Structures 2010: E_ci = 21.5 GPa (f_cm/10)^(1/3) and
/// fracture energy G_F = 73 f_cm^0.18 N/m with f_cm = 38 MPa; nu = 0.2. G_F (not K_IC^2/E) is
/// used because concrete's process zone makes LEFM's K_IC size-dependent. Tensile strength
/// f_ctm = 0.3 f_ck^(2/3) = 2.9 MPa (f_ck = 30 MPa), from the same code. Length: the critical
/// distance of K_IC = sqrt(E G_F), 0.18 m, i.e. Hillerborg's characteristic length E G_F / f_t^2
/// over pi (Hillerborg, Modeer & Petersson, Cem. Concr. Res. 6:773-782, 1976).
inline Material concrete() {
  const double fcm = 38;  // MPa
  const double E = 21.5e9 * std::cbrt(fcm / 10), Gf = 73 * std::pow(fcm, 0.18), ft = 0.3e6 * std::pow(30.0, 2.0 / 3.0);
  return {E, 0.2, 2400, Gf, ft, critical_distance(std::sqrt(E * Gf), ft)};
}

/// Marble (Carrara-like calcite marble): E = 50 GPa, nu = 0.25, rho = 2700 kg/m^3,
/// K_IC = 1.0 MPa·m^(1/2) (Gc = 20 J/m^2). K_IC within the 0.6–1.7 MPa·m^(1/2) measured for
/// marbles in the tables of B. K. Atkinson (ed.), "Fracture Mechanics of Rock", Academic Press 1987;
/// tensile strength 7 MPa, a representative Brazilian-test value for Carrara marble. Length 6.5 mm.
inline Material marble() { return {50e9, 0.25, 2700, toughness_from_kic(1.0e6, 50e9), 7e6, critical_distance(1.0e6, 7e6)}; }

/// Polycrystalline freshwater ice Ih near -10 °C: E = 9.3 GPa, nu = 0.33, rho = 917 kg/m^3,
/// K_IC = 0.1 MPa·m^(1/2) (Gc = 1.1 J/m^2). Source: E. M. Schulson, "The structure and
/// mechanical behavior of ice", JOM 51(2):21–27, 1999, and "Brittle failure of ice", Eng. Fract.
/// Mech. 68:1839–1887, 2001 (tensile strength 0.7–3.1 MPa; 1 MPa here). Length 3.2 mm.
inline Material ice() { return {9.3e9, 0.33, 917, toughness_from_kic(0.1e6, 9.3e9), 1e6, critical_distance(0.1e6, 1e6)}; }

/// Brittle acrylic (PMMA): E = 3.0 GPa, nu = 0.37, rho = 1190 kg/m^3, K_IC = 1.0 MPa·m^(1/2)
/// (Gc = 333 J/m^2). Source: Callister & Rethwisch (2014), Appendix B (PMMA: E 2.24–3.24 GPa,
/// density 1.19 g/cm^3, K_IC 0.7–1.6 MPa·m^(1/2)); nu from J. G. Williams, "Fracture Mechanics of
/// Polymers", Ellis Horwood 1984; tensile strength 60 MPa (Callister: 48–72 MPa). Length 0.088 mm.
inline Material pmma() { return {3.0e9, 0.37, 1190, toughness_from_kic(1.0e6, 3.0e9), 60e6, critical_distance(1.0e6, 60e6)}; }

}  // namespace materials

/// Names accepted by material_by_name, in a stable order.
inline const std::array<const char*, 6>& material_names() {
  static const std::array<const char*, 6> names = {"glass", "porcelain", "concrete", "marble", "ice", "pmma"};
  return names;
}

/// The preset called `name` (exactly one of material_names(); "ceramic" and "acrylic" are
/// accepted as aliases of porcelain and pmma). InvalidArgument listing the names otherwise.
inline Result<Material> material_by_name(const std::string& name) {
  if (name == "glass") return materials::glass();
  if (name == "porcelain" || name == "ceramic") return materials::porcelain();
  if (name == "concrete") return materials::concrete();
  if (name == "marble") return materials::marble();
  if (name == "ice") return materials::ice();
  if (name == "pmma" || name == "acrylic") return materials::pmma();
  std::string list;
  for (const char* n : material_names()) list += (list.empty() ? "" : ", ") + std::string(n);
  return Error{ErrorCode::InvalidArgument, "unknown material '" + name + "' (known: " + list + ")"};
}

}  // namespace fracture
