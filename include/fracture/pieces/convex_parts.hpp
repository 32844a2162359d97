#pragma once
// convex_parts: a tet mesh split into a few nearly convex parts for an engine's collision shapes
// (SPEC §8: a convex hull per piece, a compound of hulls for clearly concave pieces; never a
// triangle mesh for a dynamic body). A part is "clearly concave" when many midpoints of random
// pairs of its nodes fall outside it: those midpoints lie inside its convex hull, so the fraction
// estimates how much empty space the hull would add. Such a part is cut in two at the median of
// its tet centroids along their direction of largest spread, until every part is convex enough
// or the part budget is spent. Needs no topology; deterministic (in-house RNG).

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/sampling/rng.hpp"

namespace fracture {

/// How far to decompose.
struct ConvexPartsSettings {
  int max_parts = 6;  ///< budget of parts (each becomes one convex hull)
  /// A part with more node-pair midpoints outside it than this is cut. Pieces cut at tet
  /// midpoints have jagged faces that put a few per cent outside; 0.15 cuts only the clearly concave.
  double max_outside_fraction = 0.15;
  int samples = 64;             ///< node pairs tested per part
  int min_tets = 32;            ///< parts with fewer tets are never cut
  std::uint64_t seed = 0x5eed;  ///< of the pair sampling
};

/// The parts: the nodes of each (m, in the mesh's frame) and the tets behind them.
template <class Scalar = double>
struct ConvexParts {
  std::vector<std::vector<Eigen::Vector3d>> points;  ///< per part, its nodes
  std::vector<std::vector<int>> tets;                ///< per part, its tets of the input mesh
  std::vector<double> outside_fraction;              ///< per part, the measured fraction (0: convex as far as sampled, or too small to cut)
};

namespace detail {

// Fraction of sampled node-pair midpoints of `part` that lie in none of its tets.
template <class Scalar>
double outside_fraction(const TetMesh<Scalar>& mesh, const std::vector<int>& part, int samples, Rng& rng) {
  using Vec3 = Eigen::Vector3d;
  std::vector<int> nodes;
  nodes.reserve(part.size() * 4);
  for (int t : part)
    for (int k = 0; k < 4; ++k) nodes.push_back(mesh.tets(t, k));
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  if (nodes.size() < 5) return 0;
  // Tets bucketed in a uniform grid of about one cell per tet, so locating a point is O(1).
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  std::vector<Vec3> tlo(part.size()), thi(part.size());
  for (size_t i = 0; i < part.size(); ++i) {
    tlo[i] = Vec3::Constant(1e300);
    thi[i] = Vec3::Constant(-1e300);
    for (int k = 0; k < 4; ++k) {
      const Vec3 x = mesh.nodes.row(mesh.tets(part[i], k)).transpose().template cast<double>();
      tlo[i] = tlo[i].cwiseMin(x);
      thi[i] = thi[i].cwiseMax(x);
    }
    lo = lo.cwiseMin(tlo[i]);
    hi = hi.cwiseMax(thi[i]);
  }
  const Vec3 extent = (hi - lo).cwiseMax(1e-12 * (hi - lo).maxCoeff() + 1e-300);
  const double cell = std::cbrt(extent.prod() / static_cast<double>(part.size()));
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a) dims(a) = std::clamp(static_cast<int>(extent(a) / cell) + 1, 1, 256);
  auto cell_of = [&](const Vec3& p, int a) { return std::clamp(static_cast<int>((p(a) - lo(a)) / extent(a) * dims(a)), 0, dims(a) - 1); };
  // Compressed rows: count, prefix-sum, fill (no allocation per cell).
  std::vector<int> start(static_cast<size_t>(dims.prod()) + 1, 0), bucket;
  auto for_cells = [&](size_t i, auto&& f) {
    for (int z = cell_of(tlo[i], 2); z <= cell_of(thi[i], 2); ++z)
      for (int y = cell_of(tlo[i], 1); y <= cell_of(thi[i], 1); ++y)
        for (int x = cell_of(tlo[i], 0); x <= cell_of(thi[i], 0); ++x) f(static_cast<size_t>((z * dims(1) + y) * dims(0) + x));
  };
  for (size_t i = 0; i < part.size(); ++i) for_cells(i, [&](size_t c) { ++start[c + 1]; });
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  bucket.resize(static_cast<size_t>(start.back()));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < part.size(); ++i) for_cells(i, [&](size_t c) { bucket[static_cast<size_t>(fill[c]++)] = static_cast<int>(i); });
  auto inside = [&](const Vec3& p) {
    const size_t c = static_cast<size_t>((cell_of(p, 2) * dims(1) + cell_of(p, 1)) * dims(0) + cell_of(p, 0));
    for (int j = start[c]; j < start[c + 1]; ++j) {
      const int i = bucket[static_cast<size_t>(j)];
      if ((p.array() < tlo[static_cast<size_t>(i)].array()).any() || (p.array() > thi[static_cast<size_t>(i)].array()).any()) continue;
      const int t = part[static_cast<size_t>(i)];
      Eigen::Matrix3d D;
      const Vec3 x0 = mesh.nodes.row(mesh.tets(t, 0)).transpose().template cast<double>();
      for (int k = 0; k < 3; ++k) D.col(k) = mesh.nodes.row(mesh.tets(t, k + 1)).transpose().template cast<double>() - x0;
      const Vec3 w = D.partialPivLu().solve(p - x0);
      const double tol = -1e-9;
      if (w.minCoeff() >= tol && w.sum() <= 1 - tol) return true;
    }
    return false;
  };
  int outside = 0;
  const std::uint64_t n = nodes.size();
  for (int s = 0; s < samples; ++s) {
    const int a = nodes[static_cast<size_t>(rng.next() % n)], b = nodes[static_cast<size_t>(rng.next() % n)];
    const Vec3 mid = 0.5 * (mesh.nodes.row(a) + mesh.nodes.row(b)).transpose().template cast<double>();
    outside += inside(mid) ? 0 : 1;
  }
  return static_cast<double>(outside) / samples;
}

