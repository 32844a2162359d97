#pragma once
// Isosurface stuffing: quality tetrahedra filling the region where a signed distance is
// negative (Labelle & Shewchuk, "Isosurface Stuffing: Fast Tetrahedral Meshes with Good
// Dihedral Angles", SIGGRAPH 2007), on a uniform body-centred cubic (BCC) lattice.
//
// The lattice is cut where the surface crosses its edges; lattice nodes too close to a cut
// point are warped onto it; every BCC tet is then filled by a stencil chosen from the signs
// of its nodes. With the paper's warp thresholds the dihedral angles of the output lie in
// [10.7829°, 164.8009°], whatever the surface.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/mesh/tet_mesh.hpp"

namespace fracture {

/// A uniform BCC lattice: cube corners at origin + cell * (i, j, k), 0 <= i <= cells.x(), and
/// cube centres at origin + cell * (i + 1/2, j + 1/2, k + 1/2), 0 <= i < cells.x().
template <class Scalar>
struct BccLattice {
  Eigen::Matrix<Scalar, 3, 1> origin = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< first cube corner (m)
  Scalar cell = 0;                                                           ///< cube edge h (m)
  Eigen::Vector3i cells = Eigen::Vector3i::Zero();                           ///< cubes along x, y, z
};

/// Warp thresholds, as fractions of an edge's length (Labelle & Shewchuk 2007, section 4).
struct StuffingSettings {
  double alpha_long = 0.24999;   ///< black (axis-aligned, length h) edges
  double alpha_short = 0.41189;  ///< red (diagonal, length h*sqrt(3)/2) edges
};

/// What the stuffing did.
struct StuffingStats {
  int lattice_points = 0;  ///< BCC nodes evaluated
  int warped_points = 0;   ///< nodes moved onto the surface
  int cut_points = 0;      ///< nodes created where the surface crosses an edge
  int steiner_points = 0;  ///< prisms that needed a centre point (0 on a correct lattice)
};

namespace detail {

// Doubled integer coordinates: corner (i,j,k) is (2i,2j,2k), centre (i,j,k) is (2i+1,...).
using LatticeCoord = std::array<int, 3>;

template <class Scalar, class Phi>
class IsosurfaceStuffer {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  IsosurfaceStuffer(const BccLattice<Scalar>& lattice, Phi& phi, const StuffingSettings& settings)
      : lattice_(lattice), phi_fn_(phi), settings_(settings) {
    const Eigen::Vector3i& n = lattice_.cells;
    corners_ = (n.x() + 1) * (n.y() + 1) * (n.z() + 1);
    const int total = corners_ + n.x() * n.y() * n.z();
    phi_.resize(static_cast<size_t>(total));
    position_.resize(static_cast<size_t>(total));
    node_.assign(static_cast<size_t>(total), -1);
  }

  TetMesh<Scalar> run(StuffingStats* stats) {
    evaluate();
    warp();
    fill();
    TetMesh<Scalar> mesh;
    mesh.nodes.resize(static_cast<Eigen::Index>(out_nodes_.size()), 3);
    for (size_t i = 0; i < out_nodes_.size(); ++i) mesh.nodes.row(static_cast<Eigen::Index>(i)) = out_nodes_[i].transpose();
    mesh.tets.resize(static_cast<Eigen::Index>(out_tets_.size()), 4);
    for (size_t t = 0; t < out_tets_.size(); ++t)
      for (int k = 0; k < 4; ++k) mesh.tets(static_cast<Eigen::Index>(t), k) = out_tets_[t][static_cast<size_t>(k)];
    mesh.update_topology();
    if (stats) *stats = stats_;
    return mesh;
  }

 private:
  bool valid(const LatticeCoord& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] > 2 * lattice_.cells[a]) return false;
    const int parity = c[0] & 1;
    return (c[1] & 1) == parity && (c[2] & 1) == parity;
  }

