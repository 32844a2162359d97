#pragma once
// fracture::bullet::BulletWorld: fracture::World (fracture/world/world.hpp) on a real
// btDiscreteDynamicsWorld, float or double Bullet.
//
// Wrapping: BulletWorld(world) hooks the world's post-tick callback (setInternalTickCallback with
// isPreTick = false), chaining the one the user had installed (it is still called, after ours,
// with the world user info untouched), and restores it in its destructor, which also removes
// every body it added. Only one BulletWorld may wrap a world at a time (a second is inert:
// create_body fails and last_error() says why). The near callback, the pre-tick callback, the
// overlap filter and the dispatcher are left alone. While wrapped, do not replace the post-tick
// callback, and do not remove or delete a tracked body behind the adapter's back (destroy_body
// it first); constraints you attach to created bodies must be removed before destroy_body.
//
// Contact events are read after the solver, in the post-tick callback of every substep, whether
// the world is stepped by step() or by the user's own stepSimulation(): each contact point that
// carried a normal impulse (getAppliedImpulse() > 0) in a manifold with at least one tracked body
// becomes one event. Bullet's conventions, checked by tests/bullet: m_normalWorldOnB points from
// body B to body A; body A receives +normal × appliedImpulse and +lateralFrictionDir_i ×
// appliedImpulseLateral_i (dir 2 only in SOLVER_USE_2_FRICTION_DIRECTIONS mode; Bullet's default
// is one friction direction, along the sliding velocity; make_default's world uses two). An
// event's `a` is the tracked body when only one is, else the dynamic one when the other is
// static, else Bullet's body A. Manifolds of sleeping islands are skipped (Bullet does not solve
// them; their impulses are stale). Rolling and spinning friction torques and split-impulse
// position corrections are not momentum and are not reported. Predictive (CCD) contacts report
// Bullet's point, the body's centre.
//
// Sibling groups: when a body with sibling_group g != 0 is created and g has had no engine
// substep since its first body was created (one fracture's pieces are created together), it is
// blocked from every earlier body of g whose bounding box (Bullet's broadphase AABB, enlarged by
// the contact breaking threshold, as the next substep makes it) overlaps its own. Blocked pairs
// are skipped by Bullet's dispatcher and by CCD sweeps (btCollisionObject::setIgnoreCollisionCheck,
// the mechanism Bullet uses for jointed bodies). After each substep every blocked pair whose
// broadphase AABBs no longer overlap is released and collides normally from then on. A body
// created in g after a substep has run is never blocked. Cost: one broadphase AABB query per
// creation (O(log bodies) + the bodies it overlaps), O(blocked pairs) per substep, nothing per
// broadphase pair; no near callback, so it is safe with Bullet's multithreaded dispatcher.
//
// Bodies from create_body: one btConvexHullShape per part (fracture/bullet/convex_shape.hpp:
// shrunk by the margin so hull + margin = the given hull; reduced to BodySettings::hull
// .max_vertices) and one per ready hull (RigidBodyDesc::hulls: its vertices as given, margin
// hull.margin, no hull computation; collision_margin() is BodySettings::hull.margin, what the
// hulls should be shrunk by), a btCompoundShape with identity child transforms for several; mass
// and principal inertia exactly from the desc (setMassProps, never calculateLocalInertia); friction
// and restitution from the desc. Bullet combines coefficients as products, so the static helpers
// default to friction 1 and restitution 1: the dynamic body's coefficients are the contact's.
// Polyhedral features (initializePolyhedralFeatures) are not initialised: Bullet's polyhedral
// clipping works on the hull without its margin, so shrunk hulls sink by it (measured: a stack
// of three 20 cm boxes rests 4, 12 and 21 mm low with them, within 1 mm without) and it costs
// about 4 times more per step. A ready hull is checked as data only (at least 4 finite vertices
// and 4 faces, consistent face arrays, unit normals, margin >= 0); its faces and planes are not used.
// CCD (single-hull bodies only: Bullet sweeps convex shapes, never compounds): the motion
// threshold is the distance r from the centre of mass to the nearest face of the collision hull
// (a ready hull's inner_radius), so CCD runs only in substeps where a body moves more than r
// (below that it cannot cross a wall without overlapping it after some substep), and the swept
// sphere has radius 0.9 r so it fits inside the body and never stops it before its surface touches.
//
// Small debris (RigidBodyDesc::small_debris) is added with collision filter group
// btBroadphaseProxy::DebrisFilter and mask AllFilter ^ DebrisFilter: the broadphase never pairs
// two of them; everything with Bullet's default masks (dynamic: AllFilter, static: AllFilter ^
// StaticFilter) still collides with them. An object of yours whose mask lacks DebrisFilter
// ignores them; do not give DebrisFilter to objects of yours that must collide with them.
//
// Sleeping: Bullet deactivates an island once all its bodies have stayed below their sleeping
// thresholds (BodySettings; the angular one scaled to each body's size) for gDeactivationTime
// (2 s); BodyState::asleep is !isActive() (ISLAND_SLEEPING or DISABLE_SIMULATION; static bodies,
// which Bullet keeps ISLAND_SLEEPING, report asleep too; DISABLE_DEACTIVATION bodies never do).
//
// create_bodies: Bullet 3.24 has no batch insertion for rigid bodies (btDbvtBroadphase inserts
// and pairs each proxy on its own; its deferred pairing applies to every step, not one call), so
// it destroys `remove`, reserves the adapter's and the world's arrays for count more bodies, then
// creates them one by one. Siblings created in one call block each other as in separate calls.
//
// Ids: slot index + generation (never 0). Bodies the adapter created (create_body,
// add_static_box, add_ground_plane) are owned and deleted by destroy_body; adopted bodies are the
// user's: destroy_body only forgets them. Static and kinematic bodies report mass = infinity.
//
// Nothing throws out of the adapter; bad input gives an invalid id and last_error().

