#pragma once
// Piece speeds from local energy. The tau solve (tau_velocities.hpp) hands every piece a share of
// the global E_S - E_F in proportion to its crack forces, so a crumb with much crack area and
// little mass can leave at hundreds of m/s. A piece can only be pushed by the elastic energy
// released in it: its budget is
//     e_d = max(0, E_S,d - Gc A_d / 2),
// E_S,d the (capped) strain energy stored in the piece's volume, A_d its crack area (each crack is
// paid half by either side, so sum_d Gc A_d / 2 = E_F and sum_d e_d >= E_S - E_F). Each piece's
// velocity change relative to the parent's rigid motion is scaled down until its kinetic energy
// in that frame is at most e_d; then the net linear and angular momentum the scaling created is
// removed by one rigid motion common to all pieces (a projection in the mass metric, which only
// lowers the relative kinetic energy and makes the cross terms with the parent's motion vanish).
// Hence, exactly:
//  - linear and angular momentum equal the tau solve's (the parent's);
//  - Delta KE = sum_d KE_d(relative) <= sum_d min(e_d, tau share) <= E_S - E_F; the rest of
//    E_S - E_F is reported as dissipated (elastic waves, heat and crumbs, which real impacts also
//    take, Grady 1982);
//  - before the common correction, a piece's speed relative to the parent is at most
//    sqrt(2 e_d / m_d) <= v_e = sqrt(2 psi_max / rho) (psi_max the largest strain-energy density of
//    the body, rho its density): the particle velocity of an elastic wave carrying that energy
//    density (Kolsky, "Stress Waves in Solids", 1953, ch. 3: v = sigma / sqrt(rho E)). The
//    correction adds one rigid motion whose speed is reported (correction_speed).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "fracture/fem/mass_properties.hpp"
#include "fracture/velocity/tau_velocities.hpp"

namespace fracture {

/// What local_energy_limit changed.
struct LocalEnergyLimit {
  double kinetic_energy_gain = 0;  ///< Delta KE of the pieces over the parent's rigid motion (J), <= E_S - E_F
  int limited_pieces = 0;          ///< pieces whose tau share exceeded their own budget
  double correction_speed = 0;     ///< largest speed (m/s) the common momentum correction gives a piece centre
  double max_relative_speed = 0;   ///< largest |v_d - v_parent(c_d)| after the limit (m/s)
};

namespace detail {

// Kinetic energy (J) of a rigid piece moving with (v, w) at its centre of mass.
template <class Scalar>
double piece_kinetic_energy(const MassProperties<Scalar>& m, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  return 0.5 * static_cast<double>(m.mass) * v.squaredNorm() + 0.5 * w.dot(m.inertia.template cast<double>() * w);
}

}  // namespace detail

/// Limits each piece's velocity change (in `linear_velocity` / `angular_velocity`, in place) to its
/// energy budget `budget[d]` (J), keeping the total momentum; see the header comment.
template <class Scalar>
LocalEnergyLimit local_energy_limit(const std::vector<MassProperties<Scalar>>& mass, const RigidMotion<Scalar>& parent,
                                    const std::vector<double>& budget, std::vector<Eigen::Matrix<Scalar, 3, 1>>& linear_velocity,
                                    std::vector<Eigen::Matrix<Scalar, 3, 1>>& angular_velocity) {
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;
  const size_t P = mass.size();
  LocalEnergyLimit out;
  const Vec3 V = parent.linear_velocity.template cast<double>(), W = parent.angular_velocity.template cast<double>();
  const Vec3 origin = parent.center.template cast<double>();
  auto parent_velocity = [&](const Vec3& c) -> Vec3 { return V + W.cross(c - origin); };

  // 1. Each piece's relative motion, scaled to its budget.
  std::vector<Vec3> dv(P), dw(P);
  double total_mass = 0;
  Vec3 center = Vec3::Zero();
  for (size_t d = 0; d < P; ++d) {
    const Vec3 c = mass[d].center.template cast<double>();
    dv[d] = linear_velocity[d].template cast<double>() - parent_velocity(c);
    dw[d] = angular_velocity[d].template cast<double>() - W;
    const double ke = detail::piece_kinetic_energy(mass[d], dv[d], dw[d]);
    const double allowed = std::max(0.0, budget[d]);
    if (ke > allowed) {
      const double k = ke > 0 ? std::sqrt(allowed / ke) : 0.0;
      dv[d] *= k;
      dw[d] *= k;
      ++out.limited_pieces;
    }
    total_mass += static_cast<double>(mass[d].mass);
    center += static_cast<double>(mass[d].mass) * c;
  }
  if (!(total_mass > 0)) return out;
  center /= total_mass;

  // 2. The net momentum of the relative motions, removed by one common rigid motion (u, omega)
  //    about the pieces' joint centre of mass C: the mass-metric projection onto rigid motions.
  Vec3 momentum = Vec3::Zero(), angular = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();  // of all pieces about C
  for (size_t d = 0; d < P; ++d) {
    const double m = static_cast<double>(mass[d].mass);
    const Vec3 r = mass[d].center.template cast<double>() - center;
    momentum += m * dv[d];
    angular += m * r.cross(dv[d]) + mass[d].inertia.template cast<double>() * dw[d];
    inertia += mass[d].inertia.template cast<double>() + m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  // Nothing limited: the tau velocities keep their momentum already, and are left bit for bit.
  const Vec3 u = out.limited_pieces ? Vec3(momentum / total_mass) : Vec3::Zero();
  const Vec3 omega = out.limited_pieces ? Vec3(inertia.ldlt().solve(angular)) : Vec3::Zero();  // u adds no angular momentum about C
  for (size_t d = 0; d < P; ++d) {
    const Vec3 c = mass[d].center.template cast<double>();
    const Vec3 correction = u + omega.cross(c - center);
    out.correction_speed = std::max(out.correction_speed, correction.norm());
    dv[d] -= correction;
    dw[d] -= omega;
    out.kinetic_energy_gain += detail::piece_kinetic_energy(mass[d], dv[d], dw[d]);
    out.max_relative_speed = std::max(out.max_relative_speed, dv[d].norm());
    if (!out.limited_pieces) continue;
    linear_velocity[d] = (parent_velocity(c) + dv[d]).template cast<Scalar>();
    angular_velocity[d] = (W + dw[d]).template cast<Scalar>();
  }
  return out;
}

}  // namespace fracture
