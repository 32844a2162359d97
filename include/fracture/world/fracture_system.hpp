#pragma once
// FractureSystem: breakable bodies in an engine's world (SPEC §0, §8). It runs between engine
// steps: after each step it reads the contact impulses the World reports, decides which are
// impacts, hands each impact's pipeline (break_body: load -> solve -> energy cap -> fracture ->
// pieces -> collision shapes) to its workers, and a fixed number of steps later swaps the body
// for its pieces. It only sequences the core's stages; it talks to the engine only through World.
//
// Threading: construct, add bodies and call update() on the thread that steps the engine; only
// that thread touches the World. The pipelines and body preparations run on an Executor (the
// engine's job system, or a ThreadPool of the system's own; none: inside update()). update()
// blocks only when a result is due at its step and not ready. The scene does not depend on the
// threads: an impact decided at update() k always enters the world at update() k +
// insert_delay_steps, from a result that is a pure function of the impact (unless
// max_insert_ms_per_step is set, which trades that for a bounded step time).
//
// Latency: during the delay the parent keeps moving as the rigid body it is. Its pieces start
// from its pose and rigid motion at the insertion step plus each piece's tau velocity change
// (SPEC §7), so momentum is exact and the energy added is E_S - E_F, as without a delay.

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fracture/break_body.hpp"
#include "fracture/detail/compiled_lib.hpp"
#include "fracture/detail/timing.hpp"
#include "fracture/energy/kinetic_energy_share.hpp"
#include "fracture/executor.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/pieces/piece_shape.hpp"
#include "fracture/result.hpp"
#include "fracture/world/debris.hpp"
#include "fracture/world/detail/rest_frame.hpp"
#include "fracture/world/detail/shared_preparation.hpp"
#include "fracture/world/fracture_report.hpp"
#include "fracture/world/world.hpp"

namespace fracture {

/// Turns a closed surface into a tet mesh of about `target_tets` tets (for bodies registered by
/// their surface). fracture/mesh/tetrahedralize.hpp's tetrahedralize() is the usual one (needs
/// the fracture::openvdb component): fracture::tetrahedralize_to. Runs on a worker
/// when prepare_on_worker is set, so it must be re-entrant.
using Mesher = std::function<Result<TetMesh<double>>(const TriMesh<double>& surface, int target_tets)>;

/// A breakable body to add. Give `mesh` (a tet mesh) or `surface` (a closed surface, meshed by
/// FractureSystemSettings::mesher). Coordinates of either are the body's rest frame (m).
struct BreakableDesc {
  TetMesh<double> mesh;
  TriMesh<double> surface;
  Material material;                                   ///< SI (see material_by_name for presets)
  FractureSettings fracture;                           ///< per event; its seed is mixed with the event number
  int target_tets = 0;                                 ///< surface input: tets to mesh with; 0: chosen from the scene's tet budget by size
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where the rest frame's origin is in the world (m)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< rest frame -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< of the centre of mass (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< (rad/s)
  double friction = 0.5;                                            ///< (dimensionless)
  double restitution = 0.0;                                         ///< (dimensionless)
  std::string name = "body";                                        ///< for error messages (e.g. the file the surface came from)
};

/// How the system decides and what it may spend. Every budget, when reached, is reported in
/// StepReport::budgets.
struct FractureSystemSettings {
  // --- impact decision ---
  /// An impact needs a speed change |sum J| / m of at least this (m/s) ...
  double min_speed_change = 0.5;
  /// ... and of at least this many times what resting contact gives in the step, |g| dt (so a body
  /// resting on the ground never breaks, whatever the step size).
  double resting_factor = 8;
  /// Material of bodies the system does not know (the user's ground, props): nullopt = rigid.
  /// FractureSystem::set_material gives one body its own.
  std::optional<Material> default_other_material;
  bool cap_energy = true;  ///< SPEC §3: E_S never exceeds this body's share of the kinetic energy the collision removed
  int max_contacts = 16;   ///< contact points per impact (the strongest; weaker ones join their nearest)
  /// An impact's velocities before it are those measured when the body last flew free (no
  /// contact), plus gravity since, if that was at most this many steps earlier; else they are
  /// estimated as the velocities after the impact's first step minus its impulse.
  int free_flight_steps = 3;
  /// (s) the steps of one impact are gathered until a step without one, or for this long at most:
  /// an engine may spread a collision over several steps (ODE's soft contacts, small steps).
  double max_impact_duration = 0.05;
  ImpactLoadSettings load;
  /// Linear by default: contacts are taken into the body's rest frame, so no rigid rotation
  /// reaches the solve. No equilibrium residual: nothing here reads it (a force pass per impact).
  SolveSettings solve = BreakSettings{}.solve;
  PrepareSettings prepare;    ///< solver backend of the factorization
  PieceShapeSettings shapes;  ///< pieces' collision hulls (the margin is the World's collision_margin())
  // --- threads and latency ---
  /// Threads of the system's own pool when `executor` is null: -1, one per hardware thread; 0, none
  /// (every pipeline runs inside the update() that decides its impact).
  int worker_threads = -1;
  /// How far below normal scheduling priority the own pool's workers run (Linux nice value; 0:
  /// normal). The workers then never take a core from the thread that calls update() and steps
  /// the engine. Measured on the 2-core VM, default drop, Bullet: longest update() 0.5-0.6 ms at
  /// 10 against 1.7-3.2 ms at 0, with the same insertion step and pieces.
  int worker_nice = 10;
  Executor* executor = nullptr;  ///< the engine's job system (not owned, must outlive the system); overrides worker_threads
  /// Pieces enter the world this many update()s after their impact was decided (0: in the same
  /// update). The work should fit in it (at 60 Hz, 3 steps give the workers 50 ms), else update()
  /// waits for it: the default drop's 10k-tet body into 78 pieces is 38 ms of worker time on 2
  /// shared cores (warm_up on; bench/results/frame_budget.txt).
  int insert_delay_steps = 3;
  /// With workers: a registered body larger than any before it has its pipeline run once on the
  /// workers on a made-up hard hit (the result thrown away) as soon as it is prepared, so that the
  /// memory its first real break needs is already in the process. Memory a process touches for the
  /// first time costs a page fault per 4 kB; on a virtual machine that is about 8 us (measured on
  /// this project's 2-core VM, against ~0.2 us on bare metal), and the default drop's first break
  /// took 56-66 ms of worker time cold against 37 ms once warm. Costs one pipeline's work on the
  /// workers per new largest body; the pieces never depend on it (a real hit on the body cancels a
  /// rehearsal not yet started, or waits for the running one: they never share the body's solver).
  bool warm_up = true;
  // --- budgets ---
  int max_events_per_step = 4;    ///< impacts decided per update (the strongest first)
  int max_pieces_per_event = 64;  ///< caps FractureSettings::max_points
  /// Live pieces created by the system: beyond it the oldest (and, among pieces of one age, the
  /// smallest) are removed to make room for new ones.
  int max_debris = 2000;
  int max_depth = 2;                ///< pieces of depth >= max_depth never break again (registered bodies: depth 0)
  double min_breakable_size = 0.1;  ///< (m) bounding-box diagonal: smaller pieces are plain rigid bodies
  long long tet_budget = 300000;    ///< prepared tets over the whole scene
  int max_tets_per_body = 20000;    ///< surface input: the most tets one body gets from the budget
  int min_tets_per_body = 1000;     ///< surface input: below this share the body stays unbreakable
  /// Pieces' bodies created per update() at most (0: no limit): a swap that would go over it waits
  /// for the next update(), its parent whole meanwhile (a swap is never split: siblings created in
  /// different steps would not ignore each other). The first swap of an update() always goes ahead.
  /// Deterministic.
  int max_inserts_per_step = 100;
  /// (ms) no further swap starts in an update() once insertion has taken this long (0: no limit).
  /// Bounds the simulation thread's cost per step, but which step a piece enters then depends on
  /// the machine.
  double max_insert_ms_per_step = 0;
  DebrisSettings debris;  ///< what enters the engine, and when debris leaves it
  // --- preparation ---
  /// Mesh and factorize registered bodies on the workers (add_body returns at once; the body is
  /// an unbreakable rigid body until its preparation is done; wait_until_prepared() waits).
  bool prepare_on_worker = false;
  /// Breakable pieces of at least this many tets are prepared on the workers right after their
  /// swap, so that when one is hit again its impact need not wait for a factorization (a 2 m drop's
  /// remainder: about 100 ms); smaller pieces, and every piece without workers, are prepared when
  /// first hit, inside that impact's pipeline. The pieces are the same either way. A piece prepared
  /// ahead holds its factorization from its swap on (the tet budget counts it when it is hit).
  /// 0: never ahead.
  int prepare_pieces_ahead_min_tets = 1000;
  Mesher mesher;  ///< for bodies given by their surface
};

class FractureSystem {
 public:
  FractureSystem(World& world, FractureSystemSettings settings = {});
  FractureSystem(const FractureSystem&) = delete;
  FractureSystem& operator=(const FractureSystem&) = delete;
  ~FractureSystem() { pool_.reset(); }  // joins the own pool before the jobs' owners go

