#pragma once
// check_body_desc: the checks every adapter makes on a RigidBodyDesc before it touches its
// engine, with messages that name the body and the problem, so that last_error() reads the same
// in every engine ("create_body('vase, piece 3'): mass -1 kg is not positive and finite").
// Engine-specific limits (ODE: at least 4 points a part spanning a volume) are the adapter's own,
// reported through body_error in the same words.
// Part of the adapter kit (fracture/world/adapter_kit/).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "fracture/world/adapter_kit/check_hull.hpp"
#include "fracture/world/world.hpp"

namespace fracture::adapter_kit {

/// A number as messages show it (%g: "0.5", "-1", "inf", "nan").
inline std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

/// A vector as messages show it: "(x, y, z)".
inline std::string format_vector(const Eigen::Vector3d& v) {
  return "(" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + ")";
}

/// How messages name a body: its RigidBodyDesc::name in quotes, else "unnamed body".
inline std::string body_label(const RigidBodyDesc& d) { return d.name.empty() ? "unnamed body" : "'" + d.name + "'"; }

/// The message of a refusal: "<call>(<body label>): <problem>".
inline std::string body_error(const std::string& call, const RigidBodyDesc& d, const std::string& problem) {
  return call + "(" + body_label(d) + "): " + problem;
}

/// The problem with d's shape data, "" when none: no parts and no hulls, an empty part, a point
/// that is not finite, a ready hull unusable as data (hull_error).
inline std::string shape_problem(const RigidBodyDesc& d) {
  if (d.parts.empty() && d.hulls.empty()) return "no parts and no hulls";
  for (std::size_t k = 0; k < d.parts.size(); ++k) {
    if (d.parts[k].empty()) return "part " + std::to_string(k) + " is empty";
    for (std::size_t i = 0; i < d.parts[k].size(); ++i)
      if (!d.parts[k][i].allFinite())
        return "part " + std::to_string(k) + ": point " + std::to_string(i) + " " + format_vector(d.parts[k][i]) + " is not finite";
  }
  for (std::size_t k = 0; k < d.hulls.size(); ++k)
    if (const char* why = hull_error(d.hulls[k])) return "hull " + std::to_string(k) + ": " + why;
  return "";
}

/// The problem with d's mass properties, "" when none: mass and each principal moment must be
/// positive and finite.
inline std::string mass_problem(const RigidBodyDesc& d) {
  if (!(d.mass > 0) || !std::isfinite(d.mass)) return "mass " + format_number(d.mass) + " kg is not positive and finite";
  if (!d.principal_inertia.allFinite() || !(d.principal_inertia.minCoeff() > 0))
    return "principal inertia " + format_vector(d.principal_inertia) + " kg m^2 is not positive and finite";
  return "";
}

/// The problem with d's pose, velocities and material, "" when none: all finite, the orientation
/// not zero, friction >= 0, restitution in [0, 1].
inline std::string motion_problem(const RigidBodyDesc& d) {
  if (!d.position.allFinite()) return "position " + format_vector(d.position) + " m is not finite";
  if (!d.orientation.coeffs().allFinite() || !(d.orientation.norm() > 0))
    return "orientation (w " + format_number(d.orientation.w()) + ", xyz " + format_vector(d.orientation.vec()) + ") is not finite and non-zero";
  if (!d.linear_velocity.allFinite()) return "linear velocity " + format_vector(d.linear_velocity) + " m/s is not finite";
  if (!d.angular_velocity.allFinite()) return "angular velocity " + format_vector(d.angular_velocity) + " rad/s is not finite";
  if (!(d.friction >= 0) || !std::isfinite(d.friction)) return "friction " + format_number(d.friction) + " is not finite and >= 0";
  if (!(d.restitution >= 0 && d.restitution <= 1)) return "restitution " + format_number(d.restitution) + " is not in [0, 1]";
  return "";
}

/// Why an adapter must refuse `d` in `call` (e.g. "create_body"), naming the body and the
/// problem (body_error), or "" when it is usable as data. The first problem found is reported:
/// shape, then mass properties, then pose, velocities and material.
inline std::string check_body_desc(const RigidBodyDesc& d, const std::string& call) {
  std::string problem = shape_problem(d);
  if (problem.empty()) problem = mass_problem(d);
  if (problem.empty()) problem = motion_problem(d);
  return problem.empty() ? problem : body_error(call, d, problem);
}

}  // namespace fracture::adapter_kit
