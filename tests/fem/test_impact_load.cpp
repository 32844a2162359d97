// Impact loads: Hertz contact time (against the Hertz impact ODE), patch force and moment,
// curvature estimate, and point load versus patch load under mesh refinement.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "fem/box_mesh.hpp"
#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/kinetic_energy_share.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/hertz_contact.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/quasi_static_solve.hpp"

using namespace fracture;
using Eigen::Vector3d;

TEST_CASE("Hertz contact time matches the integrated Hertz impact", "[fem][hertz]") {
  // m x'' = -k x^(3/2), k = 4/3 E* sqrt(R*), from x = 0 at speed v until the bodies separate.
  const double m = 0.3, E = 5e10, R = 0.02, v = 2.0;
  const double k = 4.0 / 3.0 * E * std::sqrt(R);
  double x = 0, u = v, t = 0;
  const double dt = 1e-9;
  auto acc = [&](double xx) { return xx > 0 ? -k / m * std::pow(xx, 1.5) : 0.0; };
  while (true) {  // RK4
    const double k1x = u, k1u = acc(x);
    const double k2x = u + 0.5 * dt * k1u, k2u = acc(x + 0.5 * dt * k1x);
    const double k3x = u + 0.5 * dt * k2u, k3u = acc(x + 0.5 * dt * k2x);
    const double k4x = u + dt * k3u, k4u = acc(x + dt * k3x);
    x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    u += dt / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    t += dt;
    if (x <= 0 && u < 0) break;
  }
  const double tc = hertz_contact_time(m, E, R, v);
  std::printf("Hertz impact: integrated duration %.6e s, formula %.6e s\n", t, tc);
  CHECK(tc == Approx(t).epsilon(2e-3));
  CHECK(hertz_effective_modulus(70e9, 0.2, std::numeric_limits<double>::infinity(), 0.3) == Approx(70e9 / 0.96));
  CHECK(reduced_mass(2.0, std::numeric_limits<double>::infinity()) == 2.0);
  CHECK(reduced_mass(2.0, 2.0) == 1.0);
  CHECK(hertz_contact_radius(100.0, 0.01, 1e10) == Approx(std::cbrt(3 * 100.0 * 0.01 / 4e10)));
  // The energy cap's share: by compliance; all of it against a rigid or unknown counterpart.
  const Material glass = materials::glass(), pmma = materials::pmma();
  CHECK(kinetic_energy_share(10.0, glass, std::nullopt) == 10.0);
  CHECK(kinetic_energy_share(10.0, glass, glass) == Approx(5.0).epsilon(1e-15));
  const double c_glass = (1 - 0.23 * 0.23) / 69e9, c_pmma = (1 - 0.37 * 0.37) / 3e9;
  CHECK(kinetic_energy_share(10.0, glass, pmma) == Approx(10.0 * c_glass / (c_glass + c_pmma)).epsilon(1e-12));
  CHECK(kinetic_energy_share(10.0, glass, pmma) + kinetic_energy_share(10.0, pmma, glass) == Approx(10.0).epsilon(1e-12));
}