  int index(const LatticeCoord& c) const {
    const Eigen::Vector3i& n = lattice_.cells;
    if ((c[0] & 1) == 0) return c[0] / 2 + (n.x() + 1) * (c[1] / 2 + (n.y() + 1) * (c[2] / 2));
    return corners_ + (c[0] - 1) / 2 + n.x() * ((c[1] - 1) / 2 + n.y() * ((c[2] - 1) / 2));
  }

  Vec3 rest_position(const LatticeCoord& c) const {
    return lattice_.origin + Vec3(Scalar(c[0]), Scalar(c[1]), Scalar(c[2])) * (lattice_.cell / Scalar(2));
  }

  template <class F>
  void for_each_point(F&& f) const {
    const Eigen::Vector3i& n = lattice_.cells;
    for (int k = 0; k <= 2 * n.z(); ++k)
      for (int j = (k & 1); j <= 2 * n.y(); j += 2)
        for (int i = (k & 1); i <= 2 * n.x(); i += 2) f(LatticeCoord{i, j, k});
  }

  void evaluate() {
    for_each_point([&](const LatticeCoord& c) {
      const int id = index(c);
      position_[static_cast<size_t>(id)] = rest_position(c);
      phi_[static_cast<size_t>(id)] = static_cast<Scalar>(phi_fn_(position_[static_cast<size_t>(id)]));
      ++stats_.lattice_points;
    });
  }

  static int sign(Scalar v) { return v < 0 ? 1 : (v > 0 ? -1 : 0); }  // +1 inside, -1 outside

