#pragma once
// Support points: the reduction of a point set to at most n of its extreme points, the points
// furthest along n directions spread evenly over the sphere (a Fibonacci lattice: z uniform in
// (-1, 1), longitude stepping by the golden angle). The hull of the result keeps the extremes of
// the input in every direction and lies inside the input's hull (it is a subset). Engines want
// few vertices per hull: contact generation costs grow with them (ODE's separating-axis test
// with the product of two hulls' edge counts, Bullet's shrink with each vertex).
// Part of the adapter kit (fracture/world/adapter_kit/). Both adapters reduce with it, so a
// part gives the same points in either. (fracture/pieces/collision_hull.hpp has its own lattice,
// stepped by rotation, whose last bits differ: the pieces' hulls, and so the pinned drop, depend on
// it; the two are kept apart on purpose.)

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fracture::adapter_kit {

/// Direction i of n on the Fibonacci lattice (unit).
inline Eigen::Vector3d lattice_direction(int i, int n) {
  const double golden_angle = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden_angle * i;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// For each point of `points` (at least one), whether it is the furthest along one of the n
/// lattice directions (the first such point in `points` order on a tie). At most n flags are set.
inline std::vector<char> support_flags(const std::vector<Eigen::Vector3d>& points, int n) {
  std::vector<char> taken(points.size(), 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = lattice_direction(i, n);
    std::size_t best = 0;
    double best_dot = d.dot(points[0]);
    for (std::size_t k = 1; k < points.size(); ++k)
      if (const double dot = d.dot(points[k]); dot > best_dot) best = k, best_dot = dot;
    taken[best] = 1;
  }
  return taken;
}

/// The support points of `points` along n lattice directions, in their order in `points`; empty
/// for an empty input.
inline std::vector<Eigen::Vector3d> support_points(const std::vector<Eigen::Vector3d>& points, int n) {
  std::vector<Eigen::Vector3d> out;
  if (points.empty()) return out;
  const std::vector<char> taken = support_flags(points, n);
  for (std::size_t k = 0; k < points.size(); ++k)
    if (taken[k]) out.push_back(points[k]);
  return out;
}

}  // namespace fracture::adapter_kit