  /// Adds a breakable body: creates its rigid body in the World now and prepares it (now, or on
  /// the workers). Errors: bad material or fracture settings, a surface without a mesher, the
  /// mesher's and prepare_body's errors (synchronous preparation), a body the World refused.
  Result<BodyId> add_body(const BreakableDesc& desc);  // errors name the body (BreakableDesc::name)

  /// Runs after each engine step: see the header comment. Never throws.
  const StepReport& update() noexcept;

  /// Blocks until every queued preparation has finished (they become breakable at the next update()).
  void wait_until_prepared();
  /// The material of a body the system did not create (for the contact load of impacts against it).
  void set_material(BodyId id, const Material& m) { materials_[id] = m; }

  bool is_breakable(BodyId id) const { return bodies_.count(id) != 0; }
  bool is_prepared(BodyId id) const {
    auto it = bodies_.find(id);
    return it != bodies_.end() && it->second.prepared != nullptr;
  }
  int breakable_count() const { return static_cast<int>(bodies_.size()); }
  int debris_count() const { return debris_.size(); }
  long long prepared_tets() const { return prepared_tets_; }
  /// The prepared body behind a breakable body (nullptr until prepared).
  const PreparedBody<double>* prepared_body(BodyId id) const {
    auto it = bodies_.find(id);
    return it == bodies_.end() ? nullptr : it->second.prepared.get();
  }
  const FractureSystemSettings& settings() const { return settings_; }
  const StepReport& last_report() const { return report_; }
  /// The executor the system runs its work on (nullptr: none, everything inside update()).
  Executor* executor() const { return executor_; }

 private:
  // A result computed on a worker; the simulation thread waits for it at most once.
  template <class T>
  struct Job {
    std::optional<T> result;  // set once, by finish()
    std::mutex mutex;
    std::condition_variable ready;
    bool done = false;
    void finish(T&& r) {
      std::lock_guard<std::mutex> lock(mutex);
      result = std::move(r);
      done = true;
      ready.notify_all();
    }
    bool is_done() {
      std::lock_guard<std::mutex> lock(mutex);
      return done;
    }
    void wait() {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait(lock, [this] { return done; });
    }
  };
  using PrepareJob = Job<Result<PreparedBody<double>>>;
  // One impact's pipeline: a lazily prepared piece is prepared first.
  struct BreakOutput {
    std::shared_ptr<PreparedBody<double>> prepared;  // the piece's preparation, when it was lazy
    Status preparation;                              // its failure: the piece stays unbreakable
    double prepare_ms = 0;
    Result<std::shared_ptr<BrokenBody>> broken = Error{ErrorCode::InternalError, "not run"};
  };
  using BreakJob = Job<BreakOutput>;
  // A body's warm-up runs (warm_up): one at a time (they share the body's solver), and none once
  // the body's first real pipeline has begun, which waits for the one running.
  struct Rehearsal {
    std::mutex running;
    std::atomic<bool> cancelled{false};
    // Before a real pipeline: no rehearsal starts from now on; waits for the one running.
    void settle() {
      cancelled = true;
      std::lock_guard<std::mutex> wait(running);
    }
  };
  // break_body's temporaries, lent to one job at a time.
  struct ScratchPool {
    std::mutex mutex;
    std::vector<std::unique_ptr<BreakScratch>> free;
    std::unique_ptr<BreakScratch> take();
    void give(std::unique_ptr<BreakScratch> s);
  };
  struct Breakable {
    std::shared_ptr<PreparedBody<double>> prepared;    // null until prepared
    std::shared_ptr<PrepareJob> job;                   // a preparation on the workers
    std::shared_ptr<const TetMesh<double>> lazy_mesh;  // a piece's mesh, prepared when first hit hard
    std::shared_ptr<detail::SharedPreparation> ahead;  // its preparation, started on the workers after the swap
    std::string name;                                  // BreakableDesc::name, and ", piece k" per generation: for its messages
    Material material;
    FractureSettings fracture;
    detail::RestFrame frame;
    int depth = 0;
    double friction = 0.5, restitution = 0;  // passed on to the pieces
    std::uint64_t group = 0;                 // sibling group of a piece (0: a registered body)
    long long tets = 0;                      // counted in prepared_tets_ once prepared
    bool breaking = false;                   // an impact on it is in flight: further impacts are ignored
    std::shared_ptr<Rehearsal> rehearsal;    // its warm-up run, if one was posted
    // Its velocities (world) at the end of the last update() without a contact: before an impact.
    Eigen::Vector3d last_velocity = Eigen::Vector3d::Zero(), last_angular_velocity = Eigen::Vector3d::Zero();
    long long last_free = std::numeric_limits<long long>::min() / 2;  // update() count of those velocities
  };
  // An impact: the contacts of the consecutive steps in which a body was hit harder than resting
  // contact (an engine may spread one collision over several steps).
  struct Candidate {
    BodyId body, other;
    double other_inverse_mass = 0;
    double other_impulse = -1;                                     // |impulse| of the strongest contact with `other`
    std::vector<Contact> contacts;                                 // of the strongest step, rest frame of the body: impulse received, normal into it
    std::vector<Contact> touched;                                  // of every step, rest frame (ContactShare::Stiffness: where the body touched)
    Eigen::Matrix3d first_rotation = Eigen::Matrix3d::Identity();  // rest to world at the first step
    double peak = 0;                                               // |impulse| of that step (N s)
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();             // total, world (N s)
    Eigen::Vector3d point_sum = Eigen::Vector3d::Zero();           // world points weighted by |impulse|
    double weight = 0;
    Eigen::Vector3d v0 = Eigen::Vector3d::Zero(), w0 = Eigen::Vector3d::Zero();  // before the first step, world
    Eigen::Vector3d other_v0 = Eigen::Vector3d::Zero();
    double duration = 0;  // (s) of the steps so far
    bool hit_this_step = false;
    double speed_change = 0;
  };
  // An impact decided, its pieces not in the world yet.
  struct InFlight {
    BodyId body;
    long long insert_step = 0;  // update() count at which its pieces are due
    long long decided_step = 0;
    std::shared_ptr<BreakJob> job;
    FractureEvent event;                 // what is known at the decision
    RigidMotion<double> motion;          // the rest-frame motion the pipeline started the pieces from
    std::shared_ptr<BrokenBody> broken;  // set when the result broke the body (settled)
    int bodies = 0;                      // bodies its pieces need (dust excluded)
    bool finished = false;               // nothing left to do (reported, or dropped)
  };

  BodyId create_rigid(const PieceShape& shape, double mass, const Eigen::Matrix3d& rest_to_world, const Eigen::Vector3d& world_center,
                      const Eigen::Vector3d& v, const Eigen::Vector3d& w, double friction, double restitution, std::uint64_t group,
                      const std::string& name);
  int target_tets_for(double volume) const;
  template <class Work>
  std::shared_ptr<PrepareJob> post_preparation(Work&& work);
  Status attach(BodyId id, Breakable& b, std::shared_ptr<PreparedBody<double>> prepared);
  Status attach(BodyId id, Breakable& b, Result<PreparedBody<double>>&& prepared);
  void attach_finished_preparations();
  void forget_removed_bodies();
  void collect_candidates(std::vector<Candidate>& out, std::set<BodyId>& touching);
  bool decide(Candidate& c);
  BreakSettings break_settings(const Breakable& b) const;
  void warm_up(Breakable& b);
  static BreakOutput run_pipeline(const std::shared_ptr<PreparedBody<double>>& prepared, const std::shared_ptr<const TetMesh<double>>& lazy,
                                  const std::shared_ptr<detail::SharedPreparation>& ahead, const Material& material, const PrepareSettings& prepare,
                                  const BreakInput& input, const BreakSettings& settings, ScratchPool& scratch, Executor* executor);
  Result<BodyId> add_unnamed_body(const BreakableDesc& desc);
  ImpactInput impact_input(Candidate& c, const Breakable& b, const BodyState& state, double& removed, FractureEvent& event) const;
  void settle(InFlight& f);
  void swap(InFlight& f);
  void make_room(int count);
  void apply_debris_policy();
  void remember_velocities(const std::set<BodyId>& touching);
  void remove_debris(BodyId id);
  std::optional<Material> material_of(BodyId id) const;
  // A piece of this size (bounding-box diagonal, m) is dust the policy keeps out of the engine.
  bool removed_as_dust(double size) const { return size < settings_.debris.dust_size && settings_.debris.dust == DustPolicy::Remove; }

