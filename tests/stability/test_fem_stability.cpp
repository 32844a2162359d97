// The stability suite, FEM stage (issue 8): for each place where a naive method fails, a test
// that shows the failure AND that the library's method does not fail there. Unit-level checks
// of the same methods live in tests/fem (test_rotation, test_quasi_static, test_impact_load);
// these go one step further, to what the failure does to an impact's energy or to the body.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fem/box_mesh.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fem/rotation.hpp"
#include "fracture/fem/volumetric_locking.hpp"
#include "fracture/fracture_body.hpp"

using namespace fracture;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// An oblique, off-centre impact on the top face (z = 0.5) of a 1 x 0.6 x 0.5 m box.
ImpactInput top_impact() {
  ImpactInput in;
  Contact a;
  a.point = Vector3d(0.31, 0.22, 0.5);
  a.impulse = Vector3d(0.3, -0.1, -2.0);
  Contact b;
  b.point = Vector3d(0.62, 0.35, 0.5);
  b.impulse = Vector3d(-0.1, 0.2, -1.0);
  in.contacts = {a, b};
  in.body_velocity = Vector3d(0, 0, -3.0);
  return in;
}

std::vector<double> sorted_volumes(const FractureResult<double>& r) {
  std::vector<double> v;
  for (const auto& p : r.pieces) v.push_back(p.volume);
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("Stability: linear FEM under large rotation - spurious energy and fracture, while corotational is invariant", "[stability][corotational]") {
  // A soft 1 x 0.6 x 0.5 m block (2 MPa: the impact strains reach ~1e-3, so the linear model is
  // exact in the rest frame) hit on its top face, then the same impact on the block rotated by
  // theta about an oblique axis (the forces rotated with it).
  const TetMesh<double> mesh = test::box_mesh(6, 4, 3, 1.0, 0.6, 0.5);
  Material material{2e6, 0.3, 800, 1};
  Result<PreparedBody<double>> body = prepare_body(mesh, material);
  REQUIRE(body.ok());
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), top_impact());
  REQUIRE(load.ok());
  const Vector3d axis = Vector3d(0.3, 1.0, -0.6).normalized();

  SolveSettings corot;
  corot.mode = SolveMode::Corotational;
  corot.tolerance = 1e-12;
  corot.max_iterations = 60;
  auto energy_at = [&](double theta, SolveMode mode, ImpactSolution<double>* out = nullptr) {
    const Matrix3d Q = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    NodalLoad<double> rotated = load->load;
    for (int i = 0; i < mesh.num_nodes(); ++i) rotated.forces.row(i) = (Q * load->load.forces.row(i).transpose()).transpose();
    SolveSettings s = mode == SolveMode::Corotational ? corot : SolveSettings{};
    s.body_rotation = Q;
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), rotated, s);
    REQUIRE(sol.ok());
    if (mode == SolveMode::Corotational) REQUIRE(sol->converged);
    const double E = strain_energy(body.value(), sol.value())->total;
    if (out) *out = std::move(sol.value());
    return E;
  };
  const double E0 = energy_at(0, SolveMode::Corotational), L0 = energy_at(0, SolveMode::Linear);
  CHECK(std::abs(L0 - E0) <= 0.05 * E0);  // unrotated, linear is right: the failure is the rotation alone
  double previous_error = 0;
  for (const double deg : {5.0, 15.0, 30.0, 60.0, 90.0}) {
    const double theta = deg * kPi / 180;
    const double C = energy_at(theta, SolveMode::Corotational), L = energy_at(theta, SolveMode::Linear);
    const double corot_error = std::abs(C - E0) / E0, linear_error = std::abs(L - E0) / E0;
    std::printf("rotation %4.0f deg: corotational E = %.6e J (rel. error %.1e), linear E = %.6e J (rel. error %.3g)\n", deg, C, corot_error, L,
                linear_error);
    CHECK(corot_error <= 1e-8);
    if (deg >= 15) CHECK(linear_error > 0.1);  // the naive model: wrong by more than 10% from 15 degrees on,
    if (deg >= 30) CHECK(linear_error > 0.5);  // by more than half from 30 degrees on
    CHECK(linear_error > previous_error);      // and worse the larger the rotation
    previous_error = linear_error;
  }

  // What it does to the fracture: a toughness at which the unrotated impact gives a few pieces.
  material.toughness = 0.8 * E0 / (3 * 0.6 * 0.5);  // about three cross-sections of crack
  FractureSettings fs;
  fs.tensile_strength = 0;
  fs.seed = 3;
  auto fracture_at = [&](double theta, SolveMode mode) {
    ImpactSolution<double> sol;
    energy_at(theta, mode, &sol);
    Result<StrainEnergy<double>> e = strain_energy(body.value(), sol);
    REQUIRE(e.ok());
    Result<FractureResult<double>> r = fracture_body(body->mesh, e.value(), material, RigidMotion<double>{}, fs);
    REQUIRE(r.ok());
    return std::move(r.value());
  };
  const FractureResult<double> rest = fracture_at(0, SolveMode::Corotational);
  const FractureResult<double> c60 = fracture_at(60 * kPi / 180, SolveMode::Corotational);
  const FractureResult<double> l60 = fracture_at(60 * kPi / 180, SolveMode::Linear);
  std::printf("fracture: %zu pieces unrotated; rotated 60 deg: corotational %zu pieces, linear %zu pieces (E_S %.3g J vs %.3g J)\n",
              rest.pieces.size(), c60.pieces.size(), l60.pieces.size(), c60.strain_energy, l60.strain_energy);
  REQUIRE(rest.fractured);
  CHECK(c60.pieces.size() == rest.pieces.size());
  const std::vector<double> a = sorted_volumes(rest), b = sorted_volumes(c60);
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) CHECK(b[i] == Approx(a[i]).epsilon(1e-9));
  CHECK(l60.pieces.size() != rest.pieces.size());
}

