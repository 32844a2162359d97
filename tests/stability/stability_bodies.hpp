#pragma once
// Bodies and impacts shared by the stability tests: a 0.3 m glass spot (about 3000 tets, y up as
// in the OBJ) and the impact of landing on its underside at a given speed.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fracture_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"

namespace stability {

/// The bundled spot scaled to `size` (m, largest extent), centred, meshed with about `tets` tets.
inline fracture::TetMesh<double> spot_mesh(double size = 0.3, int tets = 3000) {
  auto surface = fracture::read_obj(std::string(FRACTURE_ASSETS_DIR) + "/spot.obj");
  REQUIRE(surface.ok());
  fracture::TriMesh<double> s = surface.value();
  const Eigen::RowVector3d lo = s.vertices.colwise().minCoeff(), hi = s.vertices.colwise().maxCoeff();
  s.vertices = (s.vertices.rowwise() - 0.5 * (lo + hi)) * (size / (hi - lo).maxCoeff());
  fracture::TetrahedralizeSettings t;
  t.target_tets = tets;
  t.measure = false;
  auto mesh = fracture::tetrahedralize(s, t);
  REQUIRE(mesh.ok());
  return mesh.value();
}

/// A glass spot of 0.3 m, prepared once.
inline const fracture::PreparedBody<double>& glass_spot() {
  static const fracture::PreparedBody<double> body = [] {
    auto b = fracture::prepare_body(spot_mesh(), fracture::materials::glass());
    REQUIRE(b.ok());
    return std::move(b.value());
  }();
  return body;
}

/// The body landing on a static rigid ground at `speed` (m/s) on its lowest node (along -y),
/// fully inelastic: impulse m v. contact_time > 0 replaces the Hertz contact time.
inline fracture::ImpactInput landing(const fracture::PreparedBody<double>& body, double speed, double contact_time = 0) {
  int lowest = 0;
  body.mesh.nodes.col(1).minCoeff(&lowest);
  fracture::ImpactInput in;
  fracture::Contact c;
  c.point = body.mesh.nodes.row(lowest).transpose();
  c.impulse = Eigen::Vector3d(0, body.mass.mass * speed, 0);
  in.contacts = {c};
  in.body_velocity = Eigen::Vector3d(0, -speed, 0);
  in.contact_time = contact_time;
  return in;
}

/// Load, solve, energy (capped at the kinetic energy the landing removed, as FractureSystem does).
struct Solved {
  fracture::StrainEnergy<double> energy;
  double uncapped = 0;      ///< E_S of the solve (J)
  double contact_time = 0;  ///< t_c used (s)
};
inline Solved solve(const fracture::PreparedBody<double>& body, const fracture::ImpactInput& in, bool cap = true) {
  auto load = fracture::make_impact_load(body, in);
  REQUIRE(load.ok());
  auto sol = fracture::solve_impact(body, load->load);
  REQUIRE(sol.ok());
  auto e = fracture::strain_energy(body, sol.value());
  REQUIRE(e.ok());
  Solved out{std::move(e.value()), 0, load->patches[0].contact_time};
  out.uncapped = out.energy.total;
  if (cap) {
    const double removed = 0.5 * body.mass.mass * in.body_velocity.squaredNorm();
    fracture::apply_energy_cap(fracture::cap_strain_energy(out.energy.total, removed), out.energy);
  }
  return out;
}

/// The parent's motion after a fully inelastic landing (at rest), as FractureSystem passes it.
inline fracture::RigidMotion<double> landed(const fracture::PreparedBody<double>& body) {
  fracture::RigidMotion<double> m;
  m.center = body.mass.center;
  return m;
}

}  // namespace stability
