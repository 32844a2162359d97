#pragma once
// Disjoint sets (union-find) with path halving and union by size, for connected components.

#include <numeric>
#include <utility>
#include <vector>

namespace fracture::detail {

class DisjointSets {
 public:
  explicit DisjointSets(int n = 0) { reset(n); }

  // n singletons again, keeping the storage.
  void reset(int n) {
    parent_.resize(static_cast<size_t>(n));
    std::iota(parent_.begin(), parent_.end(), 0);
    size_.assign(static_cast<size_t>(n), 1);
  }

  int find(int i) {
    while (parent_[static_cast<size_t>(i)] != i) {
      int& p = parent_[static_cast<size_t>(i)];
      p = parent_[static_cast<size_t>(p)];
      i = p;
    }
    return i;
  }

  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[static_cast<size_t>(a)] < size_[static_cast<size_t>(b)]) std::swap(a, b);
    parent_[static_cast<size_t>(b)] = a;
    size_[static_cast<size_t>(a)] += size_[static_cast<size_t>(b)];
  }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

}  // namespace fracture::detail