#include <fracture/bullet/convex_shape.hpp>
#include <fracture/world/world.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace fracture::bullet {

/// How create_body builds bodies (read at each create_body).
struct BodySettings {
  HullSettings hull;  ///< collision margin (m) and hull reduction
  /// Bullet puts an island to sleep once all its bodies have stayed 2 s (gDeactivationTime)
  /// below both thresholds. Bullet's 0.8 m/s suits metre-sized props; centimetre debris would
  /// freeze while visibly sliding or rolling, hence 0.1 m/s. The angular threshold stays at
  /// Bullet's 1 rad/s: resting hulls rock at up to 0.5 rad/s (contact jitter, measured on a
  /// stack of three 20 cm boxes), which a lower one would mistake for motion, keeping piles awake.
  /// A body of radius r (its collision surface's furthest point from the centre of mass) gets
  /// linear_sleeping_threshold / r instead when that is higher, so that its rim, like its centre,
  /// may move at up to the linear threshold: resting centimetre debris twitches at up to 4 rad/s
  /// in a heap (2 cm/s at the rim of a 1 cm piece). Heaps of 30 random hulls of 1-5 cm dropped
  /// from up to 25 cm (12 seeds) were all asleep 2.9-5.1 s after the drop at 240 Hz and 3.7-11.5 s
  /// at 60 Hz; with 1 rad/s for all, 3.0 s to over 20 s (2 never) at 240 Hz, and 9 of 12 never
  /// within 20 s at 60 Hz. Isolated debris sleeps 2.0-3.0 s after its drop at either rate.
  double linear_sleeping_threshold = 0.1;   ///< (m/s)
  double angular_sleeping_threshold = 1.0;  ///< (rad/s), raised per body as above
  bool ccd = true;                          ///< continuous collision detection for single-hull bodies (see the header comment)
};

/// fracture::World on a btDiscreteDynamicsWorld. See the header comment for the rules.
class BulletWorld final : public World {
 public:
  /// Wraps the user's world; the user keeps owning it and must outlive this object.
  explicit BulletWorld(btDiscreteDynamicsWorld& world);
  /// A self-contained world (btDbvtBroadphase, btCollisionDispatcher on a
  /// btDefaultCollisionConfiguration, btSequentialImpulseConstraintSolver) with `gravity` (m/s^2).
  /// Its configuration adds perturbed contact points to convex-plane and convex-convex manifolds
  /// with fewer than 3 (set*MultipointIterations(3, 3)): without them sliding debris rocks on one
  /// corner (measured in bullet_world.cpp). Its solver uses two friction directions per contact
  /// (SOLVER_USE_2_FRICTION_DIRECTIONS): with Bullet's one (along the slip) a resting piece has no
  /// friction across it, and centimetre debris tumbles in place and never sleeps (measured in
  /// bullet_world.cpp). Do the same in a world of your own.
  static std::unique_ptr<BulletWorld> make_default(const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81));
  ~BulletWorld() override;
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  /// Steps the world by dt (s): fixed_dt = 0 takes exactly one substep of dt (max_substeps is
  /// then ignored); fixed_dt > 0 is stepSimulation(dt, max_substeps, fixed_dt), Bullet's fixed
  /// substeps with its time accumulator. Returns the substeps taken (0 for a bad dt).
  int step(double dt, int max_substeps = 1, double fixed_dt = 0);

  /// Tracks a body of the user's that is in the world (e.g. a prop): it gets an id, a state and
  /// contact events. Not owned: destroy_body only forgets it. Its id again if already tracked.
  BodyId adopt(btRigidBody* body);
  /// An owned static box: half extents (m), centre (m), Bullet friction and restitution.
  BodyId add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position, double friction = 1, double restitution = 1);
  /// An owned static plane {x : normal·x = offset}: normal (any length > 0), offset (m).
  BodyId add_ground_plane(const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ(), double offset = 0, double friction = 1, double restitution = 1);

  /// The Bullet body of a tracked id, nullptr for an invalid or stale one.
  btRigidBody* rigid_body(BodyId id) const;
  /// Tracked bodies (created, adopted and static helpers).
  std::size_t body_count() const;
  btDiscreteDynamicsWorld& dynamics_world() const;
  const BodySettings& body_settings() const;
  void set_body_settings(const BodySettings& settings);
  /// Why the most recent refused call (create_body, create_bodies, adopt, add_static_box,
  /// add_ground_plane, step) was refused, naming the call, the body and the problem; "" while none
  /// has been (fracture::World::last_error). A later success does not clear it.
  const std::string& last_error() const override;

  BodyId create_body(const RigidBodyDesc& desc) override;
  void destroy_body(BodyId id) override;
  void create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) override;
  /// BodySettings::hull.margin (m): ready hulls must be shrunk by it.
  double collision_margin() const override;
  std::optional<BodyState> body_state(BodyId id) const override;
  ContactEvents contact_events() const override;
  void clear_contact_events() override;
  Eigen::Vector3d gravity() const override;
  /// The last substep's length (s); before any, the fixed step of the last step() call, else 1/60.
  double step_size() const override;

  struct Impl;  // bullet_world.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracture::bullet
