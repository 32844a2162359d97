#pragma once
// fracture_body: from a body's strain-energy field to its pieces (SPEC §4-7). Fracture points
// are drawn where the energy is and added one at a time while the crack energy Gc * A_F stays
// within eta * E_S; the node partition and the crack area are updated incrementally (only the
// nodes a new point takes over and the tets around them are touched); then the pieces are
// assembled and given velocities by the tau solve.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/detail/fnv1a.hpp"
#include "fracture/detail/timing.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/pieces/build_pieces.hpp"
#include "fracture/pieces/principal_frame.hpp"
#include "fracture/result.hpp"
#include "fracture/sampling/energy_cdf.hpp"
#include "fracture/sampling/rng.hpp"
#include "fracture/split/node_partition.hpp"
#include "fracture/split/tet_split.hpp"
#include "fracture/velocity/local_energy_limit.hpp"
#include "fracture/velocity/tau_velocities.hpp"

namespace fracture {

/// What the fracture-point distribution follows.
enum class SamplingWeight {
  StrainEnergy,   ///< psi_e V_e: point density per volume follows psi, independent of the mesh (default)
  EnergyDensity,  ///< psi_e alone (the thesis): small tets get as many points as large ones
};

/// How nodes are assigned to fracture points.
enum class PartitionDistance {
  Euclidean,       ///< nearest point (Voronoi)
  EnergyWeighted,  ///< Zheng & James 2010: distance times (psi_k / mean psi)^(1/3) of the point's tet,
                   ///< so high-energy points own smaller cells (pieces of similar energy)
};

/// Which strain energy pays for cracks. With all of it, any impact past the strength has eta E_S
/// to spend, and a brittle material's small Gc buys as many pieces as the budgets allow: the count
/// jumps from 1 to the budget at the threshold. Only the energy stored above the strength's energy
/// density psi_t = sigma_t^2 / 2E (uniaxial tension at the strength) grows from zero there, so a
/// body just past its threshold cracks into a few pieces and shatters only far above it, as
/// brittle bodies do. (Grady, "Local inertial effects in dynamic fragmentation", J. Appl. Phys.
/// 53, 1982, balances the fracture energy of the fragments against the energy available at
/// failure; here that is the energy beyond what the material holds at its strength.)
enum class CrackEnergy {
  Total,          ///< E_S (Zheng & James 2010; SPEC §4)
  AboveStrength,  ///< integral of (psi - sigma_t^2 / 2E)+ dV; E_S when there is no strength criterion
};

/// How the pieces' velocities share the released energy.
enum class PieceSpeeds {
  GlobalShare,  ///< one tau for all pieces: Delta KE = E_S - E_F exactly (Zheng & James 2010, SPEC §7)
  LocalEnergy,  ///< the tau velocities, each piece limited to the energy released in it; Delta KE <= E_S - E_F
};

/// Settings of one fracture event. Every field has a default; units are SI.
struct FractureSettings {
  double toughness = 0;  ///< Gc (J/m^2); 0 takes the material's
  double eta = 0.8;      ///< fraction of E_S that crack surfaces may consume (Zheng & James: 0.8)
  SamplingWeight sampling = SamplingWeight::StrainEnergy;
  PartitionDistance distance = PartitionDistance::Euclidean;
  CutPlacement cut = CutPlacement::Midpoint;
  double cut_clamp = 0.1;                   ///< cut points keep this fraction away from nodes
  std::uint64_t seed = 1;                   ///< same seed, same pieces
  int max_points = 256;                     ///< budget of fracture points per event
  double min_piece_volume = 0;              ///< (m^3); 0 uses min_piece_volume_fraction
  double min_piece_volume_fraction = 1e-4;  ///< of the body's volume, when min_piece_volume is 0
  bool always_break = false;                ///< the thesis: break into two at least, whatever the energy
  /// (Pa) a crack needs a principal stress above this somewhere; < 0: the material's tensile
  /// strength; 0: no stress criterion (the energy alone decides, the thesis)
  double tensile_strength = -1;
  /// Which strain energy pays for cracks (Gc A_F <= eta times it).
  CrackEnergy crack_energy = CrackEnergy::AboveStrength;
  /// How the released energy E_S - E_F is shared among the pieces (SPEC §7 and
  /// velocity/local_energy_limit.hpp).
  PieceSpeeds speeds = PieceSpeeds::LocalEnergy;
};

/// Why an impact left its body whole, for programs (the message beside it says it for people).
enum class HoldReason {
  None,             ///< it broke
  BelowStrength,    ///< the largest principal stress is below the tensile strength
  NoEnergy,         ///< no strain energy (above the strength's energy density, with CrackEnergy::AboveStrength)
  CracksTooCostly,  ///< two pieces would need more crack energy than eta times the energy that pays for cracks
  SinglePiece,      ///< the fracture points left one piece
  PieceBudget,      ///< more pieces than the piece budget (break_body's max_pieces)
  StillPreparing,   ///< FractureSystem: the body's preparation had not finished
  TetBudget,        ///< FractureSystem: preparing it would exceed the scene's tet budget
};

/// Short stable name of a hold reason, for logs and JSON.
inline const char* to_string(HoldReason reason) {
  switch (reason) {
    case HoldReason::None: return "none";
    case HoldReason::BelowStrength: return "below_strength";
    case HoldReason::NoEnergy: return "no_energy";
    case HoldReason::CracksTooCostly: return "cracks_too_costly";
    case HoldReason::SinglePiece: return "single_piece";
    case HoldReason::PieceBudget: return "piece_budget";
    case HoldReason::StillPreparing: return "still_preparing";
    case HoldReason::TetBudget: return "tet_budget";
  }
  return "unknown";
}

/// The outcome of one fracture event.
template <class Scalar = double>
struct FractureResult {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  bool fractured = false;
  HoldReason hold = HoldReason::None;  ///< why the body did not break
  std::string reason;                  ///< the same, with its numbers (empty when it broke)
  double strain_energy = 0;            ///< E_S (J)
  double available_energy = 0;         ///< eta times crack_energy_source (J): what cracks may consume
  double crack_energy_source = 0;      ///< E_S, or with CrackEnergy::AboveStrength the strain energy above the strength's density (J)
  double max_principal_stress = 0;     ///< the largest principal stress of any tet (Pa, tension positive)
  double fracture_energy = 0;          ///< E_F = Gc A_F of the final cracks (J)
  double crack_area = 0;               ///< A_F (m^2)
  double incremental_crack_area = 0;   ///< A_F as the point loop tracked it: crack_area to rounding when no piece was merged
  int points = 0;                      ///< fracture points used
  bool points_budget_reached = false;
  int split_tets = 0;     ///< parent tets cut
  int merged_pieces = 0;  ///< small pieces merged into neighbours
  std::vector<Piece<Scalar>> pieces;
  std::vector<MassProperties<Scalar>> mass;       ///< per piece (kg, m, kg m^2 about the centre)
  std::vector<PrincipalFrame<Scalar>> principal;  ///< per piece
  std::vector<Vec3> linear_velocity;              ///< per piece, of its centre of mass (m/s)
  std::vector<Vec3> angular_velocity;             ///< per piece (rad/s)
  double tau = 0, tau_a = 0, tau_b = 0;           ///< the tau solve (s, J/s^2, J/s)
  double kinetic_energy_gain = 0;                 ///< Delta KE of the pieces over the parent's rigid motion (J), <= E_S - E_F
  double dissipated_energy = 0;                   ///< E_S - E_F - Delta KE (J), >= 0: what PieceSpeeds::LocalEnergy did not give the pieces
  int speed_limited_pieces = 0;                   ///< pieces held to their own energy (PieceSpeeds::LocalEnergy)
  double max_relative_speed = 0;                  ///< largest piece-centre speed relative to the parent's rigid motion (m/s)
  /// v_e = sqrt(2 psi_max / rho) (m/s): with LocalEnergy no piece's own share moves it faster
  /// than this relative to the parent; the common momentum correction (correction_speed) adds to it
  double elastic_speed_bound = 0;
  double correction_speed = 0;                                         ///< (m/s) see local_energy_limit.hpp
  double ms_points = 0, ms_split = 0, ms_pieces = 0, ms_velocity = 0;  ///< phase times (ms)
};

namespace detail {

// Which of the six node pairs of a tet share an owner, one bit each (63: all one owner).
inline int owner_pattern(const std::array<int, 4>& o) {
  return (o[0] == o[1]) | (o[0] == o[2]) << 1 | (o[0] == o[3]) << 2 | (o[1] == o[2]) << 3 | (o[1] == o[3]) << 4 | (o[2] == o[3]) << 5;
}
constexpr int kUniformPattern = 63;

// The crack areas of the last kRemembered cut patterns a tet had (with Midpoint cuts the area
// is a function of the pattern), replaced round robin: 32 bytes for doubles, two tets a cache line.
template <class Scalar>
struct PatternAreas {
  static constexpr int kRemembered = 3;
  Scalar area[kRemembered];
  unsigned char code[kRemembered] = {kUniformPattern, kUniformPattern, kUniformPattern};  // uniform: empty (never cut)
  unsigned char next = 0;
};

// A tet's crack area and pattern before the point being tried, for undoing it.
template <class Scalar>
struct CrackBefore {
  int tet;
  Scalar area;
  unsigned char pattern;
};

// Crack area of tet t, whose nodes `ids` have the owners `o` (at least two distinct).
template <class Scalar, class Partition>
Scalar tet_crack_area(const TetMesh<Scalar>& mesh, const std::array<int, 4>& ids, const std::array<int, 4>& o, const Partition& partition,
                      const SplitSettings& split) {
  std::array<Eigen::Matrix<Scalar, 3, 1>, 4> x;
  for (int k = 0; k < 4; ++k) x[static_cast<size_t>(k)] = mesh.nodes.row(ids[static_cast<size_t>(k)]).transpose();
  return split_crack_area<Scalar>(
      ids, x, o, [&](int k) { return partition.point(k); }, split);
}

// The crack area of a piece (m^2): its faces tagged kCrackTag.
template <class Scalar>
double crack_area(const TriMesh<Scalar>& s) {
  double area = 0;
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.tags.size() == 0 || s.tags(f) != TriMesh<Scalar>::kCrackTag) continue;
    const Eigen::Matrix<Scalar, 3, 1> p0 = s.vertices.row(s.faces(f, 0)).transpose();
    area += 0.5 * static_cast<double>((s.vertices.row(s.faces(f, 1)).transpose() - p0).cross(s.vertices.row(s.faces(f, 2)).transpose() - p0).norm());
  }
  return area;
}