  World& world_;
  FractureSystemSettings settings_;
  std::map<BodyId, Breakable> bodies_;
  std::map<BodyId, Material> materials_;
  detail::DebrisTable debris_;
  std::map<BodyId, Candidate> pending_;  // impacts still going on
  std::deque<InFlight> in_flight_;       // in decision order
  long long prepared_tets_ = 0;
  long long warmed_tets_ = 0;     // tets of the largest body rehearsed (warm_up)
  double registered_volume_ = 0;  // (m^3) of all registered bodies, for the budget share
  long long steps_ = 0;           // update() calls
  std::uint64_t decisions_ = 0, groups_ = 0;
  std::vector<BudgetReached> pending_budgets_;  // found outside update(), reported by the next one
  std::vector<ReportedWarning> pending_warnings_;
  std::shared_ptr<ScratchPool> scratch_ = std::make_shared<ScratchPool>();
  StepReport report_;
  Executor* executor_ = nullptr;      // settings_.executor or pool_.get()
  std::unique_ptr<ThreadPool> pool_;  // last: joined first
};

// ------------------------------------------------------------------------------------------
// Definitions: here, or compiled once in fracture::compiled (detail/compiled_lib.hpp).
#if FRACTURE_SYSTEM_DEFINITIONS

namespace detail {
// A per-event seed: the body's seed and the event number, spread by the generator.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t event) { return Rng(seed ^ (0x9e3779b97f4a7c15ULL * (event + 1))).next(); }

// Bounding-box diagonal of a mesh's nodes (m).
inline double node_extent(const TetMesh<double>& mesh) {
  return mesh.num_nodes() ? (mesh.nodes.colwise().maxCoeff() - mesh.nodes.colwise().minCoeff()).norm() : 0.0;
}

// The body frame of a rigid body from its mass properties, and its collision shape from a point
// set (a registered body's surface, before its tets exist).
inline PieceShape hull_shape(const std::vector<Eigen::Vector3d>& rest_points, const MassProperties<double>& mass,
                             const CollisionHullSettings& settings) {
  const RestFrame frame = RestFrame::from(mass);
  PieceShape shape;
  shape.center = frame.center;
  shape.axes = frame.axes;
  shape.moments = frame.moments;
  std::vector<Eigen::Vector3d> points;
  points.reserve(rest_points.size());
  for (const Eigen::Vector3d& p : rest_points) points.push_back(shape.to_body(p));
  Result<ConvexHull> hull = collision_hull(points, settings);
  if (hull)
    shape.hulls.push_back(std::move(hull.value()));
  else
    shape.clouds.push_back(std::move(points));
  shape.parts = 1;
  return shape;
}

// An 8-vertex box: the body-frame bounding box of a shape's hulls (the cheap shape of dust).
inline ConvexHull bounding_box_hull(const PieceShape& shape) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  double margin = 0;
  for (const ConvexHull& h : shape.hulls) {
    margin = h.margin;
    for (const Eigen::Vector3d& v : h.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  for (const auto& c : shape.clouds)
    for (const Eigen::Vector3d& v : c) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  ConvexHull box;
  box.margin = margin;
  for (int k = 0; k < 8; ++k) box.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  // Faces -x, +x, -y, +y, -z, +z, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  box.face_offsets.push_back(0);
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 4; ++k) box.face_vertices.push_back(faces[f][k]);
    box.face_offsets.push_back(static_cast<int>(box.face_vertices.size()));
    const int axis = f / 2;
    Eigen::Vector4d plane = Eigen::Vector4d::Zero();
    plane(axis) = f % 2 ? 1 : -1;
    plane(3) = f % 2 ? hi(axis) : -lo(axis);
    box.planes.push_back(plane);
  }
  box.inner_radius = std::min((-lo).minCoeff(), hi.minCoeff()) + margin;
  return box;
}

}  // namespace detail

FRACTURE_INLINE FractureSystem::FractureSystem(World& world, FractureSystemSettings settings) : world_(world), settings_(std::move(settings)) {
  settings_.shapes.hull.margin = world_.collision_margin();  // the engine's, whatever was set
  if (settings_.executor) {
    executor_ = settings_.executor;
  } else if (settings_.worker_threads != 0) {
    pool_ = std::make_unique<ThreadPool>(std::max(0, settings_.worker_threads), settings_.worker_nice);
    executor_ = pool_.get();
  }
}

FRACTURE_INLINE std::unique_ptr<BreakScratch> FractureSystem::ScratchPool::take() {
  std::lock_guard<std::mutex> lock(mutex);
  if (free.empty()) return std::make_unique<BreakScratch>();
  std::unique_ptr<BreakScratch> s = std::move(free.back());
  free.pop_back();
  return s;
}

FRACTURE_INLINE void FractureSystem::ScratchPool::give(std::unique_ptr<BreakScratch> s) {
  std::lock_guard<std::mutex> lock(mutex);
  free.push_back(std::move(s));
}

FRACTURE_INLINE int FractureSystem::target_tets_for(double volume) const {
  const double share = registered_volume_ > 0 ? volume / registered_volume_ : 1.0;
  const double by_budget = static_cast<double>(settings_.tet_budget) * share;
  return static_cast<int>(std::min<double>(settings_.max_tets_per_body, by_budget));
}

FRACTURE_INLINE BodyId FractureSystem::create_rigid(const PieceShape& shape, double mass, const Eigen::Matrix3d& rest_to_world,
                                                    const Eigen::Vector3d& world_center, const Eigen::Vector3d& v, const Eigen::Vector3d& w,
                                                    double friction, double restitution, std::uint64_t group, const std::string& name) {
  RigidBodyDesc d;
  d.hulls = shape.hulls;
  d.parts = shape.clouds;
  d.mass = mass;
  d.principal_inertia = shape.moments;
  d.position = world_center;
  d.orientation = Eigen::Quaterniond(rest_to_world * shape.axes).normalized();
  d.linear_velocity = v;
  d.angular_velocity = w;
  d.friction = friction;
  d.restitution = restitution;
  d.sibling_group = group;
  d.name = name;
  return world_.create_body(d);
}

FRACTURE_INLINE Result<BodyId> FractureSystem::add_body(const BreakableDesc& desc) {
  Result<BodyId> body = add_unnamed_body(desc);
  if (body) return body;
  std::string message = body.error().message;
  if (message.rfind("add_body: ", 0) == 0) message.erase(0, 10);
  return Error{body.error().code, "add_body('" + desc.name + "'): " + message};
}

