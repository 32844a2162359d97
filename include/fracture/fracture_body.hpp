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

/// Fractures a body whose strain-energy field is `energy` (from strain_energy()).
/// @param mesh      the body's rest mesh (m), topology up to date
/// @param material  density (kg/m^3) and toughness Gc (J/m^2) (settings.toughness overrides Gc)
/// @param motion    the body's rigid motion at the impact (its centre of mass and velocities)
/// @param scratch   temporaries reused between calls (an engine keeps one per thread)
/// Errors: InvalidArgument for settings out of range or arrays that do not match the mesh,
/// NonFiniteValue for NaN energies.
template <class Scalar>
Result<FractureResult<Scalar>> fracture_body(const TetMesh<Scalar>& mesh, const StrainEnergy<Scalar>& energy, const Material& material,
                                             const RigidMotion<Scalar>& motion, const FractureSettings& settings, FractureScratch<Scalar>& scratch) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const int T = mesh.num_tets(), N = mesh.num_nodes();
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

  // Sampling distribution and, for the weighted distance, each tet's scale.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> volume(T);
  for (int t = 0; t < T; ++t)
    volume(t) = tet_signed_volume<Scalar>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                          mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose());
  // The energy that pays for cracks (and where points fall): all of E_S, or only what is stored
  // above the strength's energy density (CrackEnergy::AboveStrength).
  const double psi_strength = settings.crack_energy == CrackEnergy::AboveStrength && strength > 0 && !settings.always_break
                                  ? strength * strength / (2 * material.youngs_modulus)
                                  : 0.0;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> weight = settings.sampling == SamplingWeight::StrainEnergy ? energy.energy : energy.energy_density;
  r.crack_energy_source = energy.total;
  if (psi_strength > 0) {
    r.crack_energy_source = 0;
    for (int t = 0; t < T; ++t) {
      const double excess = std::max(0.0, static_cast<double>(energy.energy_density(t)) - psi_strength);
      r.crack_energy_source += excess * static_cast<double>(volume(t));
      weight(t) = static_cast<Scalar>(settings.sampling == SamplingWeight::StrainEnergy ? excess * static_cast<double>(volume(t)) : excess);
    }
    r.available_energy = settings.eta * r.crack_energy_source;
  }
  const EnergyCdf cdf(weight);
  if (!(cdf.total() > 0) || !(energy.total > 0)) {
    r.hold = HoldReason::NoEnergy;
    r.reason =
        psi_strength > 0 ? "no strain energy above the strength's energy density (" + std::to_string(psi_strength) + " J/m^3)" : "no strain energy";
    return r;
  }
  const double mean_density = energy.total / static_cast<double>(volume.sum());

  // Tets around each node (CSR), to find the tets a new point re-splits.
  auto &first = scratch.first, &around = scratch.around;
  first.assign(static_cast<size_t>(N) + 1, 0);
  around.resize(static_cast<size_t>(T) * 4);
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < 4; ++k) ++first[static_cast<size_t>(mesh.tets(t, k)) + 1];
  for (int n = 0; n < N; ++n) first[static_cast<size_t>(n) + 1] += first[static_cast<size_t>(n)];
  {
    auto& fill = scratch.fill;
    fill.assign(first.begin(), first.end() - 1);
    for (int t = 0; t < T; ++t)
      for (int k = 0; k < 4; ++k) around[static_cast<size_t>(fill[static_cast<size_t>(mesh.tets(t, k))]++)] = t;
  }

  NodePartition<Scalar> partition(mesh.nodes);
  SplitSettings split;
  split.placement = settings.cut;
  split.clamp = settings.cut_clamp;
  auto& crack = scratch.crack;
  auto &points_in_tet = scratch.points_in_tet, &stamp = scratch.stamp;
  auto& changes = scratch.changes;
  crack.assign(static_cast<size_t>(T), 0);
  points_in_tet.assign(static_cast<size_t>(T), 0);
  stamp.assign(static_cast<size_t>(T), -1);
  // Each tet's owner_pattern(). With Midpoint cuts the crack depends only on the pattern (which
  // nodes share an owner, not which owner), so a tet whose pattern did not change keeps its area.
  auto& pattern = scratch.pattern;
  pattern.assign(static_cast<size_t>(T), detail::kUniformPattern);
  const bool pattern_decides = settings.cut == CutPlacement::Midpoint;
  auto& crack_before = scratch.crack_before;  // for undoing the last point
  // With Midpoint cuts a tet's crack area is a function of its pattern alone, and a tet often
  // comes back to a pattern it had (a region is taken over node by node): the areas computed so
  // far, by (tet, pattern), are looked up instead of splitting the tet again (the same number).
  // A few (pattern, area) pairs per tet, next to each other: one cache line per lookup, and
  // a table small enough to stay mostly in cache.
  auto& pattern_areas = scratch.pattern_areas;
  pattern_areas.assign(pattern_decides ? static_cast<size_t>(T) : 0, detail::PatternAreas<Scalar>{});
  Rng rng(settings.seed);
  double area = 0;
  int drawn_tet = -1;

  for (int k = 0; k < settings.max_points; ++k) {
    auto tp = std::chrono::steady_clock::now();
    // A tet that already holds 4 points is drawn again (a bounded number of times).
    int t = -1;
    for (int attempt = 0; attempt < 64 && t < 0; ++attempt) {
      const int candidate = cdf.draw(rng);
      if (points_in_tet[static_cast<size_t>(candidate)] < 4) t = candidate;
    }
    if (t < 0) break;
    drawn_tet = t;
    const Vec3 p = uniform_point_in_tet<Scalar>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                                mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose(), rng);
    Scalar scale = 1;
    if (settings.distance == PartitionDistance::EnergyWeighted)
      scale = static_cast<Scalar>(std::clamp(std::cbrt(static_cast<double>(energy.energy_density(t)) / mean_density), 0.25, 4.0));
    r.ms_points += detail::lap_ms(tp);

    changes.clear();
    partition.add_point(p, scale, changes);
    ++points_in_tet[static_cast<size_t>(t)];
    crack_before.clear();
    // The first point takes every node: no tet is cut, nothing to re-split.
    if (k > 0) {
      for (const auto& c : changes)
        for (int i = first[static_cast<size_t>(c.node)]; i < first[static_cast<size_t>(c.node) + 1]; ++i) {
          const int u = around[static_cast<size_t>(i)];
          if (stamp[static_cast<size_t>(u)] == k) continue;
          stamp[static_cast<size_t>(u)] = k;
          std::array<int, 4> ids{}, o{};
          for (int q = 0; q < 4; ++q) {
            ids[static_cast<size_t>(q)] = mesh.tets(u, q);
            o[static_cast<size_t>(q)] = partition.owner(ids[static_cast<size_t>(q)]);
          }
          const int code = detail::owner_pattern(o);
          unsigned char& old_code = pattern[static_cast<size_t>(u)];
          if (code == old_code && (code == detail::kUniformPattern || pattern_decides)) continue;
          crack_before.push_back({u, crack[static_cast<size_t>(u)], old_code});
          old_code = static_cast<unsigned char>(code);
          Scalar a_new = 0;
          if (code != detail::kUniformPattern) {
            if (pattern_decides) {
              auto& known = pattern_areas[static_cast<size_t>(u)];
              int j = 0;
              while (j < known.kRemembered && known.code[j] != code) ++j;
              if (j == known.kRemembered) {
                j = known.next;
                known.next = static_cast<unsigned char>((j + 1) % known.kRemembered);
                known.code[j] = static_cast<unsigned char>(code);
                known.area[j] = detail::tet_crack_area(mesh, ids, o, partition, split);
              }
              a_new = known.area[j];
            } else {
              a_new = detail::tet_crack_area(mesh, ids, o, partition, split);
            }
          }
          area += static_cast<double>(a_new - crack[static_cast<size_t>(u)]);
          crack[static_cast<size_t>(u)] = a_new;
        }
    }
    r.ms_split += detail::lap_ms(tp);

    const bool too_costly = Gc * area > r.available_energy;
    if (k >= 1 && too_costly && !(k == 1 && settings.always_break)) {
      // Undo this point: the partition, the crack areas and the point count of its tet.
      partition.remove_last_point(changes);
      for (const auto& b : crack_before) {
        area += static_cast<double>(b.area - crack[static_cast<size_t>(b.tet)]);
        crack[static_cast<size_t>(b.tet)] = b.area;
        pattern[static_cast<size_t>(b.tet)] = b.pattern;
      }
      --points_in_tet[static_cast<size_t>(drawn_tet)];
      r.ms_split += detail::lap_ms(tp);
      break;
    }
    if (k + 1 == settings.max_points) r.points_budget_reached = true;
  }
  r.points = partition.num_points();
  r.incremental_crack_area = area;
  if (r.points < 2) {
    r.hold = HoldReason::CracksTooCostly;
    r.reason = std::string("two pieces would need more than eta * ") + (psi_strength > 0 ? "(E_S above the strength)" : "E_S") + " = " +
               std::to_string(r.available_energy) + " J of crack energy";
    return r;
  }

  // Pieces.
  auto tq = std::chrono::steady_clock::now();
  PieceSettings piece_settings;
  piece_settings.split = split;
  piece_settings.density = material.density;
  piece_settings.min_volume =
      settings.min_piece_volume > 0 ? settings.min_piece_volume : settings.min_piece_volume_fraction * static_cast<double>(volume.sum());
  PieceSet<Scalar> set = build_pieces(
      mesh, partition.owners(), [&](int o) { return partition.point(o); }, piece_settings, scratch.pieces, &energy.energy_density);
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
  r.ms_pieces = detail::lap_ms(tq);  // with the mass properties
  if (r.pieces.size() < 2) {
    r.hold = HoldReason::SinglePiece;
    r.reason = "the fracture points left a single piece";
    r.fractured = false;
    return r;
  }

  // Velocities.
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
  detail::limit_piece_speeds(r, energy, material, Gc, motion, settings.speeds);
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
