#pragma once
// fracture::ode::OdeWorld: fracture::World on an ODE (0.16, double precision) dWorldID and
// dSpaceID. See fracture/world/world.hpp for the contract.
//
// Stepping. ODE has no contact impulses: contact joints are made by the user's near callback.
// Either call step(dt) (collide, dWorldStep or QuickStep, after_step, empty the contacts; see
// StepSolver), or step ODE yourself: in your near callback call collide(o1, o2)
// for every pair (it makes the contact joints and remembers them), run dWorldStep or
// dWorldQuickStep, then call after_step(dt) before the contact joints are destroyed. after_step
// turns each joint's dJointFeedback force on body 1 into an impulse (f1 × dt) and records a
// ContactEvent: a is the tracked body (body 1 of the joint) whenever one of the two is tracked,
// the normal is ODE's contact normal (from b towards a: a resting body's points up, tested), the
// point lies on a's surface (to within the penetration depth for dCollide's colliders).
//
// Bodies and geoms are created and destroyed only between steps: ODE locks the space while
// dSpaceCollide runs (and asserts), and contact joints still refer to their bodies until the
// contact group is emptied.
//
// Contacts (collide):
//  - pairs of two static geoms, of one body, or of bodies joined by a non-contact joint are skipped;
//  - so are pairs of two small-debris bodies (RigidBodyDesc::small_debris; one flag test per pair
//    of tracked bodies). Pairs of sleeping bodies are not: their joints are not solved (so they
//    report nothing) until an awake body touches one of them, and then they support it in that
//    very step (tested);
//  - convex-convex and convex-box pairs (both geoms known to the adapter or ODE boxes) use the
//    adapter's separating-axis contact generator (several points per face contact), not ODE's
//    libccd path, which gives one point per pair (measured: a box resting on a box creeps and
//    turns) and can abort on a face-to-face convex-box contact; every other pair uses dCollide;
//  - at most kMaxContactsPerPair points are kept per geom pair, chosen to span the patch;
//  - ODE's convex-plane collider (dCollide) finds nothing for a convex wholly below the plane, so
//    a piece that gets from above the ground plane to wholly below it in one step falls through
//    (measured: 19 of 40 debris hulls of 1-10 cm dropped in a heap from up to 36 cm at 60 Hz, 3
//    of 150 at 240 Hz);
//  - surface: mode dContactApprox1 (mu is a Coulomb coefficient: the friction bound scales with
//    the normal force), mu = sqrt(mu_a * mu_b), bounce = max(e_a, e_b) with dContactBounce only
//    when it is > 0 (bounce_vel kBounceVelocity); dContactFDir1 along the sliding velocity when
//    the contact slips (ODE's friction pyramid then limits sliding friction to mu·N in every
//    direction); no soft ERP/CFM: the world's ERP and CFM apply, so the reported impulses are
//    those of the stiff contact the solver computed;
//  - friction and restitution: the body's (create_body, adopt) or the geom's (add_ground_plane,
//    add_static_box, set_material), else kDefaultFriction and 0.
//
// Sleeping: bodies made by create_body have ODE's auto-disable on, with BodySettings' thresholds
// (see there; adopted bodies keep their own settings); BodyState::asleep is !dBodyIsEnabled. ODE
// re-enables a disabled body when an enabled one touches it (island walk), and never disables a
// body without a joint (mid-air).
//
// Sibling groups: tracked bodies with the same non-zero sibling_group whose bounding boxes overlap
// in the first step after the later of the two was created are "blocked": collide() skips them
// and marks them seen; after_step releases blocked pairs not seen in that step (their AABBs came
// apart), and from then on they collide normally. Siblings that first meet later are never
// blocked. One hash-map look-up per sibling pair and step. The pieces of a piece that breaks
// again should get the group of their parent: they then also ignore the parent's siblings they
// overlap at creation (with a new group they would be pushed out of them).
//
// ODE's own reference-counted dInitODE2 / dCloseODE are called once per process by the adapter:
// the first OdeWorld initialises ODE (and allocates the calling thread's collision data), the last
// one to go closes it. A user who creates the world first has already called dInitODE2; the
// adapter's pair of calls is then harmless.
//
// Threading: as world.hpp says, one thread (the one stepping ODE) calls everything. Worlds in
// different threads: ODE steps every world that has no threading implementation of its own with one
// process-wide job list, which two threads stepping at once corrupt (ODE aborts). make_default's
// world has its own (dThreadingAllocateSelfThreadedImplementation); give yours one the same way.
// ODE's solvers use process-wide state (QuickStep's random generator, the message handler through
// which an LCP failure is seen): step() solves under one process-wide lock and reseeds QuickStep's
// generator first, so the same world state gives the same step in any thread. If you step ODE
// yourself from several threads, serialize the solver calls the same way.
//
// Static helpers: add_ground_plane and add_static_box make geoms without a body, owned by the
// adapter and tracked like bodies (as BulletWorld's are): they return a BodyId, contact events
// name it (b, inverse mass 0), body_state reports it static (mass infinity, asleep), destroy_body
// removes it. A static geom of the user's (dCreatePlane in your space) stays untracked: its
// events have an invalid id, as world.hpp says.
//
// This header needs no ODE header: the handle types below are declared as <ode/common.h>
// declares them, and everything else lives in ode_world.cpp.
//
// Nothing throws: unusable input gives an invalid id (or nothing done), and last_error() names
// the call, the body and the problem.

