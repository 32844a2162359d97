#pragma once
// Convex collision hulls for Bullet whose surface is the given hull, not the hull plus Bullet's
// collision margin: Bullet rounds every convex shape by its margin (the collision surface is the
// shape swept by a sphere of that radius), so the hull is shrunk by the margin first
// (btConvexHullComputer moves each face inwards along its normal). Flat faces then lie exactly on
// the input hull's faces; edges and corners are rounded by the margin, never outside the hull.
// btConvexHullComputer works on integer coordinates (1/10216 of the input's extent per axis), so
// "exactly" means to about 1e-4 of the part's size.
// Ready hulls (fracture/world/convex_hull.hpp) come already shrunk: make_hull_shape(ConvexHull)
// only copies their vertices and margin, with no hull computation.

#include <fracture/world/convex_hull.hpp>

#include <Eigen/Core>
#include <memory>
#include <vector>

class btConvexHullShape;

namespace fracture::bullet {

/// How a point cloud becomes a Bullet hull.
struct HullSettings {
  /// Bullet collision margin (m). Clamped per hull to inner_radius_fraction of its inner radius
  /// (the distance from its volume centroid to its nearest face), i.e. about 1/8 of its thickness.
  double margin = 0.004;
  /// The margin never exceeds this fraction of the hull's inner radius (dimensionless).
  double inner_radius_fraction = 0.25;
  /// Hulls with more vertices are reduced to at most this many: the support vertices in that
  /// many directions spread evenly over the sphere, taken of the input's hull before the shrink
  /// (which is slow and splits vertices) and of the shrunk hull after it. The result lies inside
  /// the shrunk input hull: a reduced piece never overlaps its neighbours more than the input did.
  int max_vertices = 48;
};

/// A hull ready for Bullet: vertices + margin = the collision surface.
struct ShrunkHull {
  std::vector<Eigen::Vector3d> vertices;  ///< the shrunk (and maybe reduced) hull, input frame (m)
  double margin = 0;                      ///< the Bullet margin to give it (m)
  /// Distance from the input frame's origin to the nearest face of the collision surface (m);
  /// <= 0 when the origin is not inside (or the hull is degenerate).
  double origin_inner_radius = 0;
  int hull_vertices = 0;    ///< vertex count of the input's hull
  bool degenerate = false;  ///< flat, a segment or a point: kept unshrunk, thickened by the margin
};

/// The hull of `points` (each finite; at least one), shrunk by the margin. Never throws.
ShrunkHull shrink_hull(const std::vector<Eigen::Vector3d>& points, const HullSettings& settings = {});

/// A btConvexHullShape of the shrunk hull with its margin (polyhedral features not initialised:
/// see bullet_world.hpp for why).
std::unique_ptr<btConvexHullShape> make_hull_shape(const ShrunkHull& hull);

/// A btConvexHullShape of a ready hull as given: its vertices, margin hull.margin (its faces and
/// planes are not needed by Bullet). The hull is not checked (BulletWorld::create_body does that).
std::unique_ptr<btConvexHullShape> make_hull_shape(const ConvexHull& hull);

/// Volume of the convex hull of `points` (m^3); 0 when flat. For tests and measurements.
double hull_volume(const std::vector<Eigen::Vector3d>& points);

}  // namespace fracture::bullet
