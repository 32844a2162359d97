#pragma once
// piece_shape: the collision shape of one piece, ready for an engine (SPEC §8): one convex hull
// of the piece's nodes, shrunk by the engine's margin, in the piece's body frame (centre of mass
// at the origin, principal axes); a few hulls (convex_parts) only for large, clearly concave
// pieces. Computed where the pieces are made (on a worker), so an adapter only copies it.

#include <Eigen/Dense>
#include <vector>

#include "fracture/fem/mass_properties.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/pieces/collision_hull.hpp"
#include "fracture/pieces/convex_parts.hpp"
#include "fracture/pieces/principal_frame.hpp"
#include "fracture/world/convex_hull.hpp"

namespace fracture {

/// How pieces become collision shapes.
struct PieceShapeSettings {
  CollisionHullSettings hull;  ///< margin (m, the engine's: World::collision_margin()) and vertex budget
  ConvexPartsSettings parts;   ///< the decomposition of large, clearly concave pieces
  /// (m) pieces whose bounding-box diagonal is below this get one hull without a concavity test:
  /// the test and the extra hulls cost more than a small piece's hull error is worth (on a 0.5 m
  /// body's 144 pieces: 0.73 ms a piece at 0.25 m, 1.26 ms at 0.1 m, 0.61 ms with no test).
  double min_concave_size = 0.25;
};

/// A piece's body frame and collision shape.
struct PieceShape {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    ///< centre of mass, parent's rest frame (m)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< principal axes (columns, a rotation), rest frame
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();   ///< principal moments (kg m^2), each > 0
  std::vector<ConvexHull> hulls;                       ///< body frame (m)
  /// Parts whose hull failed (flat or degenerate point sets), as body-frame point clouds for the
  /// adapter's own hull code (which thickens flat sets by its margin).
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  int parts = 0;  ///< hulls + clouds

  /// Rest-frame point -> body frame.
  Eigen::Vector3d to_body(const Eigen::Vector3d& rest) const { return axes.transpose() * (rest - center); }
};

/// The body frame (from `mass`, `principal`) and collision shape of a piece with tet mesh `mesh`
/// (parent's rest frame, m).
template <class Scalar>
PieceShape piece_shape(const TetMesh<Scalar>& mesh, const MassProperties<Scalar>& mass, const PrincipalFrame<Scalar>& principal,
                       const PieceShapeSettings& settings = {}) {
  PieceShape shape;
  shape.center = mass.center.template cast<double>();
  shape.axes = principal.axes.template cast<double>();
  // A needle-like piece has one moment near 0; engines need every moment positive.
  const Eigen::Vector3d moments = principal.moments.template cast<double>();
  shape.moments = moments.cwiseMax(1e-12 * moments.maxCoeff());

  auto add_part = [&](std::vector<Eigen::Vector3d> points) {
    for (Eigen::Vector3d& p : points) p = shape.to_body(p);
    Result<ConvexHull> hull = collision_hull(points, settings.hull);
    if (hull)
      shape.hulls.push_back(std::move(hull.value()));
    else
      shape.clouds.push_back(std::move(points));
  };
  const Eigen::Vector3d lo = mesh.nodes.colwise().minCoeff().transpose().template cast<double>();
  const Eigen::Vector3d hi = mesh.nodes.colwise().maxCoeff().transpose().template cast<double>();
  if ((hi - lo).norm() >= settings.min_concave_size) {
    ConvexParts<Scalar> parts = convex_parts(mesh, settings.parts);
    for (auto& p : parts.points) add_part(std::move(p));
  } else {
    std::vector<Eigen::Vector3d> points(static_cast<size_t>(mesh.num_nodes()));
    for (int i = 0; i < mesh.num_nodes(); ++i) points[static_cast<size_t>(i)] = mesh.nodes.row(i).transpose().template cast<double>();
    add_part(std::move(points));
  }
  shape.parts = static_cast<int>(shape.hulls.size() + shape.clouds.size());
  return shape;
}

}  // namespace fracture