// The speeds' phase after the tau solve: with LocalEnergy, each piece held to e_d = E_S,d - Gc A_d / 2
// (velocity/local_energy_limit.hpp); either way, the kinetic energy given and the rest dissipated.
template <class Scalar>
void limit_piece_speeds(FractureResult<Scalar>& r, const StrainEnergy<Scalar>& energy, const Material& material, double Gc,
                        const RigidMotion<Scalar>& motion, PieceSpeeds speeds) {
  const double released = std::max(0.0, r.strain_energy - r.fracture_energy);
  const double psi_max = energy.energy_density.size() ? static_cast<double>(energy.energy_density.maxCoeff()) : 0.0;
  r.elastic_speed_bound = std::sqrt(2 * std::max(0.0, psi_max) / material.density);
  std::vector<double> budget(r.pieces.size(), std::numeric_limits<double>::infinity());
  if (speeds == PieceSpeeds::LocalEnergy)
    for (size_t d = 0; d < r.pieces.size(); ++d) budget[d] = r.pieces[d].strain_energy - 0.5 * Gc * crack_area(r.pieces[d].surface);
  const LocalEnergyLimit limit = local_energy_limit(r.mass, motion, budget, r.linear_velocity, r.angular_velocity);
  r.kinetic_energy_gain = limit.kinetic_energy_gain;
  r.dissipated_energy = std::max(0.0, released - limit.kinetic_energy_gain);
  r.speed_limited_pieces = limit.limited_pieces;
  r.max_relative_speed = limit.max_relative_speed;
  r.correction_speed = limit.correction_speed;
}

}  // namespace detail