TEST_CASE("Stability: Newton polar decomposition keeps an inverted tet inverted - the SVD restores it", "[stability][rotation]") {
  // One tet whose apex was pushed through its base to half its height (F = diag(1, 1, -0.5)).
  // Relaxing the corotational elastic forces (steepest descent on the element's energy) with the
  // Newton polar factor (a reflection here) drives it to the mirror image of its rest shape, an
  // inverted equilibrium with zero energy that no force will ever undo; with the SVD's proper
  // rotation it returns to its rest shape.
  TetMesh<double> mesh;
  mesh.nodes.resize(4, 3);
  mesh.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.tets.resize(1, 4);
  mesh.tets << 0, 1, 2, 3;
  mesh.update_topology();
  const Material material{1e6, 0.3, 1000, 1};
  Result<TetElements<double>> elements = compute_tet_elements(mesh, material);
  REQUIRE(elements.ok());
  auto relax = [&](bool newton) {
    NodalMatrix<double> u = NodalMatrix<double>::Zero(4, 3);
    u(3, 2) = -1.5;  // apex at z = -0.5
    NodalMatrix<double> f;
    const double step = 0.2 / material.youngs_modulus;  // stable for this element's stiffness
    for (int k = 0; k < 4000; ++k) {
      const Matrix3d F = elements->displacement_gradient(mesh, 0, u) + Matrix3d::Identity();
      std::vector<Matrix3d> R{newton ? detail::newton_polar(F) : polar_rotation(F).rotation};
      elastic_forces(mesh, elements.value(), u, &R, f);
      u -= step * f;  // f is the elastic force on the nodes (the energy's gradient)
    }
    const Matrix3d F = elements->displacement_gradient(mesh, 0, u) + Matrix3d::Identity();
    std::vector<Matrix3d> R{newton ? detail::newton_polar(F) : polar_rotation(F).rotation};
    const double E = strain_energy(mesh, elements.value(), u, &R)->total;
    return std::make_pair(F.determinant(), E);
  };
  // The start: Newton's factor is a reflection, the SVD's a rotation.
  const Matrix3d F0 = Vector3d(1, 1, -0.5).asDiagonal();
  CHECK(detail::newton_polar(F0).determinant() == Approx(-1.0).margin(1e-12));
  CHECK(polar_rotation(F0).rotation.determinant() == Approx(1.0).margin(1e-12));
  const auto [det_newton, E_newton] = relax(true);
  const auto [det_svd, E_svd] = relax(false);
  std::printf("inverted tet relaxed: Newton polar det F = %.4f (energy %.3e J), SVD det F = %.4f (energy %.3e J)\n", det_newton, E_newton, det_svd,
              E_svd);
  CHECK(det_newton == Approx(-1.0).margin(1e-3));     // the mirror image: still inverted...
  CHECK(E_newton <= 1e-9 * material.youngs_modulus);  // ...and it sees no strain at all
  CHECK(det_svd == Approx(1.0).margin(1e-3));         // restored
  CHECK(E_svd <= 1e-9 * material.youngs_modulus);
}