TEST_CASE("patch load keeps force and moment exactly and reaches several nodes", "[fem][impact_load]") {
  const TetMesh<double> mesh = test::box_mesh(6, 6, 4, 1.0, 1.0, 0.6);
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::porcelain());
  REQUIRE(body.ok());
  ImpactInput in;
  Contact c;
  c.point = Vector3d(0.43, 0.58, 0.61);  // slightly off the surface: projected onto z = 0.6
  c.impulse = Vector3d(0.4, -0.3, -3.0);
  in.contacts = {c};
  in.body_velocity = Vector3d(0.1, 0, 2.5);
  ImpactLoadSettings settings;
  settings.boundary = BoundaryCondition::LocalRadius;  // no inertial loads: the contact load alone
  settings.local_radius = 0.5;
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), in, settings);
  REQUIRE(load.ok());
  const ContactPatch& p = load->patches.at(0);
  CHECK(p.point.z() == Approx(0.6));
  CHECK(p.projection_distance == Approx(0.01));
  CHECK(p.normal.isApprox(Vector3d(0, 0, -1)));
  CHECK(p.patch_clamped);  // the Hertz radius of a porcelain contact is far below a triangle
  CHECK(p.nodes >= 3);
  CHECK(p.contact_time > 0);
  CHECK(p.force.isApprox(c.impulse / p.contact_time));
  CHECK_FALSE(p.speed_from_impulse);
  CHECK(p.approach_speed == Approx(2.5));
  Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
  int loaded = 0;
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vector3d f = load->load.forces.row(i).transpose();
    if (f.norm() > 0) ++loaded;
    F += f;
    M += (Vector3d(mesh.nodes.row(i).transpose()) - p.point).cross(f);
  }
  CHECK((F - p.force).norm() <= 1e-12 * p.force.norm());
  CHECK(M.norm() <= 1e-12 * p.force.norm() * p.patch_radius);
  CHECK(loaded == p.nodes);
  std::printf("patch: t_c %.3e s, Hertz radius %.3e m, used %.3e m over %d nodes, R_body %.3f m\n", p.contact_time, p.hertz_radius, p.patch_radius,
              p.nodes, p.radius_of_curvature);
  // A flat face: the radius estimate falls back to half the body size.
  CHECK(p.radius_of_curvature == Approx(0.5 * body->size));

  // A user patch radius larger than a triangle is used as given.
  in.patch_radius = 0.3;
  Result<ImpactLoad<double>> wide = make_impact_load(body.value(), in, settings);
  REQUIRE(wide.ok());
  CHECK(wide->patches[0].patch_radius == 0.3);
  CHECK_FALSE(wide->patches[0].patch_clamped);
  CHECK(wide->patches[0].nodes > p.nodes);

  // Without a velocity the approach speed is estimated from the impulse.
  in.body_velocity.setZero();
  Result<ImpactLoad<double>> est = make_impact_load(body.value(), in, settings);
  REQUIRE(est.ok());
  CHECK(est->patches[0].speed_from_impulse);
  CHECK(est->patches[0].approach_speed == Approx(3.0 / est->patches[0].effective_mass));

  // A contact that transmitted nothing loads nothing: the load is the other contact's alone.
  ImpactInput with_idle = in;
  with_idle.contacts.push_back(in.contacts[0]);
  with_idle.contacts.back().impulse.setZero();
  Result<ImpactLoad<double>> idle = make_impact_load(body.value(), with_idle, settings);
  REQUIRE(idle.ok());
  CHECK(idle->patches.size() == 1);
  CHECK((idle->load.forces - est->load.forces).cwiseAbs().maxCoeff() == 0);
  // An impulse along the surface only (friction without a normal impulse, as ODE can report),
  // no approach: its magnitude gives the speed scale, so a finite Hertz contact time.
  ImpactInput sliding = in;
  sliding.contacts[0].impulse = Vector3d(2.0, 0, 0);  // the contact normal is -z
  Result<ImpactLoad<double>> slide = make_impact_load(body.value(), sliding, settings);
  REQUIRE(slide.ok());
  CHECK(slide->patches[0].speed_from_impulse);
  CHECK(slide->patches[0].approach_speed == Approx(2.0 / slide->patches[0].effective_mass));
  CHECK(std::isfinite(slide->patches[0].contact_time));
  CHECK(slide->patches[0].contact_time > 0);
  CHECK(slide->load.forces.allFinite());

  // Bad inputs.
  ImpactInput empty;
  CHECK(make_impact_load(body.value(), empty).error().code == ErrorCode::InvalidArgument);
  ImpactInput zero = in;
  zero.contacts[0].impulse.setZero();
  CHECK(make_impact_load(body.value(), zero).error().code == ErrorCode::InvalidArgument);
  ImpactInput nan = in;
  nan.contacts[0].point.x() = std::nan("");
  CHECK(make_impact_load(body.value(), nan).error().code == ErrorCode::NonFiniteValue);
}

TEST_CASE("the curvature estimate finds the radius of a ball", "[fem][impact_load]") {
  // A ball of radius 0.5 m: a cube mesh with every node pushed radially so that the cube's
  // surface lands on the sphere (interior nodes scaled alike, which keeps the tets positive).
  TetMesh<double> mesh = test::box_mesh(12, 12, 12, 2.0, 2.0, 2.0);
  for (int i = 0; i < mesh.num_nodes(); ++i) {
    const Vector3d q = mesh.nodes.row(i).transpose() - Vector3d::Ones();
    const double r2 = q.norm(), rinf = q.cwiseAbs().maxCoeff();
    mesh.nodes.row(i) = (r2 > 0 ? Vector3d(q * (0.5 * rinf / r2)) : Vector3d::Zero()).transpose();
  }
  Result<PreparedBody<double>> body = prepare_body(mesh, materials::glass());
  REQUIRE(body.ok());
  ImpactInput in;
  Contact c;
  c.point = Vector3d(0.1, 0.05, -0.6);
  c.impulse = Vector3d(0, 0, 0.5);
  in.contacts = {c};
  Result<ImpactLoad<double>> load = make_impact_load(body.value(), in);
  REQUIRE(load.ok());
  std::printf("ball of radius 0.5 m: estimated local radius %.3f m\n", load->patches[0].radius_of_curvature);
  CHECK(load->patches[0].radius_of_curvature == Approx(0.5).epsilon(0.25));
}

