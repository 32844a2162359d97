#pragma once
// One headless drop: a breakable body falls onto a static ground in a real engine and
// FractureSystem breaks it; what happened, measured.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fracture/fem/material.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/world/fracture_system.hpp"

namespace drop {

/// What an observer of a drop (pictures, recordings) sees: once before the first step
/// (step -1, no report) and after every step's FractureSystem::update(). It must only read.
struct DropStep {
  int step = -1;    ///< engine steps done - 1 (-1: before the first)
  double time = 0;  ///< simulated time since the release (s)
  const fracture::World* world = nullptr;
  const fracture::StepReport* report = nullptr;                       ///< this step's (nullptr at step -1)
  fracture::BodyId body;                                              ///< the dropped body (gone once it broke)
  const fracture::TriMesh<double>* surface = nullptr;                 ///< its surface in its rest frame (m)
  Eigen::Isometry3d world_from_rest = Eigen::Isometry3d::Identity();  ///< its rest frame at the release
};

struct DropConfig {
  std::string engine = "bullet";
  std::string mesh_name = "spot (embedded)";  ///< for the report
  fracture::TriMesh<double> surface;          ///< closed surface, any units; scaled to `size`
  double size = 0.5;                          ///< largest extent of the body (m)
  std::string material_name = "glass";
  fracture::Material material;
  double toughness = 0;  ///< Gc (J/m^2); 0: the material's
  double height = 4;     ///< drop height of the body's lowest point (m)
  double dt = 1.0 / 60;  ///< engine step (s)
  std::uint64_t seed = 1;
  double seconds = 2;                                                         ///< simulated time after the release (s)
  int tets = 10000;                                                           ///< target tets of the body
  int max_pieces = 256;                                                       ///< points (pieces) per event
  fracture::PieceSpeeds speeds = fracture::PieceSpeeds::LocalEnergy;          ///< how the pieces share E_S - E_F
  fracture::CrackEnergy crack_energy = fracture::CrackEnergy::AboveStrength;  ///< which strain energy pays for cracks
  fracture::ContactShare contact_share = fracture::ContactShare::Stiffness;   ///< how simultaneous contacts share the impact's force
  int threads = -1;                        ///< FractureSystemSettings::worker_threads (-1: one per hardware thread; 0: synchronous)
  fracture::Executor* executor = nullptr;  ///< FractureSystemSettings::executor (an engine's job system; overrides threads)
  /// Step at the engine's rate (sleep until each step's wall-clock time, as a game's frame loop
  /// does) instead of as fast as possible: the workers then have the time a game gives them.
  bool pace = false;
  /// The mesh's frame in the world (z up). Default: OBJ's y up turned to z up.
  Eigen::Quaterniond orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitX()));
  std::function<void(fracture::FractureSystemSettings&)> tune;  ///< adjusts the system's settings (budgets, ...)
  std::function<void(const DropStep&)> on_step;                 ///< observer (see DropStep); does not change the drop
};

struct DropResult {
  int tets = 0;
  bool fractured = false;
  int events = 0;
  int pieces = 0;              ///< pieces the dropped body became, dust included (1: unbroken)
  int bodies = 0;              ///< of them, bodies in the world at the end
  double strain_energy = 0;    ///< of the first event, after the cap (J)
  double fracture_energy = 0;  ///< of the first event (J)
  double max_principal_stress =
      0;                   ///< of the first event (or the first impact that held, before any event): what the strength was checked against (Pa)
  double fracture_ms = 0;  ///< all fracture events (ms)
  double ms_load = 0, ms_solve = 0, ms_points = 0, ms_split = 0, ms_pieces = 0, ms_velocity = 0, ms_world = 0, ms_shapes = 0;  ///< summed per phase
  double impact_speed_change = 0;  ///< |J| / m of the first event (m/s)
  double mass_rel_error = 0;       ///< pieces' mass against the body's, first event
  double momentum_rel_error = 0;   ///< pieces' momentum right after insertion against the parent's, first event
  /// Largest (pieces' kinetic energy just after a swap - the parent's just before - (E_S - E_F)) /
  /// (the parent's + E_S - E_F) over the events: <= 0 up to rounding (SPEC §7; dust leaves the world).
  double max_swap_energy_excess = -1;
  double max_piece_speed = 0;                       ///< fastest piece at its insertion, any event, world frame (m/s)
  std::vector<std::array<double, 3>> piece_speeds;  ///< every piece: event (from 1), mass (kg), speed at insertion (m/s)
  double dissipated_energy = 0;                     ///< sum over events of E_S - E_F the pieces did not receive (J; PieceSpeeds::LocalEnergy)
  double max_energy_ratio = 0;                      ///< see docs/tools.md: kinetic energy against what fracture gave plus potential energy lost
  int collision_parts = 0;                          ///< convex hulls of all pieces created
  double prepare_ms = 0;                            ///< meshing and factorization of the body (ms)
  double step_ms = 0;                               ///< mean engine step (ms)
  double max_update_ms = 0;                         ///< longest FractureSystem::update() (ms)
  double p99_step_ms = 0;                           ///< 99th percentile of engine step + update() (ms)
  double max_step_ms = 0;                           ///< longest engine step + update() (ms)
  int insert_latency_steps = 0;                     ///< most update()s from an impact's decision to its pieces' insertion
  int bodies_created = 0;                           ///< pieces' bodies created by all events
  double world_us_per_piece = 0;                    ///< simulation-thread time of the swaps per body created (us)
  std::string hash = "0";                           ///< of every event's pieces, in order
  std::vector<int> event_depths;                    ///< depth of each event (0: the dropped body, 1: one of its pieces, ...)
  std::vector<fracture::FractureTimings> event_ms;  ///< each event's phases (ms)
  std::vector<int> event_pieces;                    ///< each event's pieces
  std::vector<fracture::BudgetReached> budgets;     ///< every budget the system reported reached
  int unbroken = 0;                                 ///< impacts above the threshold that broke nothing
  std::string first_unbroken_reason;                ///< why the first of them did not break
  double body_mass = 0;                             ///< (kg)
  std::string error;                                ///< non-empty: the drop could not run
};

DropResult run_drop(const DropConfig& config);

}  // namespace drop