// ODE's opaque handle types, declared exactly as <ode/common.h> declares them (redeclaring a
// typedef to the same type is allowed), so that users see no ODE internals through this header.
struct dxWorld;
struct dxSpace;
struct dxBody;
struct dxGeom;
struct dxJointGroup;
typedef struct dxWorld* dWorldID;
typedef struct dxSpace* dSpaceID;
typedef struct dxBody* dBodyID;
typedef struct dxGeom* dGeomID;
typedef struct dxJointGroup* dJointGroupID;

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "fracture/world/world.hpp"

namespace fracture::ode {

class OdeWorld final : public World {
 public:
  static constexpr int kMaxContactsPerPair = 4;  ///< contact points kept per geom pair
  /// Hull vertices kept per part: larger hulls are reduced to their extremes along this many
  /// directions (the SAT contact cost grows with the product of the two hulls' edge counts).
  static constexpr unsigned kMaxHullVertices = 64;
  static constexpr int kMaxRawContacts = 64;            ///< points asked from dCollide before reduction
  static constexpr double kDefaultFriction = 0.5;       ///< for geoms the adapter knows nothing about
  static constexpr double kBounceVelocity = 0.1;        ///< (m/s) below this approach speed nothing bounces
  static constexpr double kSlipVelocity = 1e-6;         ///< (m/s) above this the friction axis follows the slip
  static constexpr double kDefaultStepSize = 1.0 / 60;  ///< (s) step_size() before the first step

  /// make_default's world: ERP 0.2 (a fifth of the penetration corrected per step), CFM 1e-5
  /// (keeps the LCP of redundant resting contacts well posed; a stack of six 1 kg boxes sinks
  /// 0.01 mm and its impulses stay exact), contact correcting velocity capped at 1 m/s
  /// (penetration recovery must not launch bodies), surface layer 0 (a resting body sits at its
  /// geometric height).
  static constexpr double kDefaultErp = 0.2;
  static constexpr double kDefaultCfm = 1e-5;
  static constexpr double kDefaultMaxCorrectingVelocity = 1.0;  ///< (m/s)

