// local_energy_limit: each piece held to its own energy, momentum exact, Delta KE within the sum
// of the budgets (velocity/local_energy_limit.hpp).
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <vector>

#include "fracture/velocity/local_energy_limit.hpp"

namespace {

using Vec3 = Eigen::Vector3d;

// A solid sphere's mass properties (kg, m): I = 2/5 m r^2.
fracture::MassProperties<double> ball(double mass, double radius, const Vec3& center) {
  fracture::MassProperties<double> m;
  m.mass = mass;
  m.center = center;
  m.inertia = Eigen::Matrix3d::Identity() * 0.4 * mass * radius * radius;
  return m;
}

struct Totals {
  Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();  // angular about the origin
  double kinetic = 0;
};

Totals totals(const std::vector<fracture::MassProperties<double>>& mass, const std::vector<Vec3>& v, const std::vector<Vec3>& w) {
  Totals t;
  for (size_t d = 0; d < mass.size(); ++d) {
    t.momentum += mass[d].mass * v[d];
    t.angular += mass[d].center.cross(mass[d].mass * v[d]) + mass[d].inertia * w[d];
    t.kinetic += 0.5 * mass[d].mass * v[d].squaredNorm() + 0.5 * w[d].dot(mass[d].inertia * w[d]);
  }
  return t;
}

}  // namespace

TEST_CASE("A crumb with no energy of its own is held, momentum stays exact and Delta KE within the budgets", "[fracture][velocity]") {
  // Two halves pushed apart by 1 J each, and a 1 g crumb the tau share would fling at 300 m/s.
  fracture::RigidMotion<double> parent;
  parent.linear_velocity = Vec3(0.3, -4.0, 0.1);
  parent.angular_velocity = Vec3(0.5, 0.0, -1.0);
  parent.center = Vec3(0.01, 0.02, -0.03);
  std::vector<fracture::MassProperties<double>> mass = {ball(1.0, 0.05, Vec3(-0.05, 0, 0)), ball(1.0, 0.05, Vec3(0.05, 0, 0)),
                                                        ball(0.001, 0.005, Vec3(0, 0.06, 0))};
  auto rigid = [&](const Vec3& c) { return Vec3(parent.linear_velocity + parent.angular_velocity.cross(c - parent.center)); };
  std::vector<Vec3> v(3), w(3, parent.angular_velocity);
  v[0] = rigid(mass[0].center) + Vec3(-1.4142135623730951, 0, 0);
  v[1] = rigid(mass[1].center) + Vec3(1.4142135623730951, 0, 0);
  v[2] = rigid(mass[2].center) + Vec3(0, 300, 0);
  const Totals before = totals(mass, v, w);
  const std::vector<double> budget = {2.0, 2.0, 0.0};

  const fracture::LocalEnergyLimit limit = fracture::local_energy_limit(mass, parent, budget, v, w);
  const Totals after = totals(mass, v, w);
  CHECK(limit.limited_pieces == 1);
  // The crumb's 45 J were not the pieces' to give: its push is gone, and the common correction
  // returns the momentum it carried to all pieces.
  Totals parent_only;
  {
    std::vector<Vec3> vp, wp(3, parent.angular_velocity);
    for (const auto& m : mass) vp.push_back(rigid(m.center));
    parent_only = totals(mass, vp, wp);
  }
  CHECK((after.momentum - parent_only.momentum).norm() <= 1e-12);
  CHECK((after.angular - parent_only.angular).norm() <= 1e-12);
  CHECK(after.kinetic - parent_only.kinetic == Approx(limit.kinetic_energy_gain).epsilon(1e-12));
  CHECK(limit.kinetic_energy_gain <= 4.0 + 1e-12);
  CHECK(limit.kinetic_energy_gain < before.kinetic - parent_only.kinetic);
  CHECK((v[2] - rigid(mass[2].center)).norm() <= limit.correction_speed + 1e-12);
  CHECK(limit.max_relative_speed < 2.0);
}

TEST_CASE("Pieces within their budgets keep the tau velocities", "[fracture][velocity]") {
  fracture::RigidMotion<double> parent;
  parent.linear_velocity = Vec3(1, 2, 3);
  std::vector<fracture::MassProperties<double>> mass = {ball(2.0, 0.05, Vec3(-0.05, 0, 0)), ball(2.0, 0.05, Vec3(0.05, 0, 0))};
  std::vector<Vec3> v = {Vec3(0, 2, 3), Vec3(2, 2, 3)}, w(2, Vec3::Zero());
  const std::vector<Vec3> v0 = v;
  const fracture::LocalEnergyLimit limit = fracture::local_energy_limit(mass, parent, {1.0 + 1e-9, 1.0 + 1e-9}, v, w);
  CHECK(limit.limited_pieces == 0);
  CHECK((v[0] - v0[0]).norm() <= 1e-14);
  CHECK((v[1] - v0[1]).norm() <= 1e-14);
  CHECK(limit.kinetic_energy_gain == Approx(2.0).epsilon(1e-12));
}
