#pragma once
// ConvexHull: a convex collision hull ready for an engine (what FractureSystem computes on its
// workers for each piece, so that an adapter only copies it into an engine shape). Plain data:
// the hull computation itself is fracture/pieces/collision_hull.hpp.

#include <Eigen/Core>
#include <vector>

namespace fracture {

/// A convex polytope in a body frame (m) and the margin the engine rounds it by. Its collision
/// surface is the polytope grown by a sphere of radius `margin` (Bullet's convention; engines
/// without margins, such as ODE, need margin 0): each face plane of the collision surface lies
/// `margin` outside the polytope's plane.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;  ///< (m), body frame
  /// Per face: unit outward normal (x, y, z) and offset (w, m): n·p = w on the face, n·p <= w inside.
  std::vector<Eigen::Vector4d> planes;
  /// Face f's vertex indices are face_vertices[face_offsets[f]] .. face_vertices[face_offsets[f + 1] - 1],
  /// counter-clockwise seen from outside. face_offsets has planes.size() + 1 entries.
  std::vector<int> face_offsets;
  std::vector<int> face_vertices;
  double margin = 0;  ///< (m) the engine's collision margin this hull was shrunk by
  /// (m) distance from the body frame's origin (the centre of mass) to the nearest face of the
  /// collision surface (the polytope's nearest plane + margin); <= 0 when the origin is outside.
  double inner_radius = 0;

  int num_faces() const { return static_cast<int>(planes.size()); }
  int num_vertices() const { return static_cast<int>(vertices.size()); }
};

}  // namespace fracture