FRACTURE_INLINE Result<BodyId> FractureSystem::add_unnamed_body(const BreakableDesc& desc) {
  if (Status s = validate_material(desc.material); !s) return s.error();
  if (!(desc.fracture.toughness >= 0) || !std::isfinite(desc.fracture.toughness))
    return Error{ErrorCode::InvalidArgument, "add_body: fracture.toughness Gc = " + std::to_string(desc.fracture.toughness) +
                                                 " must be finite and > 0 (J/m^2), or 0 for the material's"};
  const double Gc = desc.fracture.toughness > 0 ? desc.fracture.toughness : desc.material.toughness;
  if (!(Gc > 0) || !std::isfinite(Gc)) return Error{ErrorCode::InvalidArgument, "add_body: toughness Gc must be positive and finite"};
  if (!(desc.fracture.eta > 0 && desc.fracture.eta < 1)) return Error{ErrorCode::InvalidArgument, "add_body: eta must lie in (0, 1)"};
  if (!desc.position.allFinite() || !desc.orientation.coeffs().allFinite() || !desc.linear_velocity.allFinite() || !desc.angular_velocity.allFinite())
    return Error{ErrorCode::NonFiniteValue, "add_body: the pose or velocity contains NaN or Inf"};
  if (std::abs(desc.orientation.norm() - 1) > 1e-6) return Error{ErrorCode::InvalidArgument, "add_body: orientation must be a unit quaternion"};
  const bool from_surface = desc.mesh.num_tets() == 0;
  if (from_surface && desc.surface.num_faces() == 0) return Error{ErrorCode::InvalidArgument, "add_body: give a tet mesh or a closed surface"};
  if (from_surface && !settings_.mesher)
    return Error{ErrorCode::InvalidArgument, "add_body: a surface needs FractureSystemSettings::mesher (see fracture/mesh/tetrahedralize.hpp)"};

  Breakable b;
  b.name = desc.name;
  b.material = desc.material;
  b.fracture = desc.fracture;
  b.friction = desc.friction;
  b.restitution = desc.restitution;
  const Eigen::Matrix3d rest_to_world = desc.orientation.toRotationMatrix();
  auto create = [&](const PieceShape& shape, const MassProperties<double>& mass) {
    b.frame.center = shape.center;
    b.frame.axes = shape.axes;
    b.frame.moments = shape.moments;
    return create_rigid(shape, mass.mass, rest_to_world, desc.position + rest_to_world * mass.center, desc.linear_velocity, desc.angular_velocity,
                        desc.friction, desc.restitution, 0, desc.name);
  };
  const PrepareSettings prepare = settings_.prepare;
  const Material material = desc.material;
  const bool on_worker = settings_.prepare_on_worker && executor_;
  // The registered body is the artist's object as it rolls and lands: twice a piece's vertices.
  PieceShapeSettings shapes = settings_.shapes;
  shapes.hull.max_vertices *= 2;

  TetMesh<double> mesh;
  if (from_surface) {
    Result<TriMesh<double>> closed = prepare_closed_surface(desc.surface, desc.name);
    if (!closed) return closed.error();
    const MassProperties<double> mass = surface_mass_properties(closed.value(), desc.material.density);
    if (!(mass.volume > 0) || !mass.inertia.allFinite()) return Error{ErrorCode::FlatSurface, "add_body: the surface encloses no volume"};
    registered_volume_ += mass.volume;
    const int target = desc.target_tets > 0 ? desc.target_tets : target_tets_for(mass.volume);
    if (target < settings_.min_tets_per_body || on_worker) {
      // The rigid body exists before its tets: the hull of the surface, the surface's exact mass.
      std::vector<Eigen::Vector3d> hull(static_cast<size_t>(closed->num_vertices()));
      for (int i = 0; i < closed->num_vertices(); ++i) hull[static_cast<size_t>(i)] = closed->vertices.row(i).transpose();
      const BodyId body = create(detail::hull_shape(hull, mass, shapes.hull), mass);
      if (!body.valid())
        return Error{ErrorCode::InvalidArgument, "add_body: the World refused the rigid body of '" + desc.name + "': " + world_.last_error()};
      if (target < settings_.min_tets_per_body) {
        pending_budgets_.push_back({Budget::Tets, "tet budget: a body left unbreakable (its share would be " + std::to_string(target) +
                                                      " tets, under " + std::to_string(settings_.min_tets_per_body) + ")"});
        return body;
      }
      const Mesher mesher = settings_.mesher;
      b.job = post_preparation([surface = std::move(closed.value()), mesher, prepare, material, mass, target]() -> Result<PreparedBody<double>> {
        Result<TetMesh<double>> meshed = mesher(surface, target);
        if (!meshed) return meshed.error();
        // Agree with the rigid body: the same centre of mass and mass (the mesher's volume error
        // is a percent or two), so the pieces conserve the body's momentum exactly.
        TetMesh<double> m = std::move(meshed.value());
        const MassProperties<double> tets = mass_properties(m, material.density);
        m.nodes.rowwise() += (mass.center - tets.center).transpose();
        Material scaled = material;
        scaled.density *= mass.mass / tets.mass;
        return prepare_body(m, scaled, prepare);
      });
      bodies_[body] = std::move(b);
      return body;
    }
    Result<TetMesh<double>> meshed = settings_.mesher(closed.value(), target);
    if (!meshed) return meshed.error();
    mesh = std::move(meshed.value());
  } else {
    mesh = desc.mesh;
    if (mesh.update_topology() != 0) return Error{ErrorCode::NonManifold, "add_body: faces shared by more than two tets"};
    registered_volume_ += mass_properties(mesh, 1.0).volume;
  }

  const MassProperties<double> mass = mass_properties(mesh, desc.material.density);
  if (!(mass.volume > 0) || !mass.inertia.allFinite()) return Error{ErrorCode::DegenerateElement, "add_body: the mesh has no volume"};
  const BodyId body = create(piece_shape(mesh, mass, principal_frame<double>(mass.inertia), shapes), mass);
  if (!body.valid())
    return Error{ErrorCode::InvalidArgument, "add_body: the World refused the rigid body of '" + desc.name + "': " + world_.last_error()};
  if (on_worker) {
    b.job = post_preparation([mesh, prepare, material]() { return prepare_body(mesh, material, prepare); });
  } else if (Status s = attach(body, b, prepare_body(mesh, desc.material, settings_.prepare)); !s) {
    if (s.error().code != ErrorCode::BudgetExceeded) {
      world_.destroy_body(body);
      return Error{s.error().code, "add_body: " + s.error().message};
    }
    pending_budgets_.push_back({Budget::Tets, "'" + desc.name + "': " + s.error().message});
    return body;  // a plain rigid body
  }
  warm_up(b);
  bodies_[body] = std::move(b);
  return body;
}

template <class Work>
std::shared_ptr<FractureSystem::PrepareJob> FractureSystem::post_preparation(Work&& work) {
  auto job = std::make_shared<PrepareJob>();
  executor_->submit([job, work = std::forward<Work>(work)]() mutable {
    try {
      job->finish(work());
    } catch (const std::exception& e) {
      job->finish(Error{ErrorCode::InternalError, std::string("preparation: ") + e.what()});
    }
  });
  return job;
}

FRACTURE_INLINE void FractureSystem::wait_until_prepared() {
  for (auto& entry : bodies_)
    if (entry.second.job) entry.second.job->wait();
}

// Makes `b` breakable with its prepared body, within the scene's tet budget.
FRACTURE_INLINE Status FractureSystem::attach(BodyId id, Breakable& b, std::shared_ptr<PreparedBody<double>> prepared) {
  const long long tets = prepared->num_tets();
  if (prepared_tets_ + tets > settings_.tet_budget)
    return Error{ErrorCode::BudgetExceeded, "tet budget: " + std::to_string(prepared_tets_) + " + " + std::to_string(tets) + " > " +
                                                std::to_string(settings_.tet_budget) + " prepared tets; the body stays unbreakable"};
  prepared_tets_ += tets;
  b.tets = tets;
  b.prepared = std::move(prepared);
  if (b.group == 0)  // a piece inherits its body's material: its body already warned
    for (const Warning& w : b.prepared->warnings) pending_warnings_.push_back({w.code, id, "'" + b.name + "': " + w.message});
  return {};
}

FRACTURE_INLINE Status FractureSystem::attach(BodyId id, Breakable& b, Result<PreparedBody<double>>&& prepared) {
  if (!prepared) return Error{prepared.error().code, "preparation failed, the body stays unbreakable: " + prepared.error().message};
  return attach(id, b, std::make_shared<PreparedBody<double>>(std::move(prepared.value())));
}

// Where a failed preparation is reported: a budget, or an error.
inline void report_preparation(const Status& s, BodyId id, const std::string& name, StepReport& report) {
  if (s) return;
  const std::string message = "'" + name + "': " + s.error().message;
  if (s.error().code == ErrorCode::BudgetExceeded)
    report.budgets.push_back({Budget::Tets, message});
  else
    report.errors.push_back({s.error().code, id, message});
}

FRACTURE_INLINE void FractureSystem::attach_finished_preparations() {
  for (auto& [id, b] : bodies_)
    if (b.job && b.job->is_done()) {
      report_preparation(attach(id, b, std::move(*b.job->result)), id, b.name, report_);
      b.job.reset();
      if (b.prepared) report_.prepared.push_back(id);
      if (b.group == 0) warm_up(b);
    }
}

// Bodies the user removed (breakable ones; debris is DebrisTable's).
FRACTURE_INLINE void FractureSystem::forget_removed_bodies() {
  for (auto it = bodies_.begin(); it != bodies_.end();)
    if (!world_.body_state(it->first)) {
      prepared_tets_ -= it->second.prepared ? it->second.tets : 0;
      it = bodies_.erase(it);
    } else {
      ++it;
    }
}

FRACTURE_INLINE std::optional<Material> FractureSystem::material_of(BodyId id) const {
  if (auto it = bodies_.find(id); it != bodies_.end()) return it->second.material;
  if (auto it = materials_.find(id); it != materials_.end()) return it->second;
  return settings_.default_other_material;
}