/// The temporaries of fracture_body, kept from one call to the next (see PieceScratch: fresh
/// pages for them can cost more than the work). Use one per thread; what it holds between
/// calls means nothing.
template <class Scalar = double>
struct FractureScratch {
  std::vector<int> first, around, fill, points_in_tet, stamp;
  std::vector<Scalar> crack;
  std::vector<unsigned char> pattern;
  std::vector<detail::PatternAreas<Scalar>> pattern_areas;
  std::vector<detail::CrackBefore<Scalar>> crack_before;
  std::vector<typename NodePartition<Scalar>::Change> changes;
  PieceScratch<Scalar> pieces;
};

namespace detail {

// The settings and the field fracture_body is given, checked; Gc (J/m^2) on success.
template <class Scalar>
Result<double> check_fracture_inputs(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const Material& material,
                                     const FractureSettings& settings) {
  const int T = mesh.num_tets();
  if (!(settings.toughness >= 0) || !std::isfinite(settings.toughness))  // 0 means the material's; a negative or NaN override is a mistake
    return Error{ErrorCode::InvalidArgument, "fracture: settings.toughness Gc = " + std::to_string(settings.toughness) +
                                                 " must be finite and > 0 (J/m^2), or 0 for the material's"};
  const double Gc = settings.toughness > 0 ? settings.toughness : material.toughness;
  if (!(Gc > 0) || !std::isfinite(Gc)) return Error{ErrorCode::InvalidArgument, "fracture: toughness Gc must be positive and finite"};
  if (!(settings.eta > 0 && settings.eta < 1)) return Error{ErrorCode::InvalidArgument, "fracture: eta must lie in (0, 1)"};
  if (!(material.density > 0) || !std::isfinite(material.density)) return Error{ErrorCode::InvalidArgument, "fracture: density must be positive"};
  if (settings.max_points < 2) return Error{ErrorCode::InvalidArgument, "fracture: max_points must be at least 2"};
  if (T == 0 || static_cast<int>(energy.energy.size()) != T || static_cast<int>(energy.stress.size()) != T ||
      static_cast<int>(mesh.neighbors.rows()) != T)
    return Error{ErrorCode::InvalidArgument, "fracture: the strain-energy field does not match the mesh (or topology is missing)"};
  if (!std::isfinite(energy.total) || !energy.energy.allFinite())
    return Error{ErrorCode::NonFiniteValue, "fracture: the strain energy contains NaN or Inf"};
  return Gc;
}

// SPEC §4, which energy pays for cracks and where points fall: all of E_S, or only what is stored
// above the strength's energy density psi_t (CrackEnergy::AboveStrength; psi_t > 0). Sets the
// result's crack_energy_source and available_energy; returns each tet's sampling weight.
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> crack_energy_field(const StrainEnergy<Scalar>& energy,
                                                            const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& volume, const FractureSettings& settings,
                                                            double psi_strength, FractureResult<Scalar>& r) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weight = settings.sampling == SamplingWeight::StrainEnergy ? energy.energy : energy.energy_density;
  r.crack_energy_source = energy.total;
  if (psi_strength > 0) {
    r.crack_energy_source = 0;
    for (int t = 0; t < weight.size(); ++t) {
      const double excess = std::max(0.0, static_cast<double>(energy.energy_density(t)) - psi_strength);
      r.crack_energy_source += excess * static_cast<double>(volume(t));
      weight(t) = static_cast<Scalar>(settings.sampling == SamplingWeight::StrainEnergy ? excess * static_cast<double>(volume(t)) : excess);
    }
  }
  r.available_energy = settings.eta * r.crack_energy_source;
  return weight;
}

