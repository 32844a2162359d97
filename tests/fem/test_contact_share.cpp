// ContactShare::Stiffness: an impact's force shared among simultaneous contact regions by the
// body's own stiffness. Checked against statics (the lever rule where two regions make the share
// determinate), symmetry, the engine's split (which must not matter), rigid compatibility of the
// patches, one-sided contact and the rigid-body motion of a single off-centre contact.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cstdio>

#include "fem/box_mesh.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/quasi_static_solve.hpp"

using namespace fracture;
using Eigen::Vector3d;

namespace {

// A 1 m x 0.2 m x 0.2 m glass beam; its centre of mass is (0.5, 0.1, 0.1).
const PreparedBody<double>& beam() {
  static const PreparedBody<double> body = prepare_body(test::box_mesh(20, 4, 4, 1.0, 0.2, 0.2), materials::glass()).value();
  return body;
}

// Contacts on the bottom face (z = 0) at these x (y = 0.1), the body falling at 2 m/s; impulses
// along +z (received from the counterpart: a few posts, not a flat ground) split as given.
ImpactInput landing(const std::vector<double>& xs, const std::vector<double>& impulses) {
  ImpactInput in;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    Contact c;
    c.point = Vector3d(xs[k], 0.1, 0);
    c.impulse = Vector3d(0, 0, impulses[k]);
    in.contacts.push_back(c);
  }
  in.body_velocity = Vector3d(0, 0, -2);
  in.flat_counterpart = false;  // the points as given (the flat ground would hold the whole face)
  return in;
}

double normal_share(const ImpactLoad<double>& load, std::size_t k) { return load.patches.at(k).force.z() / load.applied_force.z(); }

}  // namespace

TEST_CASE("stiffness share: two regions follow the lever rule", "[fem][impact_load][share]") {
  // The resultant passes under the centre (x = 0.5, between the regions): statics alone fixes
  // the normal forces, 0.1/0.4 and 0.3/0.4 of the total.
  Result<ImpactLoad<double>> load = make_impact_load(beam(), landing({0.2, 0.6}, {1.0, 1.0}));
  REQUIRE(load.ok());
  REQUIRE(load->patches.size() == 2);
  CHECK(load->share == ContactShare::Stiffness);
  CHECK(load->share_solves == 7);
  CHECK(normal_share(load.value(), 0) == Approx(0.25).margin(1e-9));
  CHECK(normal_share(load.value(), 1) == Approx(0.75).margin(1e-9));
  CHECK(load->action_point.x() == Approx(0.5).margin(1e-6));
  CHECK(load->angular_acceleration.norm() <= 1e-9 * load->rigid_acceleration.norm());
  CHECK(load->net_force_rel <= 1e-12);
  CHECK(load->net_moment_rel <= 1e-12);
}

