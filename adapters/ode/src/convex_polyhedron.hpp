#pragma once
// A convex polyhedron in the layout dCreateConvex reads, plus the edge list the contact
// generator (convex_contact.hpp) needs. Built from a point cloud (through the adapter kit's
// point_hull, Qhull), from a ready hull (fracture/world/convex_hull.hpp, copied), or from a box.

#include <fracture/world/convex_hull.hpp>
#include <ode/ode.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace fracture::ode::detail {

/// A convex polyhedron in its own frame. The origin is strictly inside (every plane has d > 0),
/// as ODE's convex colliders and libccd's MPR assume. dCreateConvex keeps pointers into these
/// arrays, so the object must outlive its geom and must not be modified meanwhile.
struct ConvexPolyhedron {
  struct Edge {
    unsigned v0, v1;  ///< vertex indices
    unsigned f0, f1;  ///< the two faces sharing the edge
  };
  std::vector<dReal> points;         ///< x, y, z per vertex (m)
  std::vector<dReal> planes;         ///< a, b, c, d per face: unit outward normal, n·x = d (m)
  std::vector<unsigned> polygons;    ///< per face: vertex count, then indices, CCW seen from outside
  std::vector<unsigned> face_start;  ///< per face: where its count sits in polygons
  std::vector<Edge> edges;

  unsigned vertex_count() const { return unsigned(points.size() / 3); }
  unsigned face_count() const { return unsigned(face_start.size()); }
  Eigen::Map<const Eigen::Vector3d> vertex(unsigned i) const { return Eigen::Map<const Eigen::Vector3d>(&points[3 * i]); }
  Eigen::Map<const Eigen::Vector3d> normal(unsigned f) const { return Eigen::Map<const Eigen::Vector3d>(&planes[4 * f]); }
  double offset(unsigned f) const { return planes[4 * f + 3]; }
  unsigned face_size(unsigned f) const { return polygons[face_start[f]]; }
  unsigned face_vertex(unsigned f, unsigned k) const { return polygons[face_start[f] + 1 + k]; }
};

/// The polyhedron of the hull of a point cloud (adapter_kit::point_hull: Qhull, reduced to at
/// most max_vertices support points when larger), re-centred on the mean of its vertices as
/// make_convex_polyhedron does (`centre` receives that mean, the geom's offset). "" or why not:
/// fewer than 4 points, a non-finite point, a flat or degenerate set, qhull's error.
std::string make_convex_hull(const std::vector<Eigen::Vector3d>& cloud, unsigned max_vertices, ConvexPolyhedron& out, Eigen::Vector3d& centre);

/// The polyhedron of a ready hull as given (no hull computation): its vertices, planes and faces,
/// re-centred on the mean of its vertices (`centre` receives that mean in the hull's frame, the
/// geom's offset; each plane's offset moves by -n·centre), the edges from the faces. Returns
/// nullptr, or why the hull is unusable: hull_error (fracture/world/adapter_kit/check_hull.hpp), a face
/// wound clockwise seen from outside its plane or without area, an edge not shared by exactly two
/// faces, or the mean not strictly inside every plane. The hull's margin is ignored.
const char* make_convex_polyhedron(const ConvexHull& hull, ConvexPolyhedron& out, Eigen::Vector3d& centre);

/// Overwrites `box` with a box of the given half extents (m) centred on its origin; reuses the
/// arrays' storage, so repeated calls do not allocate.
void make_box(const Eigen::Vector3d& half_extents, ConvexPolyhedron& box);

}  // namespace fracture::ode::detail
