#pragma once
// Pieces from a node partition (SPEC §6): every tet whose nodes have several owners is split;
// a piece is a face-connected set of (sub-)tets of one owner, so a region that falls apart
// gives several pieces and regions touching only along an edge or at a vertex are separate.
// Pieces under a minimum volume are merged into the face neighbour they share most crack with.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "fracture/fem/mass_properties.hpp"
#include "fracture/mesh/detail/disjoint_sets.hpp"
#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/pieces/merge_small_pieces.hpp"
#include "fracture/split/tet_split.hpp"

namespace fracture {

/// One piece of a fractured body.
template <class Scalar = double>
struct Piece {
  TetMesh<Scalar> mesh;                 ///< its nodes (m) and positively oriented tets; call update_topology() before meshing queries
                                        ///< (left out here: only a piece that is fractured again needs it)
  TriMesh<Scalar> surface;              ///< its boundary, outward; tags: kSurfaceTag (original surface) or kCrackTag
  std::vector<int> surface_parent_tet;  ///< #F: the parent's tet each surface face lies in (for the crack stresses)
  int owner = -1;                       ///< fracture point of its region (the largest one when pieces were merged)
  Scalar volume = 0;                    ///< (m^3)
  MassProperties<Scalar> mass;          ///< at PieceSettings::density, as mass_properties(mesh, density) gives them
  double strain_energy = 0;             ///< (J) the parent's strain energy in its volume (when build_pieces was given the density)
};

/// How pieces are made.
struct PieceSettings {
  SplitSettings split;    ///< cut placement and clamping
  double min_volume = 0;  ///< pieces below this volume (m^3) are merged into a neighbour
  double density = 1;     ///< (kg/m^3) for the pieces' mass properties
};

/// The pieces and what it took to make them.
template <class Scalar = double>
struct PieceSet {
  std::vector<Piece<Scalar>> pieces;
  Scalar crack_area = 0;  ///< area of the cracks between different pieces (m^2), each counted once
  int split_tets = 0;     ///< parent tets that were split
  int merged = 0;         ///< small pieces merged into a neighbour
};

namespace detail {

// Open-addressing (linear probing) map from 64-bit keys to ints, for the split points on mesh
// edges: a few times faster than std::unordered_map, which allocates a node per entry.
class EdgePointMap {
 public:
  explicit EdgePointMap(size_t expected = 0) { reset(expected); }
  // Empty, sized for `expected` entries, keeping the storage.
  void reset(size_t expected) {
    size_t capacity = 16;
    while (capacity < 2 * expected) capacity <<= 1;
    keys_.assign(capacity, kEmpty);
    values_.resize(capacity);
    size_ = 0;
  }
  static std::uint64_t key(int a, int b) { return (static_cast<std::uint64_t>(static_cast<unsigned>(a)) << 32) | static_cast<unsigned>(b); }
  // The value stored for `key`, after storing `value` there when it was absent (`inserted`).
  int find_or_insert(std::uint64_t key, int value, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    size_t i = slot(key);
    for (; keys_[i] != kEmpty; i = (i + 1) & (keys_.size() - 1))
      if (keys_[i] == key) {
        inserted = false;
        return values_[i];
      }
    keys_[i] = key;
    values_[i] = value;
    ++size_;
    inserted = true;
    return value;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no edge has this key (ids are non-negative ints)
  size_t slot(std::uint64_t k) const {
    k ^= k >> 33;  // the murmur3 finalizer: node ids are dense, so mix before masking
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<size_t>(k) & (keys_.size() - 1);
  }
  void grow() {
    std::vector<std::uint64_t> keys(2 * keys_.size(), kEmpty);
    std::vector<int> values(keys.size());
    keys.swap(keys_);
    values.swap(values_);
    for (size_t j = 0; j < keys.size(); ++j) {
      if (keys[j] == kEmpty) continue;
      size_t i = slot(keys[j]);
      while (keys_[i] != kEmpty) i = (i + 1) & (keys_.size() - 1);
      keys_[i] = keys[j];
      values_[i] = values[j];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  size_t size_ = 0;
};

struct BoundaryTriangle {  // a split tet's face triangle on the parent's boundary, outward
  std::array<int, 3> points;
  int slot;
};
template <class Scalar>
struct CrackTriangle {  // out of `slot`'s side, into `other`'s
  std::array<int, 3> points;
  int slot, other;
  Scalar area;
};
struct SurfaceTriangle {  // of one piece, in global point indices
  std::array<int, 3> points;
  int tag, parent;
};

}  // namespace detail

/// The temporaries of build_pieces, kept from one call to the next. At ~50k tets and ~1000
/// pieces a call needs tens of MB of them; allocated afresh, the allocator hands those pages
/// back after each call and every call faults them in again, which on bench_fracture's virtual
/// machine cost more than the work (the pieces phase 85-104 ms against 38 ms). Use one per
/// thread; what it holds between calls means nothing.
template <class Scalar = double>
struct PieceScratch {
  std::vector<int> slot_begin, slot_owner, slot_tet, sub_begin, split_of, boundary_begin, crack_begin;
  std::vector<Scalar> slot_volume, piece_volume, owner_volume;
  std::vector<std::array<int, 4>> sub_points, split_face_point;
  std::vector<detail::BoundaryTriangle> boundary;
  std::vector<detail::CrackTriangle<Scalar>> cracks;
  std::vector<Eigen::Matrix<Scalar, 3, 1>> split_position, nodes;
  detail::EdgePointMap edge_points;
  detail::DisjointSets slots, groups;
  std::vector<int> piece_of_slot, root_piece, piece_owner, final_of_group, final_of_slot, piece_slot_begin, piece_slots, fill;
  std::vector<int> local_of, touched;
  std::vector<detail::PieceContact<Scalar>> contacts;
  std::vector<detail::SurfaceTriangle> triangles;
};

/// Splits the mesh by node owners and assembles the pieces.
/// @param owner        #N owner (fracture point index) of every node
/// @param owner_point  callable (int o) -> position of fracture point o (m), for Bisector cuts
/// @param scratch      temporaries reused between calls (see PieceScratch)
/// @param energy_density optional #T strain-energy density of the parent's tets (J/m^3): each
///                     piece's Piece::strain_energy (a split tet's share by sub-tet volume)
template <class Scalar, class OwnerPoint>
PieceSet<Scalar> build_pieces(const TetMesh<Scalar>& mesh, const std::vector<int>& owner, OwnerPoint&& owner_point, const PieceSettings& settings,
                              PieceScratch<Scalar>& scratch, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* energy_density = nullptr) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const int T = mesh.num_tets(), N = mesh.num_nodes();
  PieceSet<Scalar> result;

  // Slots: one per (tet, owner present in it), in tet order and, in a split tet, in the order
  // its nodes first show each owner. A split tet's sub-tets are stored grouped by slot, with
  // global point indices: nodes keep theirs, split points get N, N+1, ... as they are created
  // (the first tet to create one numbers it; the tets sharing it look it up).
  auto &slot_begin = scratch.slot_begin, &slot_owner = scratch.slot_owner, &slot_tet = scratch.slot_tet, &sub_begin = scratch.sub_begin;
  auto& slot_volume = scratch.slot_volume;
  auto& split_of = scratch.split_of;
  slot_begin.assign(static_cast<size_t>(T) + 1, 0);
  slot_owner.clear();
  slot_tet.clear();
  sub_begin.clear();
  slot_volume.clear();
  split_of.assign(static_cast<size_t>(T), -1);
  auto& sub_points = scratch.sub_points;                                              // per sub-tet, global point indices
  auto &boundary_begin = scratch.boundary_begin, &crack_begin = scratch.crack_begin;  // per split tet, ranges into boundary and cracks
  auto& boundary = scratch.boundary;
  auto& cracks = scratch.cracks;
  auto& split_face_point = scratch.split_face_point;  // per split tet and local face: global index of its face point, or -1
  auto& split_position = scratch.split_position;      // of global point N + i
  sub_points.clear();
  boundary_begin.assign(1, 0);
  crack_begin.assign(1, 0);
  boundary.clear();
  cracks.clear();
  split_face_point.clear();
  split_position.clear();
  size_t mixed = 0;
  for (int t = 0; t < T; ++t) {
    const int o0 = owner[static_cast<size_t>(mesh.tets(t, 0))];
    mixed += o0 != owner[static_cast<size_t>(mesh.tets(t, 1))] || o0 != owner[static_cast<size_t>(mesh.tets(t, 2))] ||
             o0 != owner[static_cast<size_t>(mesh.tets(t, 3))];
  }
  slot_owner.reserve(static_cast<size_t>(T) + 3 * mixed);
  slot_tet.reserve(static_cast<size_t>(T) + 3 * mixed);
  slot_volume.reserve(static_cast<size_t>(T) + 3 * mixed);
  sub_begin.reserve(static_cast<size_t>(T) + 3 * mixed + 1);
  sub_points.reserve(16 * mixed);
  cracks.reserve(6 * mixed);
  split_face_point.reserve(mixed);
  split_position.reserve(4 * mixed);
  detail::EdgePointMap& edge_points = scratch.edge_points;
  edge_points.reset(2 * mixed);
  TetSplit<Scalar> s;
  for (int t = 0; t < T; ++t) {
    slot_begin[static_cast<size_t>(t)] = static_cast<int>(slot_owner.size());
    std::array<int, 4> o{}, ids{};
    std::array<Vec3, 4> x;
    for (int k = 0; k < 4; ++k) {
      ids[static_cast<size_t>(k)] = mesh.tets(t, k);
      o[static_cast<size_t>(k)] = owner[static_cast<size_t>(ids[static_cast<size_t>(k)])];
    }
    if (o[0] == o[1] && o[1] == o[2] && o[2] == o[3]) {
      for (int k = 0; k < 4; ++k) x[static_cast<size_t>(k)] = mesh.nodes.row(ids[static_cast<size_t>(k)]).transpose();
      slot_owner.push_back(o[0]);
      slot_tet.push_back(t);
      slot_volume.push_back(tet_signed_volume(x[0], x[1], x[2], x[3]));
      sub_begin.push_back(static_cast<int>(sub_points.size()));
      continue;
    }
    for (int k = 0; k < 4; ++k) x[static_cast<size_t>(k)] = mesh.nodes.row(ids[static_cast<size_t>(k)]).transpose();
    const int si = static_cast<int>(split_face_point.size());
    split_of[static_cast<size_t>(t)] = si;
    split_tet<Scalar>(t, ids, x, o, owner_point, settings.split, s);

    // Global indices of the split's points.
    std::array<int, 15> g{};
    std::array<int, 4> face_global = {-1, -1, -1, -1};
    for (int f = 0; f < 4; ++f) {
      const int local = s.face_points[static_cast<size_t>(f)];
      if (local < 0) continue;
      // A face with three owners is split on both sides: the neighbour, if it came first, made the point.
      const int u = mesh.neighbors(t, f);
      int id = -1;
      if (u >= 0 && u < t)
        for (int fu = 0; fu < 4; ++fu)
          if (mesh.neighbors(u, fu) == t) id = split_face_point[static_cast<size_t>(split_of[static_cast<size_t>(u)])][static_cast<size_t>(fu)];
      if (id < 0) {
        id = N + static_cast<int>(split_position.size());
        split_position.push_back(s.points[static_cast<size_t>(local)].position);
      }
      face_global[static_cast<size_t>(f)] = g[static_cast<size_t>(local)] = id;
    }
    split_face_point.push_back(face_global);
    for (int i = 0; i < s.num_points; ++i) {
      const auto& pt = s.points[static_cast<size_t>(i)];
      if (pt.key.kind == SplitPointKind::Node) {
        g[static_cast<size_t>(i)] = pt.key.a;
      } else if (pt.key.kind == SplitPointKind::Edge) {
        bool inserted = false;
        g[static_cast<size_t>(i)] =
            edge_points.find_or_insert(detail::EdgePointMap::key(pt.key.a, pt.key.b), N + static_cast<int>(split_position.size()), inserted);
        if (inserted) split_position.push_back(pt.position);
      } else if (pt.key.kind == SplitPointKind::Interior) {
        g[static_cast<size_t>(i)] = N + static_cast<int>(split_position.size());
        split_position.push_back(pt.position);
      }
    }

    // Slots, each with its sub-tets and volume.
    std::array<int, 4> slot_of_owner{};  // per distinct owner of this tet, in o's order
    std::array<int, 4> distinct{};
    int owners = 0;
    for (int k = 0; k < 4; ++k) {
      const int ok = o[static_cast<size_t>(k)];
      bool seen = false;
      for (int q = 0; q < owners; ++q) seen |= distinct[static_cast<size_t>(q)] == ok;
      if (seen) continue;
      distinct[static_cast<size_t>(owners)] = ok;
      slot_of_owner[static_cast<size_t>(owners++)] = static_cast<int>(slot_owner.size());
      sub_begin.push_back(static_cast<int>(sub_points.size()));
      Scalar v = 0;
      for (int st = 0; st < s.num_sub_tets; ++st) {
        const auto& sub = s.sub_tets[static_cast<size_t>(st)];
        if (sub.owner != ok) continue;
        v += sub.volume;
        sub_points.push_back({g[static_cast<size_t>(sub.points[0])], g[static_cast<size_t>(sub.points[1])], g[static_cast<size_t>(sub.points[2])],
                              g[static_cast<size_t>(sub.points[3])]});
      }
      slot_owner.push_back(ok);
      slot_tet.push_back(t);
      slot_volume.push_back(v);
    }
    auto slot_of = [&](int o_) {
      for (int q = 0; q < owners; ++q)
        if (distinct[static_cast<size_t>(q)] == o_) return slot_of_owner[static_cast<size_t>(q)];
      return -1;
    };
    for (int k = 0; k < s.num_face_triangles; ++k) {
      const auto& tri = s.face_triangles[static_cast<size_t>(k)];
      if (mesh.neighbors(t, tri.face) < 0)
        boundary.push_back({{g[static_cast<size_t>(tri.points[0])], g[static_cast<size_t>(tri.points[1])], g[static_cast<size_t>(tri.points[2])]},
                            slot_of(tri.owner)});
    }
    for (int c = 0; c < s.num_cracks; ++c) {
      const auto& crack = s.cracks[static_cast<size_t>(c)];
      cracks.push_back({{g[static_cast<size_t>(crack.points[0])], g[static_cast<size_t>(crack.points[1])], g[static_cast<size_t>(crack.points[2])]},
                        slot_of(crack.owner),
                        slot_of(crack.other),
                        crack.area});
    }
    boundary_begin.push_back(static_cast<int>(boundary.size()));
    crack_begin.push_back(static_cast<int>(cracks.size()));
  }
  const int S = static_cast<int>(slot_owner.size());
  slot_begin[static_cast<size_t>(T)] = S;
  sub_begin.push_back(static_cast<int>(sub_points.size()));
  result.split_tets = static_cast<int>(split_face_point.size());
  auto slot_of = [&](int t, int o) {
    for (int q = slot_begin[static_cast<size_t>(t)]; q < slot_begin[static_cast<size_t>(t) + 1]; ++q)
      if (slot_owner[static_cast<size_t>(q)] == o) return q;
    return -1;
  };

  // Face connectivity: an owner present on a shared face joins its slots on both sides.
  detail::DisjointSets& slots = scratch.slots;
  slots.reset(S);
  for (int t = 0; t < T; ++t)
    for (int f = 0; f < 4; ++f) {
      const int u = mesh.neighbors(t, f);
      if (u < t) continue;
      if (split_of[static_cast<size_t>(t)] < 0 && split_of[static_cast<size_t>(u)] < 0) {  // one owner on both sides
        slots.unite(slot_begin[static_cast<size_t>(t)], slot_begin[static_cast<size_t>(u)]);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int o = owner[static_cast<size_t>(mesh.tets(t, kTetFaces[static_cast<size_t>(f)][static_cast<size_t>(k)]))];
        slots.unite(slot_of(t, o), slot_of(u, o));
      }
    }
  // Pieces numbered in the order of their first slot.
  auto &piece_of_slot = scratch.piece_of_slot, &root_piece = scratch.root_piece;
  piece_of_slot.assign(static_cast<size_t>(S), -1);
  root_piece.assign(static_cast<size_t>(S), -1);
  int P = 0;
  for (int q = 0; q < S; ++q) {
    const int r = slots.find(q);
    if (root_piece[static_cast<size_t>(r)] < 0) root_piece[static_cast<size_t>(r)] = P++;
    piece_of_slot[static_cast<size_t>(q)] = root_piece[static_cast<size_t>(r)];
  }

  // Crack contacts between pieces, and piece volumes.
  using Contact = detail::PieceContact<Scalar>;
  auto& contacts = scratch.contacts;
  contacts.clear();
  contacts.reserve(cracks.size());
  for (const auto& c : cracks) contacts.push_back({piece_of_slot[static_cast<size_t>(c.slot)], piece_of_slot[static_cast<size_t>(c.other)], c.area});
  auto& piece_volume = scratch.piece_volume;
  auto& piece_owner = scratch.piece_owner;
  auto& owner_volume = scratch.owner_volume;
  piece_volume.assign(static_cast<size_t>(P), 0);
  piece_owner.assign(static_cast<size_t>(P), -1);
  owner_volume.assign(static_cast<size_t>(P), -1);
  for (int q = 0; q < S; ++q) piece_volume[static_cast<size_t>(piece_of_slot[static_cast<size_t>(q)])] += slot_volume[static_cast<size_t>(q)];
  for (int p = 0; p < P; ++p) owner_volume[static_cast<size_t>(p)] = piece_volume[static_cast<size_t>(p)];
  for (int q = 0; q < S; ++q) piece_owner[static_cast<size_t>(piece_of_slot[static_cast<size_t>(q)])] = slot_owner[static_cast<size_t>(q)];

  // Merge small pieces, smallest first, into the neighbour with the largest shared crack area.
  detail::DisjointSets& groups = scratch.groups;
  groups.reset(P);
  const Scalar min_volume = static_cast<Scalar>(settings.min_volume);
  if (min_volume > 0) result.merged = detail::merge_small_pieces(contacts, min_volume, piece_volume, piece_owner, owner_volume, groups);
  auto& final_of_group = scratch.final_of_group;
  final_of_group.assign(static_cast<size_t>(P), -1);
  int F = 0;
  for (int p = 0; p < P; ++p)
    if (groups.find(p) == p) final_of_group[static_cast<size_t>(p)] = F++;
  auto& final_of_slot = scratch.final_of_slot;
  final_of_slot.resize(static_cast<size_t>(S));
  for (int q = 0; q < S; ++q)
    final_of_slot[static_cast<size_t>(q)] = final_of_group[static_cast<size_t>(groups.find(piece_of_slot[static_cast<size_t>(q)]))];
  for (const Contact& c : contacts)
    if (groups.find(c.a) != groups.find(c.b)) result.crack_area += c.area;

  // The slots of every piece, in slot (so tet) order.
  auto &piece_slot_begin = scratch.piece_slot_begin, &piece_slots = scratch.piece_slots;
  piece_slot_begin.assign(static_cast<size_t>(F) + 1, 0);
  piece_slots.resize(static_cast<size_t>(S));
  for (int q = 0; q < S; ++q) ++piece_slot_begin[static_cast<size_t>(final_of_slot[static_cast<size_t>(q)]) + 1];
  for (int p = 0; p < F; ++p) piece_slot_begin[static_cast<size_t>(p) + 1] += piece_slot_begin[static_cast<size_t>(p)];
  {
    auto& fill = scratch.fill;
    fill.assign(piece_slot_begin.begin(), piece_slot_begin.end() - 1);
    for (int q = 0; q < S; ++q) piece_slots[static_cast<size_t>(fill[static_cast<size_t>(final_of_slot[static_cast<size_t>(q)])]++)] = q;
  }

  // Each piece maps global point indices to its own, for its tets and again for its surface:
  // the parent's boundary (whole faces of uniform tets, face triangles of split ones) and the
  // cracks to other pieces, oriented out of the piece.
  result.pieces.resize(static_cast<size_t>(F));
  auto& local_of = scratch.local_of;
  local_of.assign(static_cast<size_t>(N) + split_position.size(), -1);
  auto& nodes = scratch.nodes;
  auto& touched = scratch.touched;
  auto& triangles = scratch.triangles;
  auto position = [&](int g) -> Vec3 { return g < N ? Vec3(mesh.nodes.row(g).transpose()) : split_position[static_cast<size_t>(g - N)]; };
  for (int p = 0; p < F; ++p) {
    Piece<Scalar>& piece = result.pieces[static_cast<size_t>(p)];
    nodes.clear();
    touched.clear();
    triangles.clear();
    auto local = [&](int g) {
      int& l = local_of[static_cast<size_t>(g)];
      if (l < 0) {
        l = static_cast<int>(nodes.size());
        touched.push_back(g);
        nodes.push_back(position(g));
      }
      return l;
    };
    MassMoments<Scalar> moments;
    Scalar volume = 0;
    double strain_energy = 0;
    // The piece's tets are written straight into its mesh, local indices as they are assigned.
    Eigen::Index tet_count = 0;
    for (int i = piece_slot_begin[static_cast<size_t>(p)]; i < piece_slot_begin[static_cast<size_t>(p) + 1]; ++i) {
      const int q = piece_slots[static_cast<size_t>(i)];
      tet_count += split_of[static_cast<size_t>(slot_tet[static_cast<size_t>(q)])] < 0
                       ? 1
                       : sub_begin[static_cast<size_t>(q) + 1] - sub_begin[static_cast<size_t>(q)];
    }
    piece.mesh.tets.resize(tet_count, 4);
    int* next_tet = piece.mesh.tets.data();  // row-major n x 4
    for (int i = piece_slot_begin[static_cast<size_t>(p)]; i < piece_slot_begin[static_cast<size_t>(p) + 1]; ++i) {
      const int q = piece_slots[static_cast<size_t>(i)];
      const int t = slot_tet[static_cast<size_t>(q)];
      volume += slot_volume[static_cast<size_t>(q)];
      if (energy_density) strain_energy += static_cast<double>(slot_volume[static_cast<size_t>(q)] * (*energy_density)(t));
      const int si = split_of[static_cast<size_t>(t)];
      if (si < 0) {
        int* l = next_tet;
        next_tet += 4;
        for (int k = 0; k < 4; ++k) l[k] = local(mesh.tets(t, k));
        moments.add(nodes[static_cast<size_t>(l[0])], nodes[static_cast<size_t>(l[1])], nodes[static_cast<size_t>(l[2])],
                    nodes[static_cast<size_t>(l[3])]);
        for (int f = 0; f < 4; ++f)
          if (mesh.neighbors(t, f) < 0)
            triangles.push_back({{mesh.tets(t, kTetFaces[static_cast<size_t>(f)][0]), mesh.tets(t, kTetFaces[static_cast<size_t>(f)][1]),
                                  mesh.tets(t, kTetFaces[static_cast<size_t>(f)][2])},
                                 TriMesh<Scalar>::kSurfaceTag,
                                 t});
        continue;
      }
      for (int k = sub_begin[static_cast<size_t>(q)]; k < sub_begin[static_cast<size_t>(q) + 1]; ++k) {
        const auto& g = sub_points[static_cast<size_t>(k)];
        int* l = next_tet;
        next_tet += 4;
        for (int c = 0; c < 4; ++c) l[c] = local(g[static_cast<size_t>(c)]);
        moments.add(nodes[static_cast<size_t>(l[0])], nodes[static_cast<size_t>(l[1])], nodes[static_cast<size_t>(l[2])],
                    nodes[static_cast<size_t>(l[3])]);
      }
      // The tet's surface triangles, once for all its slots in this piece (they are consecutive).
      if (i > piece_slot_begin[static_cast<size_t>(p)] && slot_tet[static_cast<size_t>(piece_slots[static_cast<size_t>(i) - 1])] == t) continue;
      for (int b = boundary_begin[static_cast<size_t>(si)]; b < boundary_begin[static_cast<size_t>(si) + 1]; ++b)
        if (final_of_slot[static_cast<size_t>(boundary[static_cast<size_t>(b)].slot)] == p)
          triangles.push_back({boundary[static_cast<size_t>(b)].points, TriMesh<Scalar>::kSurfaceTag, t});
      for (int c = crack_begin[static_cast<size_t>(si)]; c < crack_begin[static_cast<size_t>(si) + 1]; ++c) {
        const auto& crack = cracks[static_cast<size_t>(c)];
        const int p1 = final_of_slot[static_cast<size_t>(crack.slot)], p2 = final_of_slot[static_cast<size_t>(crack.other)];
        if (p1 == p2) continue;
        if (p1 == p) triangles.push_back({crack.points, TriMesh<Scalar>::kCrackTag, t});
        if (p2 == p) triangles.push_back({{crack.points[0], crack.points[2], crack.points[1]}, TriMesh<Scalar>::kCrackTag, t});
      }
    }
    for (int g : touched) local_of[static_cast<size_t>(g)] = -1;
    piece.mesh.nodes.resize(static_cast<Eigen::Index>(nodes.size()), 3);
    for (size_t i = 0; i < nodes.size(); ++i) piece.mesh.nodes.row(static_cast<Eigen::Index>(i)) = nodes[i].transpose();
    piece.volume = volume;
    piece.strain_energy = strain_energy;
    piece.mass = moments.finish(settings.density);

    // The surface, with its own compact vertices.
    touched.clear();
    nodes.clear();
    piece.surface.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    piece.surface.tags.resize(static_cast<Eigen::Index>(triangles.size()));
    piece.surface_parent_tet.resize(triangles.size());
    for (size_t f = 0; f < triangles.size(); ++f) {
      for (int k = 0; k < 3; ++k) piece.surface.faces(static_cast<Eigen::Index>(f), k) = local(triangles[f].points[static_cast<size_t>(k)]);
      piece.surface.tags(static_cast<Eigen::Index>(f)) = triangles[f].tag;
      piece.surface_parent_tet[f] = triangles[f].parent;
    }
    for (int g : touched) local_of[static_cast<size_t>(g)] = -1;
    piece.surface.vertices.resize(static_cast<Eigen::Index>(nodes.size()), 3);
    for (size_t i = 0; i < nodes.size(); ++i) piece.surface.vertices.row(static_cast<Eigen::Index>(i)) = nodes[i].transpose();
  }
  // Owners, from the surviving group representatives.
  for (int p = 0; p < P; ++p)
    if (groups.find(p) == p) result.pieces[static_cast<size_t>(final_of_group[static_cast<size_t>(p)])].owner = piece_owner[static_cast<size_t>(p)];
  return result;
}

/// build_pieces with temporaries of its own.
template <class Scalar, class OwnerPoint>
PieceSet<Scalar> build_pieces(const TetMesh<Scalar>& mesh, const std::vector<int>& owner, OwnerPoint&& owner_point, const PieceSettings& settings) {
  PieceScratch<Scalar> scratch;
  return build_pieces(mesh, owner, std::forward<OwnerPoint>(owner_point), settings, scratch);
}

}  // namespace fracture
