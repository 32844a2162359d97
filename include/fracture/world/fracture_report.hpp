#pragma once
// What FractureSystem::update() did in one step: the fracture events (which body broke into which
// bodies, the energies and the time each phase took), impacts that did not break a body, and
// every budget that stopped something.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fracture/fracture_body.hpp"
#include "fracture/result.hpp"
#include "fracture/world/world.hpp"

namespace fracture {

/// One piece of a fracture event as it entered the world (or, as dust, did not).
struct PieceBody {
  BodyId id;                                                   ///< its body in the World; invalid for dust
  bool breakable = false;                                      ///< it can break again (prepared lazily, when first hit hard enough)
  bool dust = false;                                           ///< below DebrisSettings::dust_size and not simulated (DustPolicy::Remove)
  double mass = 0;                                             ///< (kg)
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< at insertion, world (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< at insertion, world (rad/s)
  /// Maps the parent's rest frame (the frame of FractureEvent::result's meshes) to the piece's
  /// body frame (centre of mass at the origin, principal axes): render its surface with
  /// body_from_rest, then the body's world pose.
  Eigen::Isometry3d body_from_rest = Eigen::Isometry3d::Identity();
};

/// Wall-clock time of one fracture event by phase (ms). prepare .. shapes ran on a worker
/// (break_body); world and wait on the simulation thread, inside update().
struct FractureTimings {
  double prepare = 0;                                      ///< lazy preparation of a piece hit for the first time (0 if it was ready)
  double load = 0;                                         ///< contact load (make_impact_load)
  double solve = 0;                                        ///< quasi-static solve, strain energy and its material-length average
  double points = 0, split = 0, pieces = 0, velocity = 0;  ///< fracture_body's phases
  double shapes = 0;                                       ///< collision hulls of the pieces (piece_shape)
  double pipeline = 0;                                     ///< all of the worker's part
  double world = 0;                                        ///< simulation thread: the swap (removing the body, creating the pieces' bodies)
  double wait = 0;   ///< simulation thread: update() blocked on the worker at the insertion step (0 when it was ready)
  double total = 0;  ///< pipeline + world
};

/// A body that broke.
struct FractureEvent {
  BodyId parent;
  int depth = 0;  ///< 0: a registered body; 1: a piece of one; ...
  std::vector<PieceBody> pieces;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();       ///< total impulse the body received in the step (N·s)
  Eigen::Vector3d impact_point = Eigen::Vector3d::Zero();  ///< impulse-weighted contact point (m)
  double speed_change = 0;                                 ///< |impulse| / mass (m/s)
  double contact_time = 0;                                 ///< t_c of the strongest contact (s)
  double strain_energy_uncapped = 0;                       ///< E_S of the quasi-static solve (J)
  double kinetic_energy_removed = 0;                       ///< this body's share of the kinetic energy the collision removed (J)
  double strain_energy = 0;                                ///< E_S after the energy cap (J)
  double max_principal_stress = 0;  ///< what the strength was checked against: the largest principal stress, averaged over the material length (Pa)
  double fracture_energy = 0;       ///< E_F = Gc A_F (J)
  double kinetic_energy_gain = 0;   ///< the pieces' kinetic energy over the parent's rigid motion (J), <= E_S - E_F
  double dissipated_energy = 0;     ///< E_S - E_F the pieces did not receive (J; FractureSettings::speeds)
  int points = 0;                   ///< fracture points
  bool points_budget_reached = false;
  std::uint64_t hash = 0;   ///< hash_pieces of the result: same inputs, same seed, same hash
  std::uint64_t seed = 0;   ///< the seed the event used
  int collision_parts = 0;  ///< convex hulls of all the pieces (a concave piece gets several)
  int latency_steps = 0;    ///< update()s from the impact's decision to its last piece's insertion
  int dust_pieces = 0;      ///< pieces not simulated (DebrisSettings)
  double dust_mass = 0;     ///< (kg) their mass
  FractureTimings ms;
  std::shared_ptr<const FractureResult<double>> result;  ///< the pieces' meshes and surfaces (parent's rest frame), velocities, mass
};

/// An impact above the threshold that did not break its body.
struct UnbrokenImpact {
  BodyId body;
  double speed_change = 0;             ///< (m/s)
  double strain_energy = 0;            ///< after the cap (J)
  HoldReason hold = HoldReason::None;  ///< why it held
  std::string reason;                  ///< the same, with its numbers
  double max_principal_stress = 0;     ///< what the strength was checked against (Pa; 0 when no solve ran)
};

/// The budgets of FractureSystemSettings that can stop or defer work.
enum class Budget {
  EventsPerStep,   ///< max_events_per_step: impacts skipped this step
  PiecesPerEvent,  ///< max_pieces_per_event: fewer fracture points, or the body held
  Debris,          ///< max_debris: old debris removed, or an event allowed fewer pieces
  Tets,            ///< tet_budget / min_tets_per_body: a body or piece left unbreakable
  Insertion,       ///< max_inserts_per_step / max_insert_ms_per_step: a swap deferred to a later step
};

/// Short stable name of a budget, for logs and JSON.
inline const char* to_string(Budget budget) {
  switch (budget) {
    case Budget::EventsPerStep: return "events_per_step";
    case Budget::PiecesPerEvent: return "pieces_per_event";
    case Budget::Debris: return "debris";
    case Budget::Tets: return "tets";
    case Budget::Insertion: return "insertion";
  }
  return "unknown";
}

/// A budget that was reached, and what it stopped.
struct BudgetReached {
  Budget budget = Budget::PiecesPerEvent;
  std::string message;
};

/// A failure found during update() (bad input found late, a pipeline that failed): the body
/// involved, if any, stays unbreakable.
struct ReportedError {
  ErrorCode code = ErrorCode::InternalError;
  BodyId body;  ///< invalid when no single body is involved
  std::string message;
};

/// A registered body that was prepared and breaks, but less accurately.
struct ReportedWarning {
  WarningCode code = WarningCode::VolumetricLocking;
  BodyId body;
  std::string message;
};

/// The outcome of one FractureSystem::update().
struct StepReport {
  int contact_events = 0;  ///< contact points read from the World
  int impacts = 0;         ///< bodies whose impulse crossed the threshold
  std::vector<FractureEvent> events;
  std::vector<UnbrokenImpact> unbroken;
  std::vector<BodyId> prepared;           ///< bodies whose preparation finished this step (now breakable)
  int in_flight = 0;                      ///< impacts decided whose pieces are not all in the world yet (after this update)
  int deferred_pieces = 0;                ///< pieces of swaps the insertion budget left for a later step
  double wait_ms = 0;                     ///< of `ms`, blocked waiting for workers' results
  double insert_ms = 0;                   ///< of `ms`, creating pieces' bodies and removing their parents
  int removed_debris = 0;                 ///< pieces the debris policy removed (asleep, too old, or to make room under max_debris)
  double removed_debris_mass = 0;         ///< (kg)
  std::vector<BudgetReached> budgets;     ///< every budget that was reached, with what it stopped
  std::vector<ReportedError> errors;      ///< failures (bad input found late); the body involved stays unbreakable
  std::vector<ReportedWarning> warnings;  ///< PreparedBody::warnings of a registered body (e.g. volumetric locking for nu close
                                          ///< to 0.5); once per body, in the step its preparation ends
  double ms = 0;                          ///< all of update() (ms)
};

}  // namespace fracture