// The tets around each node, as compressed rows: around[first[n] .. first[n + 1]).
template <class Scalar>
void tets_around_nodes(const TetMesh<Scalar>& mesh, std::vector<int>& first, std::vector<int>& around, std::vector<int>& fill) {
  const int T = mesh.num_tets(), N = mesh.num_nodes();
  first.assign(static_cast<size_t>(N) + 1, 0);
  around.resize(static_cast<size_t>(T) * 4);
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 4; ++k) ++first[static_cast<size_t>(mesh.tets(t, k)) + 1];
  for (int n = 0; n < N; ++n) first[static_cast<size_t>(n) + 1] += first[static_cast<size_t>(n)];
  fill.assign(first.begin(), first.end() - 1);
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 4; ++k) around[static_cast<size_t>(fill[static_cast<size_t>(mesh.tets(t, k))]++)] = t;
}

// SPEC §5, the crack area A_F of the partition, kept up to date point by point: a new point
// re-cuts only the tets around the nodes it took, and the last point can be undone.
template <class Scalar>
class CrackTracker {
 public:
  CrackTracker(const TetMesh<Scalar>& mesh, const SplitSettings& split, FractureScratch<Scalar>& scratch)
      : mesh_(mesh), split_(split), pattern_decides_(split.placement == CutPlacement::Midpoint), s_(scratch) {
    const size_t T = static_cast<size_t>(mesh.num_tets());
    tets_around_nodes(mesh, s_.first, s_.around, s_.fill);
    s_.crack.assign(T, 0);
    s_.stamp.assign(T, -1);
    // Each tet's owner_pattern(). With Midpoint cuts the crack depends only on the pattern (which
    // nodes share an owner, not which owner), so a tet whose pattern did not change keeps its area.
    s_.pattern.assign(T, kUniformPattern);
    // With Midpoint cuts a tet often comes back to a pattern it had (a region is taken over node
    // by node): the areas computed so far, by (tet, pattern), are looked up instead of splitting
    // the tet again (the same number). A few per tet, next to each other: one cache line a lookup.
    s_.pattern_areas.assign(pattern_decides_ ? T : 0, PatternAreas<Scalar>{});
  }

