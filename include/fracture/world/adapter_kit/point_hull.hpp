#pragma once
// point_hull: the convex hull of a body part's points (RigidBodyDesc::parts) for an engine that
// has no hull computer of its own (ODE) and no collision margin: Qhull (as
// fracture/pieces/collision_hull.hpp runs it: coplanar facets merged, so points on a hull's
// edges or faces are not vertices), reduced to at most max_vertices support points
// (support_points.hpp) when larger, faces counter-clockwise from outside, margin 0.
// Part of the adapter kit (fracture/world/adapter_kit/).

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "fracture/pieces/collision_hull.hpp"
#include "fracture/result.hpp"
#include "fracture/world/adapter_kit/support_points.hpp"
#include "fracture/world/convex_hull.hpp"

namespace fracture::adapter_kit {

/// Renumbers a hull's vertices in the order of their source points (qhull's own order is that of
/// its facet lists), so that the result depends on the input alone.
inline void in_input_order(detail::QhullFacets& facets) {
  std::vector<int> order(facets.vertices.size());
  for (std::size_t v = 0; v < order.size(); ++v) order[v] = static_cast<int>(v);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return facets.source[static_cast<std::size_t>(a)] < facets.source[static_cast<std::size_t>(b)]; });
  std::vector<int> renamed(order.size());
  detail::QhullFacets out = facets;
  for (std::size_t k = 0; k < order.size(); ++k) {
    renamed[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    out.vertices[k] = facets.vertices[static_cast<std::size_t>(order[k])];
    out.source[k] = facets.source[static_cast<std::size_t>(order[k])];
  }
  for (int& i : out.indices) i = renamed[static_cast<std::size_t>(i)];
  facets = std::move(out);
}

/// The hull of `points` (each finite; at least 4 spanning a volume), with at most max_vertices
/// (>= 4) vertices: when the exact hull has more, the hull of its support points along
/// max_vertices directions, taken in the order of `points` (inside the exact hull). Its vertices
/// are input points, unrounded. Errors: fewer than 4 points, a non-finite point, no volume, qhull's.
inline Result<ConvexHull> point_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices) {
  if (points.size() < 4) return Error{ErrorCode::InvalidArgument, std::to_string(points.size()) + " points, a hull needs at least 4"};
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) return Error{ErrorCode::NonFiniteValue, "point " + std::to_string(i) + " is not finite"};
  if (const std::string why = detail::no_volume_reason(points); !why.empty()) return Error{ErrorCode::FlatSurface, "no volume: " + why};
  detail::QhullContext qhull;
  if (!qhull.usable()) return Error{ErrorCode::InternalError, "cannot open the null device for qhull's messages"};
  detail::HullRunner run(qhull);
  detail::QhullFacets facets;
  if (Status s = run(points, "part", facets); !s) return s.error();
  if (facets.vertices.size() > static_cast<std::size_t>(std::max(4, max_vertices))) {
    // The hull's support vertices, in input order (so the result does not depend on qhull's order).
    const std::vector<char> taken = support_flags(facets.vertices, std::max(4, max_vertices));
    std::vector<int> chosen;
    for (std::size_t v = 0; v < taken.size(); ++v)
      if (taken[v]) chosen.push_back(facets.source[v]);
    std::sort(chosen.begin(), chosen.end());
    std::vector<Eigen::Vector3d> reduced;
    for (int i : chosen) reduced.push_back(points[static_cast<std::size_t>(i)]);
    if (const std::string why = reduced.size() < 4 ? "fewer than 4 support points" : detail::no_volume_reason(reduced); !why.empty())
      return Error{ErrorCode::FlatSurface, "the reduced hull has no volume: " + why};
    if (Status s = run(reduced, "part's support points", facets); !s) return s.error();
  }
  in_input_order(facets);
  return detail::engine_hull(std::move(facets), 0.0, false);
}

}  // namespace fracture::adapter_kit