TEST_CASE("point load energy keeps growing under refinement while the patch load converges", "[fem][impact_load][refinement]") {
  const double L = 0.4;
  ImpactInput in;
  Contact c;
  c.point = Vector3d(L / 2, L / 2, L);
  c.impulse = Vector3d(0, 0, -2.0);
  in.contacts = {c};
  in.contact_time = 1e-4;      // fixed, so that only the distribution changes
  in.patch_radius = 0.25 * L;  // covers several nodes on the two finest meshes (29 and 45)
  double patch[3], point[3];
  const int res[3] = {8, 12, 16};
  for (int k = 0; k < 3; ++k) {
    const TetMesh<double> mesh = test::box_mesh(res[k], res[k], res[k], L, L, L);
    Result<PreparedBody<double>> body = prepare_body(mesh, materials::glass());
    REQUIRE(body.ok());
    for (const LoadDistribution d : {LoadDistribution::HertzPatch, LoadDistribution::Point}) {
      ImpactLoadSettings ls;
      ls.distribution = d;
      Result<ImpactLoad<double>> load = make_impact_load(body.value(), in, ls);
      REQUIRE(load.ok());
      CHECK(load->net_force_rel <= 1e-12);
      Result<ImpactSolution<double>> sol = solve_impact(body.value(), load->load);
      REQUIRE(sol.ok());
      const double E = strain_energy(body.value(), sol.value())->total;
      (d == LoadDistribution::Point ? point : patch)[k] = E;
    }
    std::printf("refinement %2d^3 cubes (%6d tets): patch energy %.6e J, point energy %.6e J\n", res[k], 6 * res[k] * res[k] * res[k], patch[k],
                point[k]);
  }
  const double patch_change = std::abs(patch[2] - patch[1]) / patch[2];
  std::printf("patch change between the two finest: %.2f%%; point growth %.2fx, %.2fx\n", 100 * patch_change, point[1] / point[0],
              point[2] / point[1]);
  CHECK(patch_change < 0.05);
  // A point load in 3-D elasticity has unbounded energy: on linear tets it grows like 1/h.
  CHECK(point[1] > 1.2 * point[0]);
  CHECK(point[2] > 1.2 * point[1]);
}

TEST_CASE("energy cap: E_S never exceeds the kinetic energy removed", "[energy][cap]") {
  EnergyCap cap = cap_strain_energy(10.0, 4.0);
  CHECK(cap.capped);
  CHECK(cap.energy == 4.0);
  CHECK(cap.energy_scale == Approx(0.4));
  CHECK(cap.displacement_scale == Approx(std::sqrt(0.4)));
  cap = cap_strain_energy(3.0, 4.0);
  CHECK_FALSE(cap.capped);
  CHECK(cap.energy == 3.0);
  CHECK(cap.energy_scale == 1.0);
  cap = cap_strain_energy(3.0, -1.0);  // the collision added energy: nothing for fracture
  CHECK(cap.capped);
  CHECK(cap.energy == 0.0);
  // Applied to a field: energies by the energy scale, stresses by its square root.
  StrainEnergy<double> field;
  field.energy = Eigen::VectorXd::Constant(2, 5.0);
  field.energy_density = Eigen::VectorXd::Constant(2, 50.0);
  field.total = 10.0;
  field.stress.assign(2, Eigen::Matrix3d::Identity() * 1e6);
  field.strain.assign(2, Eigen::Matrix3d::Identity() * 1e-4);
  field.max_principal_stress = 1e6;
  apply_energy_cap(cap_strain_energy(10.0, 4.0), field);
  CHECK(field.total == 4.0);
  CHECK(field.energy.sum() == Approx(4.0));
  CHECK(field.energy_density(0) == Approx(20.0));
  CHECK(field.stress[1](0, 0) == Approx(1e6 * std::sqrt(0.4)));
  CHECK(field.strain[0](2, 2) == Approx(1e-4 * std::sqrt(0.4)));
  CHECK(field.max_principal_stress == Approx(1e6 * std::sqrt(0.4)));
  apply_energy_cap(cap_strain_energy(3.0, 4.0), field);  // under the budget: unchanged
  CHECK(field.total == 4.0);
  // Kinetic energy lost by a box dropped flat on the ground: m v^2 / 2 for a plastic impact.
  const TetMesh<double> mesh = test::box_mesh(2, 2, 2, 1.0, 1.0, 1.0);
  Result<PreparedBody<double>> body = prepare_body(mesh, Material{1e9, 0.3, 1000, 1});
  REQUIRE(body.ok());
  ImpactInput in;
  Contact k;
  k.point = Vector3d(0.5, 0.5, 0);
  k.impulse = Vector3d(0, 0, 1000 * 3.0);  // m = 1000 kg stopped from 3 m/s
  in.contacts = {k};
  in.body_velocity = Vector3d(0, 0, -3.0);
  CHECK(body_kinetic_energy_loss(body.value(), in) == Approx(0.5 * 1000 * 9.0));
  in.body_velocity.setZero();
  CHECK(std::isinf(body_kinetic_energy_loss(body.value(), in)));
}