  double area() const { return area_; }

  // Point k moved the nodes in `changes` to new owners: re-cut the tets around them.
  template <class Partition, class Changes>
  void update(int k, const Changes& changes, const Partition& partition) {
    s_.crack_before.clear();
    if (k == 0) return;  // the first point takes every node: no tet is cut
    for (const auto& c : changes)
      for (int i = s_.first[static_cast<size_t>(c.node)]; i < s_.first[static_cast<size_t>(c.node) + 1]; ++i) {
        const int u = s_.around[static_cast<size_t>(i)];
        if (s_.stamp[static_cast<size_t>(u)] == k) continue;
        s_.stamp[static_cast<size_t>(u)] = k;
        recut(u, partition);
      }
  }

  // Back to the areas before the last update().
  void undo() {
    for (const auto& b : s_.crack_before) {
      area_ += static_cast<double>(b.area - s_.crack[static_cast<size_t>(b.tet)]);
      s_.crack[static_cast<size_t>(b.tet)] = b.area;
      s_.pattern[static_cast<size_t>(b.tet)] = b.pattern;
    }
  }

 private:
  template <class Partition>
  void recut(int u, const Partition& partition) {
    std::array<int, 4> ids{}, o{};
    for (int q = 0; q < 4; ++q) {
      ids[static_cast<size_t>(q)] = mesh_.tets(u, q);
      o[static_cast<size_t>(q)] = partition.owner(ids[static_cast<size_t>(q)]);
    }
    const int code = owner_pattern(o);
    unsigned char& old_code = s_.pattern[static_cast<size_t>(u)];
    if (code == old_code && (code == kUniformPattern || pattern_decides_)) return;
    s_.crack_before.push_back({u, s_.crack[static_cast<size_t>(u)], old_code});
    old_code = static_cast<unsigned char>(code);
    Scalar a_new = 0;
    if (code != kUniformPattern)
      a_new = pattern_decides_ ? remembered_area(u, code, ids, o, partition) : tet_crack_area(mesh_, ids, o, partition, split_);
    area_ += static_cast<double>(a_new - s_.crack[static_cast<size_t>(u)]);
    s_.crack[static_cast<size_t>(u)] = a_new;
  }

