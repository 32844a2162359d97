// Materials: validation messages, presets, names.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "fracture/fem/material.hpp"

using namespace fracture;

namespace {
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("validate_material names the violated condition", "[fem][material]") {
  const Material good = materials::glass();
  REQUIRE(validate_material(good).ok());

  Material m = good;
  m.youngs_modulus = 0;
  Status s = validate_material(m, "slab");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().code == ErrorCode::InvalidArgument);
  CHECK(contains(s.error().message, "slab"));
  CHECK(contains(s.error().message, "Young's modulus"));

  m = good;
  m.poisson_ratio = 0.5;
  s = validate_material(m);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message, "Poisson"));
  m.poisson_ratio = -0.1;
  CHECK_FALSE(validate_material(m).ok());
  m.poisson_ratio = 0;
  CHECK(validate_material(m).ok());  // nu = 0 is allowed

  m = good;
  m.density = -1;
  s = validate_material(m);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message, "density"));

  m = good;
  m.toughness = 0;
  s = validate_material(m);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message, "toughness"));

  m = good;
  m.youngs_modulus = std::numeric_limits<double>::quiet_NaN();
  s = validate_material(m);
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().code == ErrorCode::NonFiniteValue);
  m = good;
  m.density = std::numeric_limits<double>::infinity();
  CHECK(validate_material(m).error().code == ErrorCode::NonFiniteValue);

  m = good;
  m.length = -1e-3;
  s = validate_material(m, "slab");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().code == ErrorCode::InvalidArgument);
  CHECK(contains(s.error().message, "material length"));
  m.length = std::numeric_limits<double>::infinity();
  CHECK(validate_material(m).error().code == ErrorCode::NonFiniteValue);
  m.length = 0;
  CHECK(validate_material(m).ok());  // no material length: per-tet values
}

TEST_CASE("material presets are valid SI values and found by name", "[fem][material]") {
  for (const char* name : material_names()) {
    Result<Material> m = material_by_name(name);
    REQUIRE(m.ok());
    CHECK(validate_material(m.value(), name).ok());
    // SI sanity: GPa-range moduli, kg/m^3 densities, J/m^2 toughness of brittle solids.
    CHECK(m->youngs_modulus > 1e9);
    CHECK(m->youngs_modulus < 1e12);
    CHECK(m->density > 500);
    CHECK(m->density < 5000);
    CHECK(m->toughness > 0.5);
    CHECK(m->toughness < 1000);
  }
  // Gc = K_IC^2 / E.
  CHECK(materials::glass().toughness == Approx(0.75e6 * 0.75e6 / 69e9).epsilon(1e-12));
  CHECK(materials::ice().toughness == Approx(1e10 / 9.3e9).epsilon(1e-12));
  // The length is the critical distance L = (K_IC / sigma_t)^2 / pi of the preset's own values
  // (Taylor 2007): for concrete K_IC = sqrt(E G_F), i.e. Hillerborg's E G_F / f_t^2 over pi.
  for (const char* name : material_names()) {
    const Material m = material_by_name(name).value();
    CHECK(m.length == Approx(m.youngs_modulus * m.toughness / (m.tensile_strength * m.tensile_strength) / 3.14159265358979).epsilon(1e-9));
  }
  CHECK(materials::glass().length == Approx(0.0884e-3).epsilon(1e-3));
  CHECK(materials::concrete().length == Approx(0.179).epsilon(5e-3));
  // Toughness ordering of the thesis' sweep: concrete-like far above glass.
  CHECK(materials::concrete().toughness > 10 * materials::glass().toughness);
  CHECK(material_by_name("ceramic")->youngs_modulus == materials::porcelain().youngs_modulus);

  Result<Material> unknown = material_by_name("cheese");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().code == ErrorCode::InvalidArgument);
  CHECK(contains(unknown.error().message, "glass"));  // lists the known names
}

TEST_CASE("Lame parameters", "[fem][material]") {
  Material m{200e9, 0.25, 1000, 1};
  const LameParameters l = lame_parameters(m);
  CHECK(l.mu == Approx(80e9));
  CHECK(l.lambda == Approx(80e9));
}