TEST_CASE("Stability: a point load's energy diverges under refinement - the Hertz patch load converges", "[stability][hertz]") {
  // A 0.4 m cube of a soft material hit in the middle of its top face. The Hertz contact radius
  // (about 0.09 m here) is resolved by the meshes, so the patch is the physical one (not widened
  // to a triangle) and the energy converges; the same force on the nearest node grows like 1/h.
  const double L = 0.4;
  const Material foam{1e6, 0.3, 100, 1};
  ImpactInput in;
  Contact c;
  c.point = Vector3d(L / 2 + 0.013, L / 2 - 0.007, L);  // off the lattice nodes
  c.impulse = Vector3d(0, 0, -0.4);
  in.contacts = {c};
  in.contact_time = 1e-4;  // fixed: only the distribution changes
  const int res[4] = {6, 9, 12, 15};
  double patch[4], point[4];
  for (int k = 0; k < 4; ++k) {
    const TetMesh<double> mesh = test::box_mesh(res[k], res[k], res[k], L, L, L);
    Result<PreparedBody<double>> body = prepare_body(mesh, foam);
    REQUIRE(body.ok());
    for (const LoadDistribution d : {LoadDistribution::HertzPatch, LoadDistribution::Point}) {
      ImpactLoadSettings ls;
      ls.distribution = d;
      Result<ImpactLoad<double>> load = make_impact_load(body.value(), in, ls);
      REQUIRE(load.ok());
      if (d == LoadDistribution::HertzPatch && k >= 1) CHECK_FALSE(load->patches[0].patch_clamped);
      Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load);
      REQUIRE(sol.ok());
      (d == LoadDistribution::Point ? point : patch)[k] = strain_energy(body.value(), sol.value())->total;
      if (d == LoadDistribution::HertzPatch)
        std::printf("%2d^3 cubes (%5d tets): Hertz radius %.4f m over %d nodes: patch E = %.5e J", res[k], mesh.num_tets(),
                    load->patches[0].patch_radius, load->patches[0].nodes, patch[k]);
    }
    std::printf(", point E = %.5e J\n", point[k]);
  }
  // The patch energy wobbles by a few percent as the nodes inside the patch change; it has no trend.
  const double patch_spread = std::max({patch[1], patch[2], patch[3]}) / std::min({patch[1], patch[2], patch[3]}) - 1;
  std::printf("patch: spread %.2f%% over the three finest meshes; point: x%.2f, x%.2f, x%.2f per refinement\n", 100 * patch_spread,
              point[1] / point[0], point[2] / point[1], point[3] / point[2]);
  CHECK(patch_spread < 0.05);
  for (int k = 1; k < 4; ++k) CHECK(point[k] > 1.15 * point[k - 1]);  // no limit: E ~ 1/h
  CHECK(point[3] > 2 * patch[3]);
}