  template <class Partition>
  Scalar remembered_area(int u, int code, const std::array<int, 4>& ids, const std::array<int, 4>& o, const Partition& partition) {
    auto& known = s_.pattern_areas[static_cast<size_t>(u)];
    int j = 0;
    while (j < known.kRemembered && known.code[j] != code) ++j;
    if (j == known.kRemembered) {
      j = known.next;
      known.next = static_cast<unsigned char>((j + 1) % known.kRemembered);
      known.code[j] = static_cast<unsigned char>(code);
      known.area[j] = tet_crack_area(mesh_, ids, o, partition, split_);
    }
    return known.area[j];
  }

  const TetMesh<Scalar>& mesh_;
  const SplitSettings& split_;
  const bool pattern_decides_;
  FractureScratch<Scalar>& s_;
  double area_ = 0;
};

// SPEC §4, the fracture points: drawn one at a time from `cdf` (a tet holding four is drawn
// again), each added to the partition and the cracks, until one would cost Gc A_F over the
// available energy (undone) or the budget is spent. Adds to r's point and split times.
template <class Scalar>
void place_fracture_points(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const EnergyCdf& cdf, double mean_density, double Gc,
                           const FractureSettings& settings, NodePartition<Scalar>& partition, CrackTracker<Scalar>& cracks,
                           FractureScratch<Scalar>& scratch, FractureResult<Scalar>& r) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  auto& points_in_tet = scratch.points_in_tet;
  auto& changes = scratch.changes;
  points_in_tet.assign(static_cast<size_t>(mesh.num_tets()), 0);
  Rng rng(settings.seed);
  for (int k = 0; k < settings.max_points; ++k) {
    auto tp = std::chrono::steady_clock::now();
    int t = -1;
    for (int attempt = 0; attempt < 64 && t < 0; ++attempt) {
      const int candidate = cdf.draw(rng);
      if (points_in_tet[static_cast<size_t>(candidate)] < 4) t = candidate;
    }
    if (t < 0) break;
    const Vec3 p = uniform_point_in_tet<Scalar>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                                mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose(), rng);
    Scalar scale = 1;
    if (settings.distance == PartitionDistance::EnergyWeighted)
      scale = static_cast<Scalar>(std::clamp(std::cbrt(static_cast<double>(energy.energy_density(t)) / mean_density), 0.25, 4.0));
    r.ms_points += lap_ms(tp);

    changes.clear();
    partition.add_point(p, scale, changes);
    ++points_in_tet[static_cast<size_t>(t)];
    cracks.update(k, changes, partition);
    r.ms_split += lap_ms(tp);

    const bool too_costly = Gc * cracks.area() > r.available_energy;
    if (k >= 1 && too_costly && !(k == 1 && settings.always_break)) {
      partition.remove_last_point(changes);
      cracks.undo();
      --points_in_tet[static_cast<size_t>(t)];
      r.ms_split += lap_ms(tp);
      break;
    }
    if (k + 1 == settings.max_points) r.points_budget_reached = true;
  }
}

