#pragma once
// The checks every adapter makes on a ready hull (RigidBodyDesc::hulls, fracture/world/convex_hull.hpp)
// before copying it into an engine shape: the data only, so that no engine reads past an array.
// Part of the adapter kit (fracture/world/adapter_kit/).

#include "fracture/world/convex_hull.hpp"

#include <cmath>
#include <cstddef>

namespace fracture::adapter_kit {

/// nullptr when `hull` is usable as data: at least 4 vertices, all finite; at least 4 faces, each
/// plane finite with a unit normal (to 1e-6); face_offsets of num_faces() + 1 entries rising from 0
/// to face_vertices.size() by at least 3 a face; every face vertex an index of `vertices`; margin
/// finite and >= 0, inner_radius finite. Else a sentence saying what is wrong. Geometry (convexity,
/// winding) is the engine's business: see each adapter.
inline const char* hull_error(const ConvexHull& hull) {
  if (hull.vertices.size() < 4) return "a hull has fewer than 4 vertices";
  for (const auto& v : hull.vertices)
    if (!v.allFinite()) return "a hull vertex is not finite";
  if (hull.planes.size() < 4) return "a hull has fewer than 4 faces";
  for (const auto& p : hull.planes)
    if (!p.allFinite() || !(std::abs(p.head<3>().norm() - 1) < 1e-6)) return "a hull plane is not finite or its normal not unit";
  if (hull.face_offsets.size() != hull.planes.size() + 1 || hull.face_offsets.front() != 0 ||
      hull.face_offsets.back() != int(hull.face_vertices.size()))
    return "a hull's face_offsets do not match its planes and face_vertices";
  for (std::size_t f = 0; f + 1 < hull.face_offsets.size(); ++f)
    if (hull.face_offsets[f + 1] - hull.face_offsets[f] < 3) return "a hull face has fewer than 3 vertices";
  for (int i : hull.face_vertices)
    if (i < 0 || i >= hull.num_vertices()) return "a hull face refers to a vertex that does not exist";
  if (!std::isfinite(hull.margin) || !(hull.margin >= 0) || !std::isfinite(hull.inner_radius))
    return "a hull's margin is not finite and >= 0, or its inner radius not finite";
  return nullptr;
}

}  // namespace fracture::adapter_kit