// Cuts `part` at the median of its tet centroids along their direction of largest spread.
template <class Scalar>
void cut_part(const TetMesh<Scalar>& mesh, const std::vector<int>& part, std::vector<int>& lo, std::vector<int>& hi) {
  std::vector<Eigen::Vector3d> centroid(part.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < part.size(); ++i) {
    centroid[i].setZero();
    for (int k = 0; k < 4; ++k) centroid[i] += mesh.nodes.row(mesh.tets(part[i], k)).transpose().template cast<double>() / 4;
    mean += centroid[i] / static_cast<double>(part.size());
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& c : centroid) cov += (c - mean) * (c - mean).transpose();
  const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  std::vector<size_t> order(part.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::vector<double> key(part.size());
  for (size_t i = 0; i < part.size(); ++i) key[i] = axis.dot(centroid[i]);
  std::nth_element(order.begin(), order.begin() + static_cast<long>(order.size() / 2), order.end(),
                   [&](size_t a, size_t b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  lo.clear();
  hi.clear();
  for (size_t i = 0; i < order.size(); ++i) (i < order.size() / 2 ? lo : hi).push_back(part[order[i]]);
  std::sort(lo.begin(), lo.end());
  std::sort(hi.begin(), hi.end());
}

}  // namespace detail

/// Splits `mesh` (any tet mesh; topology not needed) into at most settings.max_parts nearly
/// convex parts. Every tet belongs to exactly one part; parts share the nodes on their cuts.
template <class Scalar>
ConvexParts<Scalar> convex_parts(const TetMesh<Scalar>& mesh, const ConvexPartsSettings& settings = {}) {
  ConvexParts<Scalar> result;
  if (mesh.num_tets() == 0) return result;
  Rng rng(settings.seed);
  std::vector<std::vector<int>> parts(1);
  parts[0].resize(static_cast<size_t>(mesh.num_tets()));
  std::iota(parts[0].begin(), parts[0].end(), 0);
  // Parts too small to be cut are not measured (their fraction is reported as 0).
  auto measure = [&](const std::vector<int>& part) {
    return static_cast<int>(part.size()) >= 2 * settings.min_tets && settings.max_parts > 1
               ? detail::outside_fraction(mesh, part, settings.samples, rng)
               : 0.0;
  };
  std::vector<double> fraction{measure(parts[0])};
  std::vector<int> lo, hi;
  while (static_cast<int>(parts.size()) < settings.max_parts) {
    // The most concave part that may still be cut.
    int worst = -1;
    for (size_t i = 0; i < parts.size(); ++i)
      if (fraction[i] > settings.max_outside_fraction && static_cast<int>(parts[i].size()) >= 2 * settings.min_tets &&
          (worst < 0 || fraction[i] > fraction[static_cast<size_t>(worst)]))
        worst = static_cast<int>(i);
    if (worst < 0) break;
    detail::cut_part(mesh, parts[static_cast<size_t>(worst)], lo, hi);
    parts[static_cast<size_t>(worst)] = lo;
    fraction[static_cast<size_t>(worst)] = measure(lo);
    parts.push_back(hi);
    fraction.push_back(measure(hi));
  }
  std::vector<int> stamp(static_cast<size_t>(mesh.num_nodes()), -1);
  for (size_t i = 0; i < parts.size(); ++i) {
    std::vector<Eigen::Vector3d> points;
    for (int t : parts[i])
      for (int k = 0; k < 4; ++k) {
        const int v = mesh.tets(t, k);
        if (stamp[static_cast<size_t>(v)] == static_cast<int>(i)) continue;
        stamp[static_cast<size_t>(v)] = static_cast<int>(i);
        points.push_back(mesh.nodes.row(v).transpose().template cast<double>());
      }
    result.points.push_back(std::move(points));
  }
  result.tets = std::move(parts);
  result.outside_fraction = std::move(fraction);
  return result;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FRACTURE ConvexParts<double> convex_parts<double>(const TetMesh<double>&, const ConvexPartsSettings&);
}  // namespace fracture
#endif