// SPEC §6, the pieces of the partition with their mass properties and principal frames.
template <class Scalar>
void make_pieces(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const NodePartition<Scalar>& partition, const SplitSettings& split,
                 double density, double min_volume, double Gc, PieceScratch<Scalar>& scratch, FractureResult<Scalar>& r) {
  PieceSettings piece_settings;
  piece_settings.split = split;
  piece_settings.density = density;
  piece_settings.min_volume = min_volume;
  PieceSet<Scalar> set = build_pieces(
      mesh, partition.owners(), [&](int o) { return partition.point(o); }, piece_settings, scratch, &energy.energy_density);
  r.split_tets = set.split_tets;
  r.merged_pieces = set.merged;
  r.crack_area = static_cast<double>(set.crack_area);
  r.fracture_energy = Gc * r.crack_area;
  r.pieces = std::move(set.pieces);
  r.mass.reserve(r.pieces.size());
  for (const auto& piece : r.pieces) {
    r.mass.push_back(piece.mass);  // accumulated while the piece was assembled
    r.principal.push_back(principal_frame<Scalar>(r.mass.back().inertia));
  }
}

// SPEC §7, the pieces' velocities: the tau solve, then each piece's share of the energy.
template <class Scalar>
void piece_velocities(const StrainEnergy<Scalar>& energy, const Material& material, double Gc, const RigidMotion<Scalar>& motion, PieceSpeeds speeds,
                      FractureResult<Scalar>& r) {
  std::vector<const TriMesh<Scalar>*> surfaces;
  std::vector<const std::vector<int>*> parents;
  for (const auto& piece : r.pieces) {
    surfaces.push_back(&piece.surface);
    parents.push_back(&piece.surface_parent_tet);
  }
  const TauVelocities<Scalar> tau = tau_velocities(surfaces, parents, energy.stress, r.mass, motion, r.strain_energy - r.fracture_energy);
  r.tau = tau.tau;
  r.tau_a = tau.a;
  r.tau_b = tau.b;
  r.linear_velocity = tau.linear_velocity;
  r.angular_velocity = tau.angular_velocity;
  limit_piece_speeds(r, energy, material, Gc, motion, speeds);
}

}  // namespace detail

/// Fractures a body whose strain-energy field is `energy` (from strain_energy()): the stress
/// criterion, the energy that pays for cracks, the fracture points and their cracks, the pieces
/// and their velocities (SPEC §4-§7).
/// @param mesh      the body's rest mesh (m), topology up to date
/// @param material  density (kg/m^3) and toughness Gc (J/m^2) (settings.toughness overrides Gc)
/// @param motion    the body's rigid motion at the impact (its centre of mass and velocities)
/// @param scratch   temporaries reused between calls (an engine keeps one per thread)
/// Errors: InvalidArgument for settings out of range or arrays that do not match the mesh,
/// NonFiniteValue for NaN energies.
template <class Scalar>
Result<FractureResult<Scalar>> fracture_body(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const Material& material,
                                             const RigidMotion<Scalar>& motion, const FractureSettings& settings, FractureScratch<Scalar>& scratch) {
  const Result<double> checked = detail::check_fracture_inputs(mesh, energy, material, settings);
  if (!checked) return checked.error();
  const double Gc = checked.value();
  const int T = mesh.num_tets();
  FractureResult<Scalar> r;
  r.strain_energy = energy.total;
  r.available_energy = settings.eta * energy.total;
  // Stress criterion: no crack starts where the material holds.
  const double strength = settings.tensile_strength < 0 ? material.tensile_strength : settings.tensile_strength;
  r.max_principal_stress = energy.max_principal_stress;
  if (strength > 0 && r.max_principal_stress <= strength && !settings.always_break) {
    r.hold = HoldReason::BelowStrength;
    r.reason = "the largest principal stress (" + std::to_string(r.max_principal_stress * 1e-6) + " MPa) is below the tensile strength (" +
               std::to_string(strength * 1e-6) + " MPa)";
    return r;
  }

  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> volume(T);
  for (int t = 0; t < T; ++t)
    volume(t) = tet_signed_volume<Scalar>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                          mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose());
  const double psi_strength = settings.crack_energy == CrackEnergy::AboveStrength && strength > 0 && !settings.always_break
                                  ? strength * strength / (2 * material.youngs_modulus)
                                  : 0.0;
  const EnergyCdf cdf(detail::crack_energy_field(energy, volume, settings, psi_strength, r));
  if (!(cdf.total() > 0) || !(energy.total > 0)) {
    r.hold = HoldReason::NoEnergy;
    r.reason =
        psi_strength > 0 ? "no strain energy above the strength's energy density (" + std::to_string(psi_strength) + " J/m^3)" : "no strain energy";
    return r;
  }

  NodePartition<Scalar> partition(mesh.nodes);
  SplitSettings split;
  split.placement = settings.cut;
  split.clamp = settings.cut_clamp;
  detail::CrackTracker<Scalar> cracks(mesh, split, scratch);
  detail::place_fracture_points(mesh, energy, cdf, energy.total / static_cast<double>(volume.sum()), Gc, settings, partition, cracks, scratch, r);
  r.points = partition.num_points();
  r.incremental_crack_area = cracks.area();
  if (r.points < 2) {
    r.hold = HoldReason::CracksTooCostly;
    r.reason = std::string("two pieces would need more than eta * ") + (psi_strength > 0 ? "(E_S above the strength)" : "E_S") + " = " +
               std::to_string(r.available_energy) + " J of crack energy";
    return r;
  }

  auto tq = std::chrono::steady_clock::now();
  const double min_volume =
      settings.min_piece_volume > 0 ? settings.min_piece_volume : settings.min_piece_volume_fraction * static_cast<double>(volume.sum());
  detail::make_pieces(mesh, energy, partition, split, material.density, min_volume, Gc, scratch.pieces, r);
  r.ms_pieces = detail::lap_ms(tq);  // with the mass properties
  if (r.pieces.size() < 2) {
    r.hold = HoldReason::SinglePiece;
    r.reason = "the fracture points left a single piece";
    r.fractured = false;
    return r;
  }
  detail::piece_velocities(energy, material, Gc, motion, settings.speeds, r);
  r.ms_velocity = detail::lap_ms(tq);
  r.fractured = true;
  return r;
}