TEST_CASE("stiffness share: the engine's split of the impulse does not matter", "[fem][impact_load][share]") {
  const std::vector<double> xs = {0.05, 0.3, 0.7, 0.95};
  // Splits with exact sums: the same total impulse to the last bit.
  const std::vector<std::vector<double>> splits = {{2, 2, 2, 2}, {5, 1, 1, 1}, {4, 0.5, 3, 0.5}};
  Result<ImpactLoad<double>> first = make_impact_load(beam(), landing(xs, splits[0]));
  REQUIRE(first.ok());
  REQUIRE(first->patches.size() == 4);
  for (std::size_t s = 1; s < splits.size(); ++s) {
    Result<ImpactLoad<double>> other = make_impact_load(beam(), landing(xs, splits[s]));
    REQUIRE(other.ok());
    CHECK((other->load.forces - first->load.forces).cwiseAbs().maxCoeff() == 0);
    // As the engine split it, the load follows the split.
    ImpactLoadSettings engine;
    engine.share = ContactShare::Engine;
    Result<ImpactLoad<double>> a = make_impact_load(beam(), landing(xs, splits[0]), engine),
                               b = make_impact_load(beam(), landing(xs, splits[s]), engine);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK((a->load.forces - b->load.forces).cwiseAbs().maxCoeff() > 1e-3 * a->load.forces.cwiseAbs().maxCoeff());
  }
  // The regions' shares are symmetric about the centre as the beam and the contacts are (up to
  // the Kuhn split of each cube, which has a preferred diagonal).
  CHECK(normal_share(first.value(), 0) == Approx(normal_share(first.value(), 3)).epsilon(2e-2));
  CHECK(normal_share(first.value(), 1) == Approx(normal_share(first.value(), 2)).epsilon(2e-2));
  CHECK(first->action_point.x() == Approx(0.5).margin(1e-6));
  double total = 0;
  for (std::size_t k = 0; k < 4; ++k) total += normal_share(first.value(), k);
  CHECK(total == Approx(1.0).epsilon(1e-12));

  // Each patch moves as one rigid counterpart would: its mean displacement is t + omega × r_j.
  Result<ImpactSolution<double>> u = solve_impact(beam(), first->load);
  REQUIRE(u.ok());
  Eigen::MatrixXd A(12, 6);
  Eigen::VectorXd d(12);
  double scale = 0;
  for (std::size_t j = 0; j < 4; ++j) {
    const ContactPatch& p = first->patches[j];
    Vector3d mean = Vector3d::Zero();
    double weight = 0;
    for (int i = 0; i < beam().mesh.num_nodes(); ++i) {
      const Vector3d X = beam().mesh.nodes.row(i).transpose();
      const double r = (X - p.point).norm();
      const int slot = beam().boundary.node_slot(i);
      if (slot < 0 || !(r < p.patch_radius) || !(beam().boundary.node_normal(slot, 2) < 0)) continue;
      const double w = beam().boundary.node_area(slot) * std::sqrt(1 - r * r / (p.patch_radius * p.patch_radius));
      mean += w * u->displacements.row(i).transpose();
      weight += w;
    }
    mean /= weight;
    scale = std::max(scale, mean.norm());
    A.block<3, 3>(3 * j, 0).setIdentity();
    const Vector3d r = p.point;
    Eigen::Matrix3d X;
    X << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;  // omega × r = -[r]x omega
    A.block<3, 3>(3 * j, 3) = X;
    d.segment<3>(3 * j) = mean;
  }
  const Eigen::VectorXd rigid = A.colPivHouseholderQr().solve(d);
  const double misfit = (A * rigid - d).cwiseAbs().maxCoeff();
  std::printf("stiffness share: normal shares %.4f %.4f %.4f %.4f; patch misfit to a rigid motion %.2e of %.2e m\n", normal_share(first.value(), 0),
              normal_share(first.value(), 1), normal_share(first.value(), 2), normal_share(first.value(), 3), misfit, scale);
  CHECK(misfit <= 1e-6 * scale);
}

TEST_CASE("stiffness share: one-sided contact and an off-centre region", "[fem][impact_load][share]") {
  // Both regions right of the centre: the body pivots on the nearer one, which carries all the
  // normal force; the farther one would be pulled and carries none (the patches stick, so the
  // two may still hold a small tangential pair as the beam bends).
  Result<ImpactLoad<double>> pivot = make_impact_load(beam(), landing({0.6, 0.9}, {1.0, 1.0}));
  REQUIRE(pivot.ok());
  CHECK(pivot->action_point.x() == Approx(0.6).margin(1e-6));
  double carried = 0;
  for (const ContactPatch& p : pivot->patches)
    if (p.point.x() > 0.8) carried += p.force.dot(p.normal);
  CHECK(std::abs(carried) <= 1e-6 * pivot->applied_force.norm());
  CHECK(pivot->net_force_rel <= 1e-12);
  CHECK(pivot->net_moment_rel <= 1e-12);

  // One region: no solve; the body turns as a rigid body struck there would.
  Result<ImpactLoad<double>> single = make_impact_load(beam(), landing({0.8}, {1.0}));
  REQUIRE(single.ok());
  CHECK(single->share_solves == 0);
  const Vector3d c = beam().mass.center;
  const Vector3d expected = beam().mass.inertia.inverse() * (single->patches[0].point - c).cross(single->applied_force);
  CHECK((single->angular_acceleration - expected).norm() <= 1e-12 * expected.norm());
  // Points within one patch are one region, whatever their impulses.
  Result<ImpactLoad<double>> close = make_impact_load(beam(), landing({0.8, 0.801}, {3.0, 1.0}));
  REQUIRE(close.ok());
  CHECK(close->patches.size() == 1);
  CHECK(close->patches[0].contacts == 2);
}