TEST_CASE("Stability: nu close to 0.5 locks linear tets - detected and reported", "[stability][locking]") {
  // A cantilever (1 x 0.1 x 0.1 m, clamped at x = 0, a shear load at the tip) on linear tets: at
  // nu = 0.3 the tip deflection has the mesh's usual bending error (about half of Timoshenko's
  // on this coarse mesh); at nu = 0.499 the discrete incompressibility makes it 20x stiffer still.
  const double Lb = 1.0, b = 0.1, P = 100.0;
  const TetMesh<double> mesh = test::box_mesh(20, 2, 2, Lb, b, b);
  auto deflection_ratio = [&](double nu, std::vector<Warning>* warnings) {
    const Material mat{70e9, nu, 2700, 10};
    const double I = b * b * b * b / 12, A = b * b, G = mat.youngs_modulus / (2 * (1 + nu));
    const double kappa = 10 * (1 + nu) / (12 + 11 * nu);
    const double timoshenko = P * Lb * Lb * Lb / (3 * mat.youngs_modulus * I) + P * Lb / (kappa * G * A);
    Result<PreparedBody<double>> body = prepare_body(mesh, mat, PrepareSettings{{}, {-1, -1, -1}, false});
    REQUIRE(body.ok());
    if (warnings) *warnings = body->warnings;
    NodalLoad<double> load;
    load.forces.setZero(mesh.num_nodes(), 3);
    std::vector<int> tip;
    for (int i = 0; i < mesh.num_nodes(); ++i) {
      if (mesh.nodes(i, 0) == 0) load.fixed_nodes.push_back(i);
      if (mesh.nodes(i, 0) == Lb) tip.push_back(i);
    }
    for (const int i : tip) load.forces(i, 2) = -P / static_cast<double>(tip.size());
    Result<ImpactSolution<double>> sol = solve_impact(body.value(), load);
    REQUIRE(sol.ok());
    double w = 0;
    for (const int i : tip) w -= sol->displacements(i, 2) / static_cast<double>(tip.size());
    return w / timoshenko;
  };
  std::vector<Warning> ok_warnings, locked_warnings;
  const double ratio_ok = deflection_ratio(0.3, &ok_warnings);
  const double ratio_locked = deflection_ratio(0.499, &locked_warnings);
  std::vector<Warning> threshold_warnings;
  const double ratio_threshold = deflection_ratio(0.45, &threshold_warnings);
  std::printf("cantilever tip deflection / Timoshenko at nu 0.45 (the warning threshold): %.3f\n", ratio_threshold);
  CHECK(threshold_warnings.size() == 1);
  std::printf("cantilever tip deflection / Timoshenko: nu 0.3 -> %.3f, nu 0.499 -> %.3f (%zu warning%s: %s)\n", ratio_ok, ratio_locked,
              locked_warnings.size(), locked_warnings.size() == 1 ? "" : "s", locked_warnings.empty() ? "" : locked_warnings[0].message.c_str());
  // The naive result: locked, far too stiff, and nothing says so unless it is detected.
  CHECK(ratio_ok > 0.4);  // a coarse mesh (2 x 2 cubes across): linear tets are stiff in bending at any nu
  CHECK(ratio_locked < 0.2 * ratio_ok);
  // The library: the condition is detected and reported with the body.
  CHECK(ok_warnings.empty());
  REQUIRE(locked_warnings.size() == 1);
  CHECK(locked_warnings[0].code == WarningCode::VolumetricLocking);
  CHECK(locked_warnings[0].message.find("volumetric locking") != std::string::npos);
  CHECK(volumetric_locking(materials::glass()).at_risk == false);
  CHECK(volumetric_locking(materials::pmma()).at_risk == false);
  CHECK(volumetric_locking(Material{1e9, 0.45, 1000, 1}).at_risk);
  CHECK(volumetric_locking(Material{1e9, 0.4999, 1000, 1}).lambda_over_mu == Approx(4999).epsilon(1e-6));
}