/// fracture_body with temporaries of its own.
template <class Scalar>
Result<FractureResult<Scalar>> fracture_body(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const Material& material,
                                             const RigidMotion<Scalar>& motion, const FractureSettings& settings = {}) {
  FractureScratch<Scalar> scratch;
  return fracture_body(mesh, energy, material, motion, settings, scratch);
}

/// FNV-1a hash of the pieces' geometry and velocities: equal results give equal hashes.
template <class Scalar>
std::uint64_t hash_pieces(const FractureResult<Scalar>& r) {
  std::uint64_t h = detail::kFnvOffset;
  auto mix = [&](const void* data, size_t bytes) { h = detail::fnv1a(h, data, bytes); };
  const size_t count = r.pieces.size();
  mix(&count, sizeof count);
  for (size_t i = 0; i < count; ++i) {
    const auto& m = r.pieces[i].mesh;
    mix(m.nodes.data(), sizeof(Scalar) * static_cast<size_t>(m.nodes.size()));
    mix(m.tets.data(), sizeof(int) * static_cast<size_t>(m.tets.size()));
    mix(r.linear_velocity[i].data(), sizeof(Scalar) * 3);
    mix(r.angular_velocity[i].data(), sizeof(Scalar) * 3);
  }
  return h;
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FRACTURE Result<FractureResult<double>> fracture_body<double>(const TetMesh<double>&, const StrainEnergy<double>&,
                                                                                       const Material&, const RigidMotion<double>&,
                                                                                       const FractureSettings&);
FRACTURE_EXTERN_TEMPLATE_FRACTURE Result<FractureResult<double>> fracture_body<double>(const TetMesh<double>&, const StrainEnergy<double>&,
                                                                                       const Material&, const RigidMotion<double>&,
                                                                                       const FractureSettings&, FractureScratch<double>&);
FRACTURE_EXTERN_TEMPLATE_FRACTURE std::uint64_t hash_pieces<double>(const FractureResult<double>&);
}  // namespace fracture
#endif
