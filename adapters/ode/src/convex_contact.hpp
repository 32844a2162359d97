#pragma once
// Contact points between two convex polyhedra, in ODE's dContactGeom convention. ODE 0.16 as
// Debian builds it routes convex-convex and convex-box through libccd's MPR, which returns one
// point per pair (a box on a box then creeps and turns, measured in the tests) and can abort the
// process on a face-to-face box contact (dxNormalize4 assertion). This replaces both with the
// separating-axis test and face clipping (D. Gregorius, "The Separating Axis Test between Convex
// Polyhedra", GDC 2013): face normals of both, then edge pairs that form a face of the Minkowski
// difference; a face axis gives the incident face clipped against the reference face's side
// planes (several points), an edge axis the closest points of the two edges (one point).

#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "convex_polyhedron.hpp"

namespace fracture::ode::detail {

/// A rigid placement: world = rotation * local + position.
struct Placement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// Generates contacts between convex polyhedra; keeps its scratch storage between calls so that
/// steady-state stepping does not allocate.
class ConvexContact {
 public:
  /// Writes up to max_contacts contacts of penetrating a (geom g1) and b (geom g2) to out, as
  /// dCollide would: normal (unit, world) from b towards a (moving a along it separates them),
  /// depth >= 0 (m), pos (world, m) on a's surface: a vertex of the incident face clipped to the
  /// reference face (moved onto that face when it is a's), or a's point of two crossing edges.
  /// Returns their number: 0 when the two are separated.
  int collide(const ConvexPolyhedron& a, const Placement& pa, dGeomID g1, const ConvexPolyhedron& b, const Placement& pb, dGeomID g2,
              dContactGeom* out, int max_contacts);

 private:
  std::vector<Eigen::Vector3d> b_points_, b_normals_;  // b's vertices and face normals in a's frame
  std::vector<Eigen::Vector3d> clip_in_, clip_out_;
};

/// Keeps at most `keep` (>= 1) of the n contacts in c, reordered to the front, spread to span the
/// contact patch: the deepest, the one furthest from it, then the ones adding the most area.
/// Returns the number kept.
int reduce_contacts(dContactGeom* c, int n, int keep);

}  // namespace fracture::ode::detail