FRACTURE_INLINE void FractureSystem::collect_candidates(std::vector<Candidate>& out, std::set<BodyId>& touching) {
  using Vec3 = Eigen::Vector3d;
  const ContactEvents events = world_.contact_events();
  report_.contact_events = static_cast<int>(events.size);
  // This step's contacts per breakable body (world frame).
  struct Hit {
    std::vector<Contact> contacts;
    std::vector<int> steps;  // the (sub)step of each contact
    Vec3 impulse = Vec3::Zero();
    BodyId other;
    double other_inverse_mass = 0, other_impulse = -1;
  };
  std::map<BodyId, Hit> hits;
  int last_step = 0;
  auto add = [&](BodyId body, BodyId other, double other_inverse_mass, const Vec3& point, const Vec3& normal, const Vec3& impulse, int step) {
    Hit& h = hits[body];
    Contact k;
    k.point = point;
    k.normal = normal;
    k.impulse = impulse;
    h.contacts.push_back(k);
    h.steps.push_back(step);
    h.impulse += impulse;
    if (impulse.norm() > h.other_impulse) {
      h.other_impulse = impulse.norm();
      h.other = other;
      h.other_inverse_mass = other_inverse_mass;
    }
  };
  int bad_events = 0;
  std::string first_bad;
  for (const ContactEvent& e : events) {
    // An engine's NaN/Inf (or a negative inverse mass) never reaches the load: the event is
    // dropped and, when it touches a breakable body, reported.
    auto inverse_mass_ok = [](double w) { return w >= 0 && std::isfinite(w); };
    const char* bad = !e.impulse.allFinite()                                                     ? "impulse"
                      : !e.point.allFinite()                                                     ? "point"
                      : !e.normal.allFinite()                                                    ? "normal"
                      : !inverse_mass_ok(e.inverse_mass_a) || !inverse_mass_ok(e.inverse_mass_b) ? "inverse mass"
                                                                                                 : nullptr;
    if (bad) {
      if ((bodies_.count(e.a) || bodies_.count(e.b)) && bad_events++ == 0)
        first_bad = std::string(bad) + " of a contact between bodies " + std::to_string(e.a.index) + " and " + std::to_string(e.b.index);
      continue;
    }
    last_step = std::max(last_step, e.step);
    if (bodies_.count(e.a)) add(e.a, e.b, e.inverse_mass_b, e.point, e.normal, e.impulse, e.step);
    if (bodies_.count(e.b)) add(e.b, e.a, e.inverse_mass_a, e.point, -e.normal, -e.impulse, e.step);
  }
  if (bad_events > 0)
    report_.errors.push_back({ErrorCode::NonFiniteValue, BodyId{},
                              "contact events: " + std::to_string(bad_events) +
                                  " with a NaN/Inf value (or a negative inverse mass) from the engine ignored; first: the " + first_bad});
  const double step = world_.step_size() * (last_step + 1);
  const double resting = settings_.resting_factor * world_.gravity().norm() * step;

  for (auto& [id, h] : hits) {
    touching.insert(id);
    auto b = bodies_.find(id);
    const std::optional<BodyState> s = world_.body_state(id);
    if (b == bodies_.end() || b->second.breaking || !s || !(s->mass > 0) || !std::isfinite(s->mass)) continue;
    if (h.impulse.norm() / s->mass < resting) continue;  // resting contact, not an impact
    auto [it, fresh] = pending_.try_emplace(id);
    Candidate& c = it->second;
    const Eigen::Matrix3d Rb = s->orientation.toRotationMatrix();
    const Eigen::Matrix3d R = b->second.frame.rest_to_world(*s);
    // The pose at which the engine found a contact of (sub)step k: engines detect contacts before
    // they integrate, so the body has since moved on by its velocity for the remaining (sub)steps.
    auto pose_at = [&](int k) {
      const double tau = world_.step_size() * (last_step + 1 - k);
      BodyState p = *s;
      p.position -= s->linear_velocity * tau;
      const double angle = s->angular_velocity.norm() * tau;
      if (angle > 0) p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-angle, s->angular_velocity.normalized())) * s->orientation;
      return p;
    };
    if (fresh) {
      const int first = h.steps.empty() ? 0 : *std::min_element(h.steps.begin(), h.steps.end());
      c.first_rotation = b->second.frame.rest_to_world(pose_at(first));
      c.body = id;
      const Breakable& known = b->second;
      const long long since_free = steps_ - known.last_free;
      if (since_free <= settings_.free_flight_steps) {
        // The velocities before the impact: measured in free flight (no contact at all) at most
        // free_flight_steps updates ago, plus gravity since, until the (sub)step that found the
        // contact. Engines' reported impulses miss part of a collision's (a first step whose
        // impulse read as resting contact, penetration recovery), so velocity minus impulse is
        // only the fallback (a body hit while it rested on something).
        const double elapsed = world_.step_size() * (last_step + 1) * static_cast<double>(since_free - 1) + world_.step_size() * (first + 1);
        c.v0 = known.last_velocity + world_.gravity() * elapsed;
        c.w0 = known.last_angular_velocity;
      } else {
        const Eigen::Matrix3d Iw_inv = Rb * s->principal_inertia.cwiseInverse().asDiagonal() * Rb.transpose();
        Vec3 L = Vec3::Zero();
        for (std::size_t i = 0; i < h.contacts.size(); ++i) L += (h.contacts[i].point - pose_at(h.steps[i]).position).cross(h.contacts[i].impulse);
        c.v0 = s->linear_velocity - h.impulse / s->mass;
        c.w0 = s->angular_velocity - Iw_inv * L;
      }
      if (h.other_inverse_mass > 0) {  // the other body received -impulse
        const std::optional<BodyState> o = h.other.valid() ? world_.body_state(h.other) : std::nullopt;
        c.other_v0 = (o ? o->linear_velocity : Vec3::Zero()) + h.impulse * h.other_inverse_mass;
      }
    }
    // The load keeps the contacts of the strongest step (where the body struck; later steps may
    // find it rolling onto other points), scaled to the whole impact's impulse at the end.
    if (h.impulse.norm() > c.peak) {
      c.peak = h.impulse.norm();
      c.contacts.clear();
      for (const Contact& k : h.contacts) {
        Contact r;
        r.point = b->second.frame.to_rest(k.point, *s);
        r.normal = R.transpose() * k.normal;
        r.impulse = R.transpose() * k.impulse;
        c.contacts.push_back(r);
      }
    }
    for (std::size_t i = 0; i < h.contacts.size(); ++i) {
      const Contact& k = h.contacts[i];
      c.point_sum += k.point * k.impulse.norm();
      c.weight += k.impulse.norm();
      // Where on the body (the pose when the engine found the contact), and the counterpart's
      // direction as the body met it (the first contact's pose: the body turns during the impact).
      Contact r;
      r.point = b->second.frame.to_rest(k.point, pose_at(h.steps[i]));
      r.normal = c.first_rotation.transpose() * k.normal;
      r.impulse = c.first_rotation.transpose() * k.impulse;
      c.touched.push_back(r);
    }
    c.impulse += h.impulse;
    if (h.other_impulse > c.other_impulse) {
      c.other_impulse = h.other_impulse;
      c.other = h.other;
      c.other_inverse_mass = h.other_inverse_mass;
    }
    c.duration += step;
    c.hit_this_step = true;
  }
  // An impact is over at the first step without a hit (or when it has lasted long enough).
  for (auto it = pending_.begin(); it != pending_.end();) {
    Candidate& c = it->second;
    if (c.hit_this_step && c.duration < settings_.max_impact_duration && bodies_.count(it->first)) {
      c.hit_this_step = false;
      ++it;
      continue;
    }
    const std::optional<BodyState> s = world_.body_state(it->first);
    if (s && bodies_.count(it->first) && s->mass > 0 && std::isfinite(s->mass)) {
      c.speed_change = c.impulse.norm() / s->mass;
      if (c.peak > 0)
        for (Contact& k : c.contacts) k.impulse *= c.impulse.norm() / c.peak;
      if (c.speed_change >= settings_.min_speed_change) out.push_back(std::move(c));
    }
    it = pending_.erase(it);
  }
  // The strongest impacts first; ties broken by id, so the order is reproducible.
  std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    return a.speed_change != b.speed_change ? a.speed_change > b.speed_change : a.body < b.body;
  });
}

