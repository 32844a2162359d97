#pragma once
// Merging pieces under a minimum volume into a face neighbour (SPEC §7: tiny pieces would get
// huge speeds). Smallest first; each goes into the neighbour it shares the most crack area with.

#include <algorithm>
#include <iterator>
#include <set>
#include <utility>
#include <vector>

#include "fracture/mesh/detail/disjoint_sets.hpp"

namespace fracture::detail {

/// A crack between two pieces, one entry per crack triangle.
template <class Scalar>
struct PieceContact {
  int a, b;
  Scalar area;
};

/// Merges, while any piece (group root) with a neighbour is under `min_volume`, the smallest (the
/// lowest index among equal volumes) into the neighbour with the largest shared crack area (the
/// lowest index among equal areas). `volume`, `owner` and `owner_volume` are per piece and are
/// kept up to date at the roots of `groups`: the merged piece keeps the owner of the larger
/// owner volume. Each group keeps the sorted list of its contacts to other groups, so a merge
/// costs the two lists, not a pass over all contacts, and the shared areas are summed in
/// contact order as a pass over all contacts would. @return the number of merges
template <class Scalar>
int merge_small_pieces(const std::vector<PieceContact<Scalar>>& contacts, Scalar min_volume, std::vector<Scalar>& volume, std::vector<int>& owner,
                       std::vector<Scalar>& owner_volume, DisjointSets& groups) {
  const int P = static_cast<int>(volume.size());
  // Usually no piece is small: then the contact lists are not worth building.
  bool any_small = false;
  for (int p = 0; p < P; ++p) any_small |= groups.find(p) == p && volume[static_cast<size_t>(p)] < min_volume;
  if (!any_small) return 0;
  std::vector<std::vector<int>> incident(static_cast<size_t>(P));  // per root: its contacts to other groups, ascending
  {
    std::vector<int> degree(static_cast<size_t>(P), 0);
    for (const auto& contact : contacts) {
      const int a = groups.find(contact.a), b = groups.find(contact.b);
      if (a != b) ++degree[static_cast<size_t>(a)], ++degree[static_cast<size_t>(b)];
    }
    for (int p = 0; p < P; ++p) incident[static_cast<size_t>(p)].reserve(static_cast<size_t>(degree[static_cast<size_t>(p)]));
  }
  for (int c = 0; c < static_cast<int>(contacts.size()); ++c) {
    const int a = groups.find(contacts[static_cast<size_t>(c)].a), b = groups.find(contacts[static_cast<size_t>(c)].b);
    if (a == b) continue;
    incident[static_cast<size_t>(a)].push_back(c);
    incident[static_cast<size_t>(b)].push_back(c);
  }
  // Candidates by (volume, index): begin() is the piece the smallest-first rule picks.
  std::set<std::pair<Scalar, int>> small;
  for (int p = 0; p < P; ++p)
    if (groups.find(p) == p && !incident[static_cast<size_t>(p)].empty() && volume[static_cast<size_t>(p)] < min_volume)
      small.insert({volume[static_cast<size_t>(p)], p});

  int merged = 0;
  std::vector<int> entry(static_cast<size_t>(P), -1);  // per neighbour root: its index in `shared`
  std::vector<std::pair<int, Scalar>> shared;          // (neighbour root, crack area shared with it)
  std::vector<int> joined;
  while (!small.empty()) {
    const int smallest = small.begin()->second;
    small.erase(small.begin());
    shared.clear();
    for (int c : incident[static_cast<size_t>(smallest)]) {
      const auto& contact = contacts[static_cast<size_t>(c)];
      const int a = groups.find(contact.a), b = groups.find(contact.b);
      const int other = a == smallest ? b : a;
      int& e = entry[static_cast<size_t>(other)];
      if (e < 0) {
        e = static_cast<int>(shared.size());
        shared.push_back({other, Scalar(0)});
      }
      shared[static_cast<size_t>(e)].second += contact.area;
    }
    int best = -1;
    Scalar best_area = 0;
    for (const auto& [neighbour, area] : shared) {
      entry[static_cast<size_t>(neighbour)] = -1;
      if (best < 0 || area > best_area || (area == best_area && neighbour < best)) {
        best = neighbour;
        best_area = area;
      }
    }
    small.erase({volume[static_cast<size_t>(best)], best});
    const Scalar v = volume[static_cast<size_t>(smallest)] + volume[static_cast<size_t>(best)];
    const bool keep_best = owner_volume[static_cast<size_t>(best)] >= owner_volume[static_cast<size_t>(smallest)];
    const int keep_owner = keep_best ? owner[static_cast<size_t>(best)] : owner[static_cast<size_t>(smallest)];
    const Scalar keep_owner_volume = std::max(owner_volume[static_cast<size_t>(best)], owner_volume[static_cast<size_t>(smallest)]);
    groups.unite(smallest, best);
    const int root = groups.find(smallest);
    volume[static_cast<size_t>(root)] = v;
    owner[static_cast<size_t>(root)] = keep_owner;
    owner_volume[static_cast<size_t>(root)] = keep_owner_volume;
    ++merged;

    // The merged group's contacts: both lists, without those now inside it (they were between the two).
    auto& ls = incident[static_cast<size_t>(smallest)];
    auto& lb = incident[static_cast<size_t>(best)];
    joined.clear();
    std::merge(ls.begin(), ls.end(), lb.begin(), lb.end(), std::back_inserter(joined));
    std::vector<int> kept;
    kept.reserve(joined.size());
    for (size_t i = 0; i < joined.size(); ++i) {
      if (i > 0 && joined[i] == joined[i - 1]) continue;
      const auto& contact = contacts[static_cast<size_t>(joined[i])];
      if (groups.find(contact.a) != groups.find(contact.b)) kept.push_back(joined[i]);
    }
    ls.clear();
    ls.shrink_to_fit();
    lb.clear();
    lb.shrink_to_fit();
    incident[static_cast<size_t>(root)] = std::move(kept);
    if (!incident[static_cast<size_t>(root)].empty() && v < min_volume) small.insert({v, root});
  }
  return merged;
}

}  // namespace fracture::detail
