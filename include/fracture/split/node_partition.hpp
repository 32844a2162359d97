#pragma once
// The partition of a mesh's nodes among fracture points: every node belongs to the point at
// the smallest (optionally weighted) distance. Points are added one at a time and each
// addition visits only the nodes that change owner (and the k-d tree cells around them).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace fracture {

/// Owners of the nodes of a mesh. Distances are `scale_k * |x - p_k|`: scale 1 for the plain
/// Voronoi partition, larger for points that should own smaller cells (the energy-weighted
/// distance of Zheng & James 2010). Ties keep the earlier point, so results are deterministic.
///
/// A k-d tree over the nodes stores, for every cell, the largest owner distance inside it; a
/// new point skips every cell that is farther from it (times its scale) than that bound, so an
/// addition costs the nodes it takes over plus a thin shell of cells around them.
template <class Scalar = double>
class NodePartition {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Nodes = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;

  /// One node whose owner changed, with what it had before (for undo).
  struct Change {
    int node;
    int previous_owner;
    Scalar previous_distance;
  };

  explicit NodePartition(const Nodes& nodes) : nodes_(nodes) {
    const int N = static_cast<int>(nodes_.rows());
    owner_.assign(static_cast<size_t>(N), -1);
    distance_.assign(static_cast<size_t>(N), std::numeric_limits<Scalar>::infinity());
    order_.resize(static_cast<size_t>(N));
    std::iota(order_.begin(), order_.end(), 0);
    leaf_of_.assign(static_cast<size_t>(N), -1);
    if (N > 0) {
      cells_.emplace_back();
      build(0, 0, N, -1);
    }
  }

  int num_nodes() const { return static_cast<int>(owner_.size()); }
  int num_points() const { return static_cast<int>(points_.size()); }
  int owner(int node) const { return owner_[static_cast<size_t>(node)]; }
  const std::vector<int>& owners() const { return owner_; }
  const Vec3& point(int k) const { return points_[static_cast<size_t>(k)]; }
  Scalar scale(int k) const { return scales_[static_cast<size_t>(k)]; }

  /// Adds a fracture point and appends the nodes it takes over to `changes`.
  /// @return the new point's index
  int add_point(const Vec3& p, Scalar scale, std::vector<Change>& changes) {
    const int k = num_points();
    points_.push_back(p);
    scales_.push_back(scale);
    if (!cells_.empty()) visit(0, p, scale, k, changes);
    return k;
  }

  /// Removes the last point, restoring the owners it took (its `changes`).
  void remove_last_point(const std::vector<Change>& changes) {
    for (auto it = changes.rbegin(); it != changes.rend(); ++it) {
      owner_[static_cast<size_t>(it->node)] = it->previous_owner;
      distance_[static_cast<size_t>(it->node)] = it->previous_distance;
    }
    for (const Change& c : changes) refresh_upwards(leaf_of_[static_cast<size_t>(c.node)]);
    points_.pop_back();
    scales_.pop_back();
  }

 private:
  struct Cell {
    Vec3 lo, hi;
    Scalar max_distance = std::numeric_limits<Scalar>::infinity();
    int begin = 0, end = 0;  // range in order_
    int left = -1;           // children left, left + 1; -1 for a leaf
    int parent = -1;
  };

  static constexpr int kLeafSize = 8;

  void build(int index, int begin, int end, int parent) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<Scalar>::infinity()), hi = -lo;
    for (int i = begin; i < end; ++i) {
      const Vec3 x = nodes_.row(order_[static_cast<size_t>(i)]).transpose();
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    Cell& cell = cells_[static_cast<size_t>(index)];
    cell.lo = lo;
    cell.hi = hi;
    cell.begin = begin;
    cell.end = end;
    cell.parent = parent;
    if (end - begin <= kLeafSize) {
      for (int i = begin; i < end; ++i) leaf_of_[static_cast<size_t>(order_[static_cast<size_t>(i)])] = index;
      return;
    }
    int axis;
    (hi - lo).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) { return nodes_(a, axis) < nodes_(b, axis) || (nodes_(a, axis) == nodes_(b, axis) && a < b); });
    const int left = static_cast<int>(cells_.size());
    cells_.emplace_back();
    cells_.emplace_back();
    cells_[static_cast<size_t>(index)].left = left;
    build(left, begin, mid, index);
    build(left + 1, mid, end, index);
  }

  static Scalar box_distance(const Cell& c, const Vec3& p) { return (c.lo - p).cwiseMax(p - c.hi).cwiseMax(Vec3::Zero()).norm(); }

  // Returns the cell's updated max_distance.
  Scalar visit(int index, const Vec3& p, Scalar scale, int k, std::vector<Change>& changes) {
    Cell& cell = cells_[static_cast<size_t>(index)];
    if (!(scale * box_distance(cell, p) < cell.max_distance)) return cell.max_distance;
    if (cell.left < 0) {
      Scalar max_d = 0;
      for (int i = cell.begin; i < cell.end; ++i) {
        const int n = order_[static_cast<size_t>(i)];
        const Scalar d = scale * (nodes_.row(n).transpose() - p).norm();
        if (d < distance_[static_cast<size_t>(n)]) {
          changes.push_back({n, owner_[static_cast<size_t>(n)], distance_[static_cast<size_t>(n)]});
          owner_[static_cast<size_t>(n)] = k;
          distance_[static_cast<size_t>(n)] = d;
        }
        max_d = std::max(max_d, distance_[static_cast<size_t>(n)]);
      }
      return cells_[static_cast<size_t>(index)].max_distance = max_d;
    }
    const int left = cell.left;
    const Scalar a = visit(left, p, scale, k, changes);
    const Scalar b = visit(left + 1, p, scale, k, changes);
    return cells_[static_cast<size_t>(index)].max_distance = std::max(a, b);
  }

  void refresh_upwards(int leaf) {
    Cell& cell = cells_[static_cast<size_t>(leaf)];
    Scalar max_d = 0;
    for (int i = cell.begin; i < cell.end; ++i) max_d = std::max(max_d, distance_[static_cast<size_t>(order_[static_cast<size_t>(i)])]);
    cell.max_distance = max_d;
    for (int c = cell.parent; c >= 0; c = cells_[static_cast<size_t>(c)].parent) {
      const Cell& l = cells_[static_cast<size_t>(cells_[static_cast<size_t>(c)].left)];
      const Cell& r = cells_[static_cast<size_t>(cells_[static_cast<size_t>(c)].left + 1)];
      cells_[static_cast<size_t>(c)].max_distance = std::max(l.max_distance, r.max_distance);
    }
  }

  const Nodes& nodes_;
  std::vector<int> owner_;
  std::vector<Scalar> distance_;
  std::vector<int> order_;
  std::vector<int> leaf_of_;
  std::vector<Cell> cells_;
  std::vector<Vec3> points_;
  std::vector<Scalar> scales_;
};

}  // namespace fracture