// The impact in the body's rest frame: the strongest contacts (a weaker one joins its nearest
// kept contact, total impulse kept), the velocities before it, and `removed`, this body's share
// of the kinetic energy the collision removed (world frame).
FRACTURE_INLINE ImpactInput FractureSystem::impact_input(Candidate& c, const Breakable& b, const BodyState& state, double& removed,
                                                         FractureEvent& event) const {
  using Vec3 = Eigen::Vector3d;
  // The engine's split of the impulse (Engine): the strongest step's contacts, scaled to the
  // whole impulse. The body's stiffness (Stiffness): every point it touched during the impact.
  const bool touched = settings_.load.share == ContactShare::Stiffness && settings_.load.boundary == BoundaryCondition::InertiaRelief;
  std::vector<Contact>& k = touched ? c.touched : c.contacts;
  std::stable_sort(k.begin(), k.end(), [](const Contact& x, const Contact& y) { return x.impulse.norm() > y.impulse.norm(); });
  const size_t keep = static_cast<size_t>(std::max(1, settings_.max_contacts));
  for (size_t i = keep; i < k.size(); ++i) {
    size_t nearest = 0;
    for (size_t j = 1; j < keep; ++j)
      if ((k[j].point - k[i].point).squaredNorm() < (k[nearest].point - k[i].point).squaredNorm()) nearest = j;
    k[nearest].impulse += k[i].impulse;
  }
  if (k.size() > keep) k.resize(keep);

  const Eigen::Matrix3d Rb = state.orientation.toRotationMatrix();
  auto ke = [&](const Vec3& v, const Vec3& w) {
    const Vec3 wb = Rb.transpose() * w;
    return 0.5 * state.mass * v.squaredNorm() + 0.5 * wb.dot(state.principal_inertia.cwiseProduct(wb));
  };
  const double own_loss = ke(c.v0, c.w0) - ke(state.linear_velocity, state.angular_velocity);
  double other_loss = 0;
  if (c.other_inverse_mass > 0) {
    const std::optional<BodyState> o = c.other.valid() ? world_.body_state(c.other) : std::nullopt;
    const Vec3 v_now = o ? o->linear_velocity : Vec3(c.other_v0 - c.impulse * c.other_inverse_mass);
    other_loss = 0.5 / c.other_inverse_mass * (c.other_v0.squaredNorm() - v_now.squaredNorm());
  }
  const std::optional<Material> other_material = material_of(c.other);
  removed = kinetic_energy_share(own_loss + other_loss, b.material, other_material);

  const Eigen::Matrix3d R = b.frame.rest_to_world(state);
  ImpactInput in;
  in.contacts = k;
  if (c.weight > 0) event.impact_point = c.point_sum / c.weight;
  // The velocities before the impact, in the frame of its contacts (Stiffness: the body's pose when
  // the impact began).
  const Eigen::Matrix3d R_contacts = touched ? c.first_rotation : R;
  in.body_velocity = R_contacts.transpose() * (c.v0 - c.other_v0);
  in.body_angular_velocity = R_contacts.transpose() * c.w0;
  in.other_mass = c.other_inverse_mass > 0 ? 1 / c.other_inverse_mass : std::numeric_limits<double>::infinity();
  in.other_material = other_material;
  return in;
}

// The work of one impact on a worker: a lazy piece's preparation, then break_body.
FRACTURE_INLINE FractureSystem::BreakOutput FractureSystem::run_pipeline(const std::shared_ptr<PreparedBody<double>>& prepared,
                                                                         const std::shared_ptr<const TetMesh<double>>& lazy,
                                                                         const std::shared_ptr<detail::SharedPreparation>& ahead,
                                                                         const Material& material, const PrepareSettings& prepare,
                                                                         const BreakInput& input, const BreakSettings& settings, ScratchPool& scratch,
                                                                         Executor* executor) {
  BreakOutput out;
  try {
    std::shared_ptr<PreparedBody<double>> body = prepared;
    if (!body && ahead) {
      Result<std::shared_ptr<PreparedBody<double>>> p = ahead->get(out.prepare_ms);
      if (!p) {
        out.preparation = Error{p.error().code, "preparation failed, the body stays unbreakable: " + p.error().message};
        return out;
      }
      body = out.prepared = p.value();
    } else if (!body) {
      const auto t0 = std::chrono::steady_clock::now();
      TetMesh<double> mesh = *lazy;
      mesh.update_topology();
      Result<PreparedBody<double>> p = prepare_body(mesh, material, prepare);
      out.prepare_ms = detail::elapsed_ms(t0);
      if (!p) {
        out.preparation = Error{p.error().code, "preparation failed, the body stays unbreakable: " + p.error().message};
        return out;
      }
      body = out.prepared = std::make_shared<PreparedBody<double>>(std::move(p.value()));
    }
    std::unique_ptr<BreakScratch> temporaries = scratch.take();
    Result<BrokenBody> broken = break_body(*body, input, settings, *temporaries, executor);
    scratch.give(std::move(temporaries));
    if (broken)
      out.broken = std::make_shared<BrokenBody>(std::move(broken.value()));
    else
      out.broken = broken.error();
  } catch (const std::exception& e) {
    out.broken = Error{ErrorCode::InternalError, std::string("pipeline: ") + e.what()};
  }
  return out;
}

// Hands an impact's pipeline to the workers (or runs it now, without workers). False when the
// body cannot be evaluated (still being prepared, unbreakable, over the tet budget).
FRACTURE_INLINE bool FractureSystem::decide(Candidate& c) {
  Breakable& b = bodies_.find(c.body)->second;
  if (!b.prepared) {
    if (b.job) {
      report_.unbroken.push_back({c.body, c.speed_change, 0, HoldReason::StillPreparing, "still being prepared"});
      return false;
    }
    if (!b.lazy_mesh) return false;  // its preparation failed before: unbreakable
    if (prepared_tets_ + b.lazy_mesh->num_tets() > settings_.tet_budget) {
      report_.budgets.push_back({Budget::Tets, "tet budget: " + std::to_string(prepared_tets_) + " + " + std::to_string(b.lazy_mesh->num_tets()) +
                                                   " > " + std::to_string(settings_.tet_budget) + " prepared tets; a piece was not evaluated"});
      report_.unbroken.push_back({c.body, c.speed_change, 0, HoldReason::TetBudget, "tet budget"});
      return false;
    }
  }
  const std::optional<BodyState> state = world_.body_state(c.body);
  if (!state) return false;

  InFlight f;
  f.body = c.body;
  f.decided_step = steps_;
  f.insert_step = steps_ + std::max(0, settings_.insert_delay_steps);
  FractureEvent& event = f.event;
  event.parent = c.body;
  event.depth = b.depth;
  event.impulse = c.impulse;
  event.speed_change = c.speed_change;
  BreakInput input;
  input.impact = impact_input(c, b, *state, input.kinetic_energy_removed, event);
  event.kinetic_energy_removed = input.kinetic_energy_removed;
  const Eigen::Matrix3d R = b.frame.rest_to_world(*state);
  input.motion.center = b.frame.center;
  input.motion.linear_velocity = R.transpose() * state->linear_velocity;
  input.motion.angular_velocity = R.transpose() * state->angular_velocity;
  f.motion = input.motion;

  BreakSettings bs = break_settings(b);
  event.seed = bs.fracture.seed = detail::mix_seed(b.fracture.seed, decisions_++);
  // No event makes more pieces than max_debris can hold (older debris makes room for the rest).
  bs.max_pieces = std::max(2, std::min(settings_.max_pieces_per_event, settings_.max_debris + (debris_.contains(c.body) ? 1 : 0)));
  if (bs.max_pieces < bs.fracture.max_points)
    report_.budgets.push_back(bs.max_pieces < settings_.max_pieces_per_event
                                  ? BudgetReached{Budget::Debris, "debris: " + std::to_string(settings_.max_debris) +
                                                                      " live pieces; this event may make " + std::to_string(bs.max_pieces)}
                                  : BudgetReached{Budget::PiecesPerEvent, "pieces per event: " + std::to_string(bs.max_pieces)});

  f.job = std::make_shared<BreakJob>();
  auto run = [job = f.job, prepared = b.prepared, lazy = b.lazy_mesh, ahead = b.ahead, material = b.material, prepare = settings_.prepare,
              input = std::move(input), bs, scratch = scratch_, executor = executor_, rehearsal = std::move(b.rehearsal)] {
    if (rehearsal) rehearsal->settle();
    job->finish(run_pipeline(prepared, lazy, ahead, material, prepare, input, bs, *scratch, executor));
  };
  b.breaking = true;
  in_flight_.push_back(std::move(f));
  if (executor_)
    executor_->submit(std::move(run));
  else
    run();
  return true;
}