  // Fraction along a->b (two nodes of opposite sign) where phi vanishes: the linear estimate
  // refined by a few Illinois (modified regula falsi) steps on phi itself, so the surface is
  // followed to second order instead of being cut as a chord. Computed once per edge and
  // used for both warping and cut points, which keeps the quality guarantee intact.
  Scalar crossing(int a, int b) {
    const bool flipped = a > b;
    if (flipped) std::swap(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    auto it = crossings_.find(key);
    if (it == crossings_.end()) it = crossings_.emplace(key, refine_crossing(a, b)).first;
    return flipped ? Scalar(1) - it->second : it->second;
  }

  Scalar refine_crossing(int a, int b) {
    const Vec3 pa = position_[static_cast<size_t>(a)], pb = position_[static_cast<size_t>(b)];
    Scalar lo = 0, hi = 1, f_lo = phi_[static_cast<size_t>(a)], f_hi = phi_[static_cast<size_t>(b)];
    Scalar t = f_lo / (f_lo - f_hi);
    int last_side = 0;
    for (int iteration = 0; iteration < kRefineSteps; ++iteration) {
      const Scalar f = static_cast<Scalar>(phi_fn_(Vec3(pa + t * (pb - pa))));
      if (f == 0 || !std::isfinite(f)) break;
      if ((f < 0) == (f_lo < 0)) {
        lo = t;
        f_lo = f;
        if (last_side == -1) f_hi /= 2;  // Illinois: halve the stale end to keep converging
        last_side = -1;
      } else {
        hi = t;
        f_hi = f;
        if (last_side == 1) f_lo /= 2;
        last_side = 1;
      }
      t = lo + (hi - lo) * f_lo / (f_lo - f_hi);
    }
    return std::clamp(t, Scalar(0), Scalar(1));
  }

  // A node is warped onto the closest cut point on its edges that lies within alpha * length
  // of it; its value becomes 0, which removes the cut points of all its edges. Cut points
  // only disappear, so after one pass every remaining cut point is far enough from both ends.
  void warp() {
    static const int kBlack[6][3] = {{2, 0, 0}, {-2, 0, 0}, {0, 2, 0}, {0, -2, 0}, {0, 0, 2}, {0, 0, -2}};
    static const int kRed[8][3] = {{1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
    const Scalar h = lattice_.cell;
    const Scalar long_len = h, short_len = h * std::sqrt(Scalar(3)) / Scalar(2);
    for_each_point([&](const LatticeCoord& c) {
      const int v = index(c);
      const int sv = sign(phi_[static_cast<size_t>(v)]);
      if (sv == 0) return;
      Scalar best_distance = std::numeric_limits<Scalar>::infinity(), best_t = 0;
      int best = -1;
      auto consider = [&](const int* offset, Scalar alpha, Scalar length) {
        const LatticeCoord w{c[0] + offset[0], c[1] + offset[1], c[2] + offset[2]};
        if (!valid(w)) return;
        const int wi = index(w);
        if (sign(phi_[static_cast<size_t>(wi)]) != -sv) return;
        const Scalar t = crossing(v, wi);
        if (t < alpha && t * length < best_distance) {
          best_distance = t * length;
          best_t = t;
          best = wi;
        }
      };
      for (const auto& o : kBlack) consider(o, Scalar(settings_.alpha_long), long_len);
      for (const auto& o : kRed) consider(o, Scalar(settings_.alpha_short), short_len);
      if (best < 0) return;
      Vec3& p = position_[static_cast<size_t>(v)];
      p += best_t * (position_[static_cast<size_t>(best)] - p);
      phi_[static_cast<size_t>(v)] = 0;
      ++stats_.warped_points;
    });
  }

  int lattice_node(int id) {
    int& n = node_[static_cast<size_t>(id)];
    if (n < 0) {
      n = static_cast<int>(out_nodes_.size());
      out_nodes_.push_back(position_[static_cast<size_t>(id)]);
    }
    return n;
  }

  int cut_node(int a, int b) {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    auto [it, inserted] = cuts_.try_emplace(key, static_cast<int>(out_nodes_.size()));
    if (inserted) {
      const Vec3& pa = position_[static_cast<size_t>(a)];
      const Scalar t = crossing(a, b);
      out_nodes_.push_back(pa + t * (position_[static_cast<size_t>(b)] - pa));
      ++stats_.cut_points;
    }
    return it->second;
  }

  Vec3 out(int n) const { return out_nodes_[static_cast<size_t>(n)]; }

  std::array<int, 4> oriented(std::array<int, 4> t) const {
    if (tet_signed_volume(out(t[0]), out(t[1]), out(t[2]), out(t[3])) < 0) std::swap(t[2], t[3]);
    return t;
  }

  Scalar min_dihedral(const std::array<int, 4>& t) const { return tet_dihedral_angles(out(t[0]), out(t[1]), out(t[2]), out(t[3])).minCoeff(); }

  void emit(int a, int b, int c, int d) { out_tets_.push_back(oriented({a, b, c, d})); }

  // Quadrilateral faces (two inside nodes a, b and the cut points on their edges to the
  // outside node v of a lattice face) must be split the same way by the two tets sharing
  // the face. Returns true when the diagonal starts at a (a - cut(b,v)), false for b.
  // Black base a-b: the parity rule of Labelle & Shewchuk (it depends only on the face, so
  // both sides agree, and makes the two quads of a 2+2 prism cross). Red base: the diagonal
  // joins the cut point on the face's black edge to the opposite inside node.
  bool diagonal_from_a(const LatticeCoord& a, const LatticeCoord& b, const LatticeCoord& v) const {
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (a[k] != b[k] && (a[k] - b[k] == 2 || b[k] - a[k] == 2)) axis = k;
    const bool base_black = axis >= 0 && (a[(axis + 1) % 3] == b[(axis + 1) % 3]) && (a[(axis + 2) % 3] == b[(axis + 2) % 3]);
    if (base_black) {
      int parity = (a[axis] > b[axis]) + ((a[0] & 1) == 0);
      for (int k = 0; k < 3; ++k)
        if (k != axis) parity += v[k] < a[k];
      return parity % 2 == 0;
    }
    // Exactly one of a-v, b-v is black (same parity class).
    const bool av_black = (a[0] & 1) == (v[0] & 1);
    return !av_black;
  }

  // Prism with triangles A, B and lateral edges A[i]-B[i]; quad q joins edges i=q, j=(q+1)%3.
  // diagonal[q] = 0 for A[i]-B[j], 1 for A[j]-B[i], -1 where either is allowed (a quad on the
  // surface, shared with no other tet). Split into three tets by coning from a node on two
  // diagonals; choose the free diagonals for the best smallest dihedral angle.
  void emit_prism(const std::array<int, 3>& A, const std::array<int, 3>& B, std::array<int, 3> diagonal) {
    std::array<std::array<int, 4>, 3> best_tets{};
    Scalar best_quality = -1;
    const int free_q = diagonal[0] < 0 ? 0 : (diagonal[1] < 0 ? 1 : (diagonal[2] < 0 ? 2 : -1));
    for (int choice = 0; choice < (free_q >= 0 ? 2 : 1); ++choice) {
      if (free_q >= 0) diagonal[static_cast<size_t>(free_q)] = choice;
      std::array<std::array<int, 4>, 3> tets{};
      if (!cone_prism(A, B, diagonal, tets)) continue;
      Scalar quality = std::numeric_limits<Scalar>::infinity();
      for (const auto& t : tets) quality = std::min(quality, min_dihedral(oriented(t)));
      if (quality > best_quality) {
        best_quality = quality;
        best_tets = tets;
      }
    }
    if (best_quality >= 0) {
      for (const auto& t : best_tets) emit(t[0], t[1], t[2], t[3]);
      return;
    }
    // Cyclic diagonals cannot be split without a new node: cone from the prism's centre.
    ++stats_.steiner_points;
    Vec3 centre = Vec3::Zero();
    for (int i = 0; i < 3; ++i) centre += out(A[static_cast<size_t>(i)]) + out(B[static_cast<size_t>(i)]);
    const int c = static_cast<int>(out_nodes_.size());
    out_nodes_.push_back(centre / Scalar(6));
    emit(c, A[0], A[1], A[2]);
    emit(c, B[0], B[1], B[2]);
    for (int q = 0; q < 3; ++q) {
      const int i = q, j = (q + 1) % 3;
      const int ai = A[static_cast<size_t>(i)], aj = A[static_cast<size_t>(j)], bi = B[static_cast<size_t>(i)], bj = B[static_cast<size_t>(j)];
      if (diagonal[static_cast<size_t>(q)] == 0) {
        emit(c, ai, aj, bj);
        emit(c, ai, bj, bi);
      } else {
        emit(c, ai, aj, bi);
        emit(c, aj, bj, bi);
      }
    }
  }

  static bool cone_prism(const std::array<int, 3>& A, const std::array<int, 3>& B, const std::array<int, 3>& diagonal,
                         std::array<std::array<int, 4>, 3>& tets) {
    // Vertices 0..2 are A, 3..5 are B. Faces as vertex triples.
    std::array<std::array<int, 3>, 8> faces{};
    std::array<int, 6> degree{};
    faces[0] = {0, 1, 2};
    faces[1] = {3, 4, 5};
    for (int q = 0; q < 3; ++q) {
      const int i = q, j = (q + 1) % 3;
      if (diagonal[static_cast<size_t>(q)] == 0) {  // A[i]-B[j]
        faces[static_cast<size_t>(2 + 2 * q)] = {i, j, 3 + j};
        faces[static_cast<size_t>(3 + 2 * q)] = {i, 3 + j, 3 + i};
        ++degree[static_cast<size_t>(i)];
        ++degree[static_cast<size_t>(3 + j)];
      } else {  // A[j]-B[i]
        faces[static_cast<size_t>(2 + 2 * q)] = {i, j, 3 + i};
        faces[static_cast<size_t>(3 + 2 * q)] = {j, 3 + j, 3 + i};
        ++degree[static_cast<size_t>(j)];
        ++degree[static_cast<size_t>(3 + i)];
      }
    }
    int apex = -1;
    for (int v = 0; v < 6 && apex < 0; ++v)
      if (degree[static_cast<size_t>(v)] == 2) apex = v;
    if (apex < 0) return false;
    auto id = [&](int v) { return v < 3 ? A[static_cast<size_t>(v)] : B[static_cast<size_t>(v - 3)]; };
    int n = 0;
    for (const auto& f : faces) {
      if (f[0] == apex || f[1] == apex || f[2] == apex) continue;
      if (n == 3) return false;
      tets[static_cast<size_t>(n++)] = {id(apex), id(f[0]), id(f[1]), id(f[2])};
    }
    return n == 3;
  }

  void fill() {
    const Eigen::Vector3i& n = lattice_.cells;
    // Every BCC tet has one black edge between two cube centres c1, c2 = c1 + 2 e_axis and
    // one along an edge of the square face between them.
    for (int k = 1; k < 2 * n.z(); k += 2)
      for (int j = 1; j < 2 * n.y(); j += 2)
        for (int i = 1; i < 2 * n.x(); i += 2)
          for (int axis = 0; axis < 3; ++axis) {
            LatticeCoord c1{i, j, k}, c2 = c1;
            c2[static_cast<size_t>(axis)] += 2;
            if (!valid(c2)) continue;
            LatticeCoord face = c1;
            face[static_cast<size_t>(axis)] += 1;
            const int b = (axis + 1) % 3, c = (axis + 2) % 3;
            static const int kSquare[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (int e = 0; e < 4; ++e) {
              LatticeCoord v1 = face, v2 = face;
              v1[static_cast<size_t>(b)] += kSquare[e][0];
              v1[static_cast<size_t>(c)] += kSquare[e][1];
              v2[static_cast<size_t>(b)] += kSquare[(e + 1) % 4][0];
              v2[static_cast<size_t>(c)] += kSquare[(e + 1) % 4][1];
              stuff_tet({c1, c2, v1, v2});
            }
          }
  }

  void stuff_tet(const std::array<LatticeCoord, 4>& coord) {
    std::array<int, 4> id{}, s{};
    int np = 0, nm = 0;  // nodes inside and outside (the rest lie on the surface)
    for (int q = 0; q < 4; ++q) {
      id[static_cast<size_t>(q)] = index(coord[static_cast<size_t>(q)]);
      s[static_cast<size_t>(q)] = sign(phi_[static_cast<size_t>(id[static_cast<size_t>(q)])]);
      np += s[static_cast<size_t>(q)] > 0;
      nm += s[static_cast<size_t>(q)] < 0;
    }
    // No inside node: nothing to fill. This includes tets with all four nodes warped onto
    // the surface, which are slivers lying along it (Labelle & Shewchuk discard them too).
    if (np == 0) return;
    if (nm == 0) {
      emit(lattice_node(id[0]), lattice_node(id[1]), lattice_node(id[2]), lattice_node(id[3]));
      return;
    }
    // Group local indices by sign.
    std::array<int, 4> plus{}, zero{}, minus{};
    int ip = 0, iz = 0, im = 0;
    for (int q = 0; q < 4; ++q) {
      if (s[static_cast<size_t>(q)] > 0)
        plus[static_cast<size_t>(ip++)] = q;
      else if (s[static_cast<size_t>(q)] == 0)
        zero[static_cast<size_t>(iz++)] = q;
      else
        minus[static_cast<size_t>(im++)] = q;
    }
    auto L = [&](int q) { return lattice_node(id[static_cast<size_t>(q)]); };
    auto C = [&](int q, int r) { return cut_node(id[static_cast<size_t>(q)], id[static_cast<size_t>(r)]); };
    auto from_a = [&](int qa, int qb, int qv) {
      return diagonal_from_a(coord[static_cast<size_t>(qa)], coord[static_cast<size_t>(qb)], coord[static_cast<size_t>(qv)]);
    };
    if (nm == 1 && np == 1) {  // + 0 0 -
      emit(L(plus[0]), L(zero[0]), L(zero[1]), C(plus[0], minus[0]));
    } else if (nm == 1 && np == 2) {  // + + 0 -: pyramid over the quad on face (a, b, m)
      const int a = plus[0], b = plus[1], m = minus[0], z = zero[0];
      if (from_a(a, b, m)) {
        emit(L(z), L(a), L(b), C(b, m));
        emit(L(z), L(a), C(b, m), C(a, m));
      } else {
        emit(L(z), L(a), L(b), C(a, m));
        emit(L(z), L(b), C(b, m), C(a, m));
      }
    } else if (nm == 1 && np == 3) {  // + + + -: prism between the inside face and the cuts
      const int m = minus[0];
      const std::array<int, 3> A = {L(plus[0]), L(plus[1]), L(plus[2])};
      const std::array<int, 3> B = {C(plus[0], m), C(plus[1], m), C(plus[2], m)};
      std::array<int, 3> diagonal{};
      for (int q = 0; q < 3; ++q)
        diagonal[static_cast<size_t>(q)] = from_a(plus[static_cast<size_t>(q)], plus[static_cast<size_t>((q + 1) % 3)], m) ? 0 : 1;
      emit_prism(A, B, diagonal);
    } else if (nm == 2 && np == 1) {  // + 0 - -
      emit(L(plus[0]), L(zero[0]), C(plus[0], minus[0]), C(plus[0], minus[1]));
    } else if (nm == 2 && np == 2) {  // + + - -: prism (a, cut(a,m1), cut(a,m2)) - (b, ...)
      const int a = plus[0], b = plus[1], m1 = minus[0], m2 = minus[1];
      const std::array<int, 3> A = {L(a), C(a, m1), C(a, m2)};
      const std::array<int, 3> B = {L(b), C(b, m1), C(b, m2)};
      // Quad 0 = (a, cut(a,m1), cut(b,m1), b) on face (a,b,m1); quad 2 = (cut(a,m2), a, b,
      // cut(b,m2)) on face (a,b,m2); quad 1 lies on the surface and is free.
      const std::array<int, 3> diagonal = {from_a(a, b, m1) ? 0 : 1, -1, from_a(a, b, m2) ? 1 : 0};
      emit_prism(A, B, diagonal);
    } else if (nm == 3) {  // + - - -
      emit(L(plus[0]), C(plus[0], minus[0]), C(plus[0], minus[1]), C(plus[0], minus[2]));
    }
  }

  const BccLattice<Scalar>& lattice_;
  Phi& phi_fn_;
  StuffingSettings settings_;
  int corners_ = 0;
  std::vector<Scalar> phi_;
  std::vector<Vec3> position_;
  std::vector<int> node_;
  static constexpr int kRefineSteps = 3;
  std::unordered_map<std::uint64_t, int> cuts_;
  std::unordered_map<std::uint64_t, Scalar> crossings_;
  std::vector<Vec3> out_nodes_;
  std::vector<std::array<int, 4>> out_tets_;
  StuffingStats stats_;
};

}  // namespace detail

/// Tetrahedralizes {x : phi(x) < 0} inside the lattice's box.
/// @param lattice  the BCC lattice; its outer layer of nodes must lie outside the region.
/// @param phi      callable Scalar(const Eigen::Matrix<Scalar,3,1>& x): signed distance (m),
///                 negative inside; called at every lattice node and along the edges the
///                 surface crosses. Exact (or a good approximation) within one cell of the
///                 surface; farther away only its sign matters.
/// @return a mesh whose boundary nodes lie on the zero set of phi's linear interpolant along
///         lattice edges; positively oriented tets, topology up to date.
template <class Scalar, class Phi>
TetMesh<Scalar> isosurface_stuffing(const BccLattice<Scalar>& lattice, Phi&& phi, const StuffingSettings& settings = {},
                                    StuffingStats* stats = nullptr) {
  detail::IsosurfaceStuffer<Scalar, std::remove_reference_t<Phi>> stuffer(lattice, phi, settings);
  return stuffer.run(stats);
}

}  // namespace fracture
