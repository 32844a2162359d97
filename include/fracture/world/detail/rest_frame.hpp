#pragma once
// The frames of a breakable body: its rest frame (the coordinates of its tet mesh, where the FEM
// works) and its body frame (centre of mass at the origin, principal axes; what the engine
// simulates). body = axes^T (rest - center); world = position + orientation * body.

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "fracture/fem/mass_properties.hpp"
#include "fracture/pieces/principal_frame.hpp"
#include "fracture/world/world.hpp"

namespace fracture::detail {

struct RestFrame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // centre of mass, rest frame (m)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // principal axes (columns), rest frame
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();   // principal moments (kg m^2)

  static RestFrame from(const MassProperties<double>& mass) {
    const PrincipalFrame<double> p = principal_frame<double>(mass.inertia);
    RestFrame f;
    f.center = mass.center;
    f.axes = p.axes;
    f.moments = p.moments.cwiseMax(1e-12 * p.moments.maxCoeff());
    return f;
  }
  Eigen::Vector3d to_body(const Eigen::Vector3d& rest) const { return axes.transpose() * (rest - center); }
  /// Rotation taking rest-frame vectors to world vectors, for a body in `state`.
  Eigen::Matrix3d rest_to_world(const BodyState& state) const { return state.orientation.toRotationMatrix() * axes.transpose(); }
  Eigen::Vector3d to_rest(const Eigen::Vector3d& world, const BodyState& state) const {
    return center + rest_to_world(state).transpose() * (world - state.position);
  }
  Eigen::Isometry3d body_from_rest() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = axes.transpose();
    t.translation() = -axes.transpose() * center;
    return t;
  }
};

}  // namespace fracture::detail