// What break_body is told for an impact on `b` (decide() adds the event's seed and piece budget).
FRACTURE_INLINE BreakSettings FractureSystem::break_settings(const Breakable& b) const {
  BreakSettings bs;
  bs.load = settings_.load;
  bs.solve = settings_.solve;
  bs.cap_energy = settings_.cap_energy;
  bs.fracture = b.fracture;
  bs.max_pieces = settings_.max_pieces_per_event;
  bs.shapes = settings_.shapes;
  return bs;
}

namespace detail {
// The made-up hit of a warm-up run: the body's surface node lowest along x driven into a rigid
// counterpart at 30 m/s, hard enough to break any preset material into as many pieces as allowed.
inline BreakInput rehearsal_input(const PreparedBody<double>& body) {
  int lowest = body.boundary.nodes.front();
  for (const int i : body.boundary.nodes)
    if (rest_node(body, i).x() < rest_node(body, lowest).x()) lowest = i;
  const double speed = 30;  // m/s
  BreakInput input;
  Contact contact;
  contact.point = rest_node(body, lowest);
  contact.normal = Eigen::Vector3d::UnitX();
  contact.impulse = body.mass.mass * speed * Eigen::Vector3d::UnitX();
  input.impact.contacts = {contact};
  input.impact.body_velocity = -speed * Eigen::Vector3d::UnitX();
  input.motion.center = body.mass.center;
  input.kinetic_energy_removed = 0.5 * body.mass.mass * speed * speed;  // the hit stops the body
  return input;
}
}  // namespace detail

// Posts `b`'s warm-up runs (see FractureSystemSettings::warm_up) when it is the largest body yet:
// one per worker (up to 8), since an allocator keeps memory per thread; run one after the other,
// a worker waits for its turn, so two idle workers each run one.
FRACTURE_INLINE void FractureSystem::warm_up(Breakable& b) {
  if (!settings_.warm_up || !executor_ || !b.prepared || b.tets <= warmed_tets_ || b.prepared->boundary.nodes.empty()) return;
  warmed_tets_ = b.tets;
  b.rehearsal = std::make_shared<Rehearsal>();
  const auto input = std::make_shared<const BreakInput>(detail::rehearsal_input(*b.prepared));
  for (int k = 0; k < std::min(executor_->concurrency(), 8); ++k)
    executor_->submit([rehearsal = b.rehearsal, prepared = b.prepared, input, bs = break_settings(b), scratch = scratch_, executor = executor_] {
      std::lock_guard<std::mutex> turn(rehearsal->running);
      if (rehearsal->cancelled) return;  // a real hit came first
      try {
        std::unique_ptr<BreakScratch> temporaries = scratch->take();
        (void)break_body(*prepared, *input, bs, *temporaries, executor);
        scratch->give(std::move(temporaries));
      } catch (...) {  // a rehearsal's failure means nothing: the real hit reports its own
      }
    });
}

// At the insertion step: waits for the pipeline; reports a body that held, or keeps the result
// of one that broke for its swap (this step, or a later one if the insertion budget is spent).
FRACTURE_INLINE void FractureSystem::settle(InFlight& f) {
  const auto tw = std::chrono::steady_clock::now();
  f.job->wait();
  f.event.ms.wait = detail::elapsed_ms(tw);
  report_.wait_ms += f.event.ms.wait;
  BreakOutput out = std::move(*f.job->result);
  f.job.reset();
  f.finished = true;
  auto found = bodies_.find(f.body);
  if (found == bodies_.end() || !world_.body_state(f.body)) return;  // removed meanwhile
  Breakable& b = found->second;
  b.breaking = false;
  if (!out.preparation) {
    report_preparation(out.preparation, f.body, b.name, report_);
    b.lazy_mesh.reset();
    b.ahead.reset();
    return;
  }
  if (!out.broken) {
    report_.errors.push_back({out.broken.error().code, f.body, "'" + b.name + "': " + out.broken.error().message});
    return;
  }
  std::shared_ptr<BrokenBody> broken = std::move(out.broken.value());
  if (!broken->budget.empty()) report_.budgets.push_back({Budget::PiecesPerEvent, broken->budget});
  if (!broken->broken) {
    if (out.prepared) {  // keep the piece's preparation for its next impact
      report_preparation(attach(f.body, b, out.prepared), f.body, b.name, report_);
      b.lazy_mesh.reset();
      b.ahead.reset();
    }
    report_.unbroken.push_back(
        {f.body, f.event.speed_change, broken->strain_energy, broken->hold, broken->reason, broken->result.max_principal_stress});
    return;
  }
  b.breaking = true;  // until its swap
  f.finished = false;
  f.event.ms.prepare = out.prepare_ms;
  f.event.ms.pipeline = out.prepare_ms + broken->ms.total;
  for (const Piece<double>& piece : broken->result.pieces) f.bodies += !removed_as_dust(detail::node_extent(piece.mesh));
  f.broken = std::move(broken);
}

// Swaps the parent for its pieces in one World call. Each piece starts from the parent's pose and
// rigid motion now (its motion since the impact) plus its tau velocity change (SPEC §7).
FRACTURE_INLINE void FractureSystem::swap(InFlight& f) {
  using Vec3 = Eigen::Vector3d;
  const auto ts = std::chrono::steady_clock::now();
  auto found = bodies_.find(f.body);
  const std::optional<BodyState> now = world_.body_state(f.body);
  f.finished = true;
  if (found == bodies_.end() || !now) return;  // removed while its swap was deferred
  const BodyState& state = *now;
  BrokenBody& broken = *f.broken;
  const FractureResult<double>& r = broken.result;
  FractureEvent& event = f.event;
  event.strain_energy_uncapped = broken.strain_energy_uncapped;
  event.strain_energy = broken.strain_energy;
  event.max_principal_stress = r.max_principal_stress;
  event.contact_time = broken.contact_time;
  event.fracture_energy = r.fracture_energy;
  event.kinetic_energy_gain = r.kinetic_energy_gain;
  event.dissipated_energy = r.dissipated_energy;
  event.points = r.points;
  event.points_budget_reached = r.points_budget_reached;
  event.hash = broken.hash;
  event.ms.load = broken.ms.load;
  event.ms.solve = broken.ms.solve + broken.ms.average;
  event.ms.points = broken.ms.points;
  event.ms.split = broken.ms.split;
  event.ms.pieces = broken.ms.pieces;
  event.ms.velocity = broken.ms.velocity;
  event.ms.shapes = broken.ms.shapes;

  Breakable parent = std::move(found->second);
  bodies_.erase(found);
  // Its factorization (tens of MB at 10k tets) is freed on a worker: unmapping that much memory
  // took 2-4 ms of the swap's step on the simulation thread.
  if (executor_ && parent.prepared) executor_->submit([prepared = std::move(parent.prepared)]() mutable { prepared.reset(); });
  prepared_tets_ -= parent.tets;
  // A piece that breaks again gives its pieces its own group: they then also ignore the siblings
  // of their parent that they overlap at creation, instead of being pushed out of them.
  const std::uint64_t group = parent.group != 0 ? parent.group : ++groups_;
  const Eigen::Matrix3d R = parent.frame.rest_to_world(state);
  const DebrisSettings& policy = settings_.debris;
  std::vector<RigidBodyDesc> descs;
  std::vector<size_t> index;  // piece of each desc
  std::vector<double> sizes;
  descs.reserve(static_cast<size_t>(f.bodies));
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    PieceShape& shape = broken.shapes[i];
    const Vec3 offset = R * (shape.center - parent.frame.center);
    const Vec3 dv = r.linear_velocity[i] - (f.motion.linear_velocity + f.motion.angular_velocity.cross(shape.center - f.motion.center));
    const Vec3 dw = r.angular_velocity[i] - f.motion.angular_velocity;
    PieceBody pb;
    pb.mass = r.mass[i].mass;
    pb.linear_velocity = state.linear_velocity + state.angular_velocity.cross(offset) + R * dv;
    pb.angular_velocity = state.angular_velocity + R * dw;
    pb.body_from_rest.linear() = shape.axes.transpose();
    pb.body_from_rest.translation() = -shape.axes.transpose() * shape.center;
    const double size = detail::node_extent(r.pieces[i].mesh);
    const bool dust = size < policy.dust_size;
    pb.dust = removed_as_dust(size);
    pb.breakable = !dust && parent.depth + 1 < settings_.max_depth && size >= settings_.min_breakable_size;
    event.pieces.push_back(pb);
    if (pb.dust) {
      ++event.dust_pieces;
      event.dust_mass += pb.mass;
      continue;
    }
    RigidBodyDesc d;
    if (dust) {
      d.hulls.push_back(detail::bounding_box_hull(shape));
    } else {
      d.hulls = std::move(shape.hulls);
      d.parts = std::move(shape.clouds);
    }
    d.mass = pb.mass;
    d.principal_inertia = shape.moments;
    d.position = state.position + offset;
    d.orientation = Eigen::Quaterniond(R * shape.axes).normalized();
    d.linear_velocity = pb.linear_velocity;
    d.angular_velocity = pb.angular_velocity;
    d.friction = parent.friction;
    d.restitution = parent.restitution;
    d.sibling_group = group;
    d.name = parent.name + ", piece " + std::to_string(i);
    d.small_debris = policy.small_size > 0 && size < policy.small_size;
    descs.push_back(std::move(d));
    index.push_back(i);
    sizes.push_back(size);
  }
  make_room(static_cast<int>(descs.size()));
  std::vector<BodyId> ids(descs.size());
  world_.create_bodies(descs.data(), descs.size(), f.body, ids.data());
  std::vector<std::shared_ptr<detail::SharedPreparation>> ahead;  // pieces to prepare on the workers
  debris_.erase(f.body);
  for (size_t k = 0; k < descs.size(); ++k) {
    PieceBody& pb = event.pieces[index[k]];
    if (!ids[k].valid()) {
      report_.errors.push_back({ErrorCode::InvalidArgument, f.body,
                                "the World refused piece " + std::to_string(index[k]) + " of '" + parent.name + "': " + world_.last_error()});
      pb.breakable = false;
      continue;
    }
    pb.id = ids[k];
    debris_.add(ids[k], steps_, sizes[k]);
    event.collision_parts += static_cast<int>(descs[k].hulls.size() + descs[k].parts.size());
    if (!pb.breakable) continue;
    const PieceShape& shape = broken.shapes[index[k]];
    Breakable child;
    child.lazy_mesh = std::shared_ptr<const TetMesh<double>>(f.broken, &broken.result.pieces[index[k]].mesh);
    child.material = parent.material;
    child.name = parent.name + ", piece " + std::to_string(index[k]);
    if (executor_ && settings_.prepare_pieces_ahead_min_tets > 0 && child.lazy_mesh->num_tets() >= settings_.prepare_pieces_ahead_min_tets) {
      child.ahead = std::make_shared<detail::SharedPreparation>(child.lazy_mesh, child.material, settings_.prepare);
      ahead.push_back(child.ahead);
    }
    child.fracture = parent.fracture;
    child.frame.center = shape.center;
    child.frame.axes = shape.axes;
    child.frame.moments = shape.moments;
    child.depth = parent.depth + 1;
    child.friction = parent.friction;
    child.restitution = parent.restitution;
    child.group = group;
    bodies_[ids[k]] = std::move(child);
  }
  event.result = std::shared_ptr<const FractureResult<double>>(f.broken, &broken.result);
  event.latency_steps = static_cast<int>(steps_ - f.decided_step);
  event.ms.world = detail::elapsed_ms(ts);
  // Once the swap is done (not during it, on the cores it needs): a piece removed before its task
  // runs is not prepared for nothing.
  for (const auto& a : ahead)
    executor_->submit([weak = std::weak_ptr<detail::SharedPreparation>(a)] {
      if (auto prepare = weak.lock()) prepare->run_if_idle();
    });
  event.ms.total = event.ms.pipeline + event.ms.world;
  report_.insert_ms += event.ms.world;
  report_.events.push_back(std::move(event));
}

