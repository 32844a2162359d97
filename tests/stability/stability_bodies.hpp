#pragma once
// Bodies and impacts shared by the stability tests: a 0.3 m glass spot (about 3000 tets, y up as
// in the OBJ) and the impact of landing on its underside at a given speed.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fracture/break_body.hpp"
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

/// break_body on the landing `in`: the energy capped at the kinetic energy the landing removed
/// (unless `cap` is false), the parent at rest after it (fully inelastic), as FractureSystem does.
/// The one contact as given (ContactShare::Engine): these tests are about the stages after the
/// load (the stiffness share would find the whole underside on the flat ground).
inline fracture::BrokenBody land(const fracture::PreparedBody<double>& body, const fracture::ImpactInput& in, const fracture::FractureSettings& fs,
                                 bool cap = true) {
  fracture::BreakInput input;
  input.impact = in;
  input.motion.center = body.mass.center;
  input.kinetic_energy_removed = 0.5 * body.mass.mass * in.body_velocity.squaredNorm();
  fracture::BreakSettings settings;
  settings.load.share = fracture::ContactShare::Engine;
  settings.cap_energy = cap;
  settings.fracture = fs;
  settings.collision_shapes = false;
  fracture::BreakScratch scratch;
  auto broken = fracture::break_body(body, input, settings, scratch);
  REQUIRE(broken.ok());
  return std::move(broken.value());
}

}  // namespace stability
