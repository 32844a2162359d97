#pragma once
// Invariants every fracture must satisfy, shared by the fracture tests.
#include <catch2/catch.hpp>

#include <map>

#include "fracture/fracture_body.hpp"

namespace fracture_test {

// Closed, edge- and vertex-manifold, consistently oriented, outward (positive volume).
inline bool surface_ok(const fracture::TriMesh<double>& s) {
  std::map<std::pair<int, int>, int> directed;
  double volume = 0;
  for (int f = 0; f < s.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) ++directed[{s.faces(f, k), s.faces(f, (k + 1) % 3)}];
    volume += s.vertices.row(s.faces(f, 0)).dot(s.vertices.row(s.faces(f, 1)).cross(s.vertices.row(s.faces(f, 2)))) / 6;
  }
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1) return false;
  // The faces around every vertex form one fan (one cycle of link edges).
  std::map<int, std::map<int, int>> link;
  for (int f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) link[s.faces(f, k)][s.faces(f, (k + 1) % 3)] = s.faces(f, (k + 2) % 3);
  for (const auto& [v, next] : link) {
    size_t steps = 0;
    const int start = next.begin()->first;
    int at = start;
    do {
      at = next.at(at);
      ++steps;
    } while (at != start && steps <= next.size());
    if (steps != next.size()) return false;
  }
  return volume > 0;
}

inline double kinetic_energy(const fracture::FractureResult<double>& r) {
  double k = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i)
    k += 0.5 * r.mass[i].mass * r.linear_velocity[i].squaredNorm() + 0.5 * r.angular_velocity[i].dot(r.mass[i].inertia * r.angular_velocity[i]);
  return k;
}

// Volumes, momenta, the energy balance, closed pieces and the minimum volume.
inline void check_fracture_invariants(const fracture::TetMesh<double>& body, double density, const fracture::RigidMotion<double>& motion,
                                      const fracture::FractureResult<double>& r, double min_piece_volume) {
  const auto parent = fracture::mass_properties(body, density);
  REQUIRE(r.fractured);
  REQUIRE(r.pieces.size() >= 2);
  CHECK(r.fracture_energy <= r.available_energy * (1 + 1e-12));
  double volume = 0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero(), angular = Eigen::Vector3d::Zero();
  int bad_surfaces = 0, small = 0, inverted = 0;
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    volume += r.pieces[i].volume;
    small += r.pieces[i].volume < min_piece_volume * (1 - 1e-12);
    bad_surfaces += !surface_ok(r.pieces[i].surface);
    inverted += fracture::tet_quality(r.pieces[i].mesh).inverted;
    const auto& m = r.mass[i];
    momentum += m.mass * r.linear_velocity[i];
    angular += m.center.cross(m.mass * r.linear_velocity[i]) + m.inertia * r.angular_velocity[i];
  }
  CHECK(bad_surfaces == 0);
  CHECK(small == 0);
  CHECK(inverted == 0);
  CHECK(std::abs(volume / parent.volume - 1) < 1e-12);
  const Eigen::Vector3d p0 = parent.mass * motion.linear_velocity;
  const Eigen::Vector3d l0 = parent.center.cross(p0) + parent.inertia * motion.angular_velocity;
  const double p_scale = std::max(p0.norm(), 1e-300), l_scale = std::max(l0.norm(), 1e-300);
  CHECK((momentum - p0).norm() <= 1e-9 * p_scale);
  CHECK((angular - l0).norm() <= 1e-9 * l_scale);
  const double ke0 =
      0.5 * parent.mass * motion.linear_velocity.squaredNorm() + 0.5 * motion.angular_velocity.dot(parent.inertia * motion.angular_velocity);
  const double released = r.strain_energy - r.fracture_energy;
  // The energy ledger: the pieces gain exactly what the result says, the rest of E_S - E_F is
  // dissipated, and no speed exceeds the elastic bound plus the common momentum correction.
  const double tolerance = 1e-9 * std::max(released, ke0);
  CHECK(std::abs(kinetic_energy(r) - ke0 - r.kinetic_energy_gain) <= tolerance);
  CHECK(std::abs(r.kinetic_energy_gain + r.dissipated_energy - released) <= tolerance);
  CHECK(r.kinetic_energy_gain <= released + tolerance);
  CHECK(r.max_relative_speed <= r.elastic_speed_bound + r.correction_speed + 1e-9);
  CHECK(std::abs(r.tau_b) <= 1e-9 * std::sqrt(std::max(r.tau_a * released, 1e-300)));
}

}  // namespace fracture_test