// Removes the oldest (then smallest) debris so that `count` more pieces fit under max_debris.
FRACTURE_INLINE void FractureSystem::make_room(int count) {
  const int excess = debris_.size() + count - settings_.max_debris;
  if (excess <= 0) return;
  auto in_flight = [&](BodyId id) {
    auto b = bodies_.find(id);
    return b != bodies_.end() && b->second.breaking;
  };
  const std::vector<BodyId> victims = debris_.oldest_smallest(excess, in_flight);
  for (BodyId id : victims) remove_debris(id);
  report_.budgets.push_back({Budget::Debris, "debris: " + std::to_string(settings_.max_debris) + " live pieces; the " +
                                                 std::to_string(victims.size()) + " oldest removed"});
}

FRACTURE_INLINE void FractureSystem::remove_debris(BodyId id) {
  if (const std::optional<BodyState> s = world_.body_state(id)) {
    ++report_.removed_debris;
    report_.removed_debris_mass += s->mass;
  }
  world_.destroy_body(id);
  debris_.erase(id);
  if (auto b = bodies_.find(id); b != bodies_.end()) {
    prepared_tets_ -= b->second.prepared ? b->second.tets : 0;
    bodies_.erase(b);
  }
}

FRACTURE_INLINE void FractureSystem::apply_debris_policy() {
  const std::vector<BodyId> expired = debris_.expire(world_, settings_.debris, steps_, world_.step_size());
  for (BodyId id : expired) {
    auto b = bodies_.find(id);
    if (b == bodies_.end() || !b->second.breaking) remove_debris(id);
  }
}

// The velocities of every breakable body in free flight (no contact this step), for the impacts
// of the next steps.
FRACTURE_INLINE void FractureSystem::remember_velocities(const std::set<BodyId>& touching) {
  for (auto& [id, b] : bodies_) {
    if (touching.count(id)) continue;
    const std::optional<BodyState> s = world_.body_state(id);
    if (!s) continue;
    b.last_velocity = s->linear_velocity;
    b.last_angular_velocity = s->angular_velocity;
    b.last_free = steps_;
  }
}

FRACTURE_INLINE const StepReport& FractureSystem::update() noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  report_ = StepReport{};
  ++steps_;
  try {
    attach_finished_preparations();
    forget_removed_bodies();
    std::vector<Candidate> candidates;
    std::set<BodyId> touching;
    collect_candidates(candidates, touching);
    report_.impacts = static_cast<int>(candidates.size());
    int decided = 0;
    for (Candidate& c : candidates) {
      if (decided >= settings_.max_events_per_step) {
        report_.budgets.push_back({Budget::EventsPerStep, "events per step: " + std::to_string(settings_.max_events_per_step) + " reached, " +
                                                              std::to_string(candidates.size() - static_cast<size_t>(decided)) + " impacts skipped"});
        break;
      }
      if (decide(c)) ++decided;
    }
    // Impacts due now, in decision order. The insertion budget defers whole swaps (never part of
    // one: siblings created in different steps would not ignore each other); the first swap of a
    // step always goes ahead.
    int inserted = 0;
    for (InFlight& f : in_flight_) {
      if (!f.broken && f.insert_step <= steps_) settle(f);
      if (f.finished || !f.broken) continue;
      const bool over_count = settings_.max_inserts_per_step > 0 && inserted + f.bodies > settings_.max_inserts_per_step;
      const bool over_time = settings_.max_insert_ms_per_step > 0 && detail::elapsed_ms(t0) >= settings_.max_insert_ms_per_step;
      if (inserted > 0 && (over_count || over_time)) {
        report_.deferred_pieces += f.bodies;
        continue;
      }
      swap(f);
      inserted += f.bodies;
    }
    in_flight_.erase(std::remove_if(in_flight_.begin(), in_flight_.end(), [](const InFlight& f) { return f.finished; }), in_flight_.end());
    report_.in_flight = static_cast<int>(in_flight_.size());
    if (report_.deferred_pieces > 0)
      report_.budgets.push_back({Budget::Insertion, "insertion: " + std::to_string(report_.deferred_pieces) + " pieces wait for the next step (" +
                                                        (settings_.max_insert_ms_per_step > 0 ? "max_insert_ms_per_step" : "max_inserts_per_step") +
                                                        ")"});
    apply_debris_policy();
    remember_velocities(touching);
  } catch (const std::exception& e) {
    report_.errors.push_back({ErrorCode::InternalError, BodyId{}, std::string("update: ") + e.what()});
  } catch (...) {
    report_.errors.push_back({ErrorCode::InternalError, BodyId{}, "update: unknown exception"});
  }
  world_.clear_contact_events();
  for (auto& m : pending_budgets_) report_.budgets.push_back(std::move(m));
  for (auto& m : pending_warnings_) report_.warnings.push_back(std::move(m));
  pending_budgets_.clear();
  pending_warnings_.clear();
  report_.ms = detail::elapsed_ms(t0);
  return report_;
}

#endif  // FRACTURE_SYSTEM_DEFINITIONS

}  // namespace fracture