  /// Wraps the user's world and space; the user keeps owning them and must destroy them after
  /// this object. Contact joints go into contact_group when given (then the user empties it
  /// after after_step), else into a group the adapter owns and after_step empties.
  OdeWorld(dWorldID world, dSpaceID space, dJointGroupID contact_group = nullptr);
  /// A world, hash space and contact group owned by the adapter (see kDefaultErp), for examples
  /// and tests. gravity in m/s^2.
  static std::unique_ptr<OdeWorld> make_default(const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81));
  ~OdeWorld() override;
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  /// How create_body makes bodies (read at each create_body).
  struct BodySettings {
    /// ODE auto-disable (per body): disabled once it has touched something (has a joint) and
    /// stayed below both thresholds (instantaneous speeds, one sample, as Bullet tests them) for
    /// sleeping_time; the angular threshold is raised per body to linear_sleeping_threshold / r
    /// (r: its furthest vertex from the centre of mass) as Bullet's is. Bullet's values and
    /// reasons (fracture/bullet/bullet_world.hpp, BodySettings), measured on ODE: random debris
    /// hulls (16-32 vertices, 1-10 cm) come to exact rest under dWorldStep (|v|, |w| 0 to
    /// rounding) and were all asleep 2.1-3.0 s after their drop (40 isolated or in a heap, 60 and
    /// 240 Hz; 12 heaps of 30 of 1-5 cm at 240 Hz: 2.5-3.4 s); in a heap of 150 (QuickStep) they
    /// twitch at up to 0.04 m/s and 5 rad/s, and 147 were asleep by 4.8 s (9.0 s with 1 rad/s for
    /// all; the other 3 fell through the ground, see the header comment); a body sliding at
    /// 0.5 m/s stays awake (tests/ode).
    double linear_sleeping_threshold = 0.1;   ///< (m/s)
    double angular_sleeping_threshold = 1.0;  ///< (rad/s), raised per body as above
    double sleeping_time = 2.0;               ///< (s); infinity (or not >= 0): never disabled
  };
  void set_body_settings(const BodySettings& settings);
  const BodySettings& body_settings() const;
  /// Why the most recent refused call (create_body, create_bodies, adopt, add_ground_plane,
  /// add_static_box, set_material, step) was refused, naming the call, the body and the problem;
  /// "" while none has been (fracture::World::last_error). A later success does not clear it.
  const std::string& last_error() const override;

  // --- fracture::World ---------------------------------------------------------------------
  /// One ODE body with dMassSetParameters(mass, centre 0, diag(principal_inertia)), auto-disable
  /// per BodySettings, and one dCreateConvex geom per part and per ready hull, positioned by its
  /// vertex mean so the geom origin is inside it: a part is the hull of its points
  /// (adapter_kit::point_hull: Qhull, reduced to kMaxHullVertices support points); a ready hull
  /// (RigidBodyDesc::hulls, margin 0 = collision_margin()) is copied as given, with no hull computation
  /// (detail::make_convex_polyhedron: its faces must be counter-clockwise from outside and close
  /// the surface); a ready hull with a margin != 0 is made for an engine with margins, and its
  /// vertices are used as a part (the body is then its shrunk polytope, smaller by the margin).
  /// Invalid id, with last_error(), when adapter_kit::check_body_desc refuses the description (no
  /// parts and no hulls, non-finite points, a ready hull unusable as data, mass or an inertia not
  /// positive and finite, pose or velocities not finite, friction < 0, restitution outside
  /// [0, 1]), a part has fewer than 4 points or a flat hull, or a ready hull's geometry is unusable.
  BodyId create_body(const RigidBodyDesc& desc) override;
  /// destroy_body(remove), then create_body for each; ODE has no batch insertion (dBodyCreate and
  /// dCreateConvex each insert one object), so only the adapter's tables are reserved once.
  void create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) override;
  /// 0: ODE's collision surface is the geometry itself; ready hulls must not be shrunk.
  double collision_margin() const override { return 0; }
  /// Destroys a body create_body made (its geoms and hull arrays too) or a static helper; an
  /// adopted body is only forgotten. Ignores invalid or stale ids.
  void destroy_body(BodyId id) override;
  /// Pose and velocities from ODE; mass infinity for a kinematic body; asleep when disabled. For an
  /// adopted body the inertia reported is the diagonal of its dMass (its axes should be principal).
  /// A static helper: its geom's pose (a plane's is the identity at the origin), no velocity, mass
  /// infinity, asleep.
  std::optional<BodyState> body_state(BodyId id) const override;
  ContactEvents contact_events() const override;
  void clear_contact_events() override;
  Eigen::Vector3d gravity() const override;
  double step_size() const override;

  // --- ODE side ----------------------------------------------------------------------------
  /// Call from a near callback for a pair of geoms (not spaces): applies the sibling rule,
  /// finds the contacts, creates one contact joint per point (with a pooled dJointFeedback) and
  /// remembers it for after_step. Returns the number of joints created.
  int collide(dGeomID o1, dGeomID o2);
  /// Call once after each dWorldStep / dWorldQuickStep of dt seconds, before the contact joints
  /// are destroyed: records the events of the step, releases separated siblings, empties the
  /// adapter's own contact group.
  void after_step(double dt);
  /// dSpaceCollide (nested spaces too) with collide() as the near callback, the solver (below),
  /// after_step(dt), then empties the contact group.
  void step(double dt);
  /// How step() solves. dWorldStep, ODE's Dantzig LCP, gives exact contact forces (a resting
  /// body reports m·g·dt to rounding) but its cost explodes with an island's rows (one island of
  /// boxes, measured: 62 contacts 2.6 ms, 127 contacts 9.6 ms, 287 contacts 233 ms, 742 contacts
  /// 6.9 s per step), so a step with more contact joints than max_dantzig_contacts uses
  /// dWorldQuickStep (projected Gauss-Seidel, linear: 742 contacts 4.7 ms) instead, with
  /// impulses as accurate as its iterations converge (a resting stack of three boxes: within 1e-3
  /// of m·g·dt at 100 iterations, 50 % off at 40). Dantzig's pivoting can also fail on
  /// degenerate contact sets ("LCP internal error"; the forces it then returns launched debris
  /// at km/s, measured): step() catches that message, puts every body with a geom in the space
  /// back to its state before the step and redoes it with QuickStep, counted by lcp_fallbacks().
  /// (A body with no geom and no joint would be integrated twice.)
  struct StepSolver {
    int max_dantzig_contacts = 128;   ///< dWorldStep up to this many contact joints in a step
    int quick_step_iterations = 100;  ///< dWorldQuickStep iterations above it and after a failed dWorldStep
  };
  void set_step_solver(const StepSolver& solver);
  const StepSolver& step_solver() const;
  /// How many dWorldStep steps were redone with QuickStep since construction.
  int lcp_fallbacks() const;

  /// Tracks a body the user made (its geoms must already be attached); the user keeps owning
  /// it. friction (Coulomb coefficient) and restitution as in RigidBodyDesc. Invalid id (and
  /// last_error()) for a null body, one of another world, or a bad friction or restitution.
  BodyId adopt(dBodyID body, double friction = kDefaultFriction, double restitution = 0.0);
  /// A static plane n·x = offset (normal n of any length > 0, offset in m), owned by the adapter
  /// and tracked (see the header comment). Invalid id (and last_error()) for bad arguments.
  BodyId add_ground_plane(const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ(), double offset = 0, double friction = kDefaultFriction,
                          double restitution = 0.0);
  /// A static box of the given half extents (m) at position (m) and orientation, owned by the
  /// adapter and tracked. Invalid id (and last_error()) for bad arguments.
  BodyId add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Vector3d& position,
                        const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity(), double friction = kDefaultFriction,
                        double restitution = 0.0);
  /// Friction and restitution of a geom with no tracked body (e.g. the user's static ground).
  void set_material(dGeomID geom, double friction, double restitution);

  /// The ODE body of a tracked id, nullptr for an invalid or stale one or a static helper.
  dBodyID body(BodyId id) const;
  /// The geom of a static helper (add_ground_plane, add_static_box), nullptr for any other id.
  dGeomID geom(BodyId id) const;
  /// Tracked bodies and static helpers.
  std::size_t body_count() const;
  dWorldID world() const;
  dSpaceID space() const;
  dJointGroupID contact_group() const;

  struct Impl;  // ode_world.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracture::ode
