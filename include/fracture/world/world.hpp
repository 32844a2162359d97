#pragma once
// World: the only thing the fracture core knows about a physics engine (SPEC §8). An adapter
// (fracture::bullet::BulletWorld, fracture::ode::OdeWorld, or your own) implements it on a
// real engine; FractureSystem drives the pipeline through it between engine steps.
//
// Writing an adapter for another engine needs this header alone (docs/engine_contract.md is the
// checklist the conformance suite holds it to; fracture/world/adapter_kit/ has the ids, the
// description checks and the hull reduction both shipped adapters share):
//  - create_body / destroy_body make and remove dynamic rigid bodies from convex parts and exact
//    mass properties (the centre of mass at the body origin, the body axes the principal axes);
//  - body_state reads a body's pose and velocities;
//  - contact_events returns every contact point that carried an impulse in the steps since the
//    last clear_contact_events(), read AFTER the engine's constraint solver ran (Bullet:
//    btManifoldPoint::getAppliedImpulse(); ODE: dJointFeedback force × step; PhysX: contact
//    report impulses; Jolt: the contact listener's manifold plus the solver's lambdas);
//  - bodies created with the same non-zero sibling_group must not collide with each other while
//    they are still touching or overlapping from their creation (new pieces start in contact;
//    penetration recovery between them would inject energy). A pair of siblings that has come
//    apart (no overlap of their bounding volumes in a step) collides normally from then on.
//
// Units: SI throughout (m, kg, s, N·s, rad/s). Frames: world unless a field says "body frame".
//
// Threading: every member is called from the thread that steps the engine, between steps, never
// from inside the engine's step or its callbacks. An adapter may assume so and needs no locks.
// (FractureSystem's optional worker thread prepares meshes and factorizations only; it never
// touches the World.)

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fracture/world/convex_hull.hpp"

namespace fracture {

/// An opaque handle of a body in a World. Generation 0 is never issued, so a default-constructed
/// id is invalid; a destroyed body's id stays invalid forever (its slot's generation moves on).
struct BodyId {
  std::uint32_t index = 0;
  std::uint32_t generation = 0;
  bool valid() const { return generation != 0; }
  friend bool operator==(BodyId a, BodyId b) { return a.index == b.index && a.generation == b.generation; }
  friend bool operator!=(BodyId a, BodyId b) { return !(a == b); }
  friend bool operator<(BodyId a, BodyId b) { return a.index != b.index ? a.index < b.index : a.generation < b.generation; }
};

/// A body's state as the engine has it.
struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< centre of mass (m)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body frame -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< of the centre of mass (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< (rad/s)
  double mass = std::numeric_limits<double>::infinity();            ///< (kg); infinity: static or kinematic
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();      ///< about the centre of mass, body axes (kg m^2)
  bool asleep = false;  ///< the engine has deactivated the body (it rests; Bullet: !isActive(), true for static bodies; ODE: disabled)
};

/// Kinetic energy of a body (J): m|v|^2/2 + w·I w/2; 0 for static or kinematic bodies.
inline double kinetic_energy(const BodyState& s) {
  if (!(s.mass < std::numeric_limits<double>::infinity())) return 0;
  const Eigen::Vector3d w = s.orientation.conjugate() * s.angular_velocity;  // body frame
  return 0.5 * s.mass * s.linear_velocity.squaredNorm() + 0.5 * w.dot(s.principal_inertia.cwiseProduct(w));
}

/// What create_body makes: a dynamic rigid body.
struct RigidBodyDesc {
  /// Convex parts, each a point cloud in the body frame (m). The adapter wraps each in a convex
  /// hull (it may reduce the points) and shrinks it by the engine's collision margin, so the
  /// collision surface is the hull itself.
  std::vector<std::vector<Eigen::Vector3d>> parts;
  /// Ready hulls, body frame, each shrunk by World::collision_margin() (see convex_hull.hpp): the
  /// adapter builds one engine shape per hull as given, without computing a hull (it may refuse a
  /// hull with clockwise or zero-area faces or an open surface). When both are given the body has
  /// all of them.
  std::vector<ConvexHull> hulls;
  double mass = 0;                                                  ///< (kg) > 0
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();      ///< about the centre of mass, body axes (kg m^2), each > 0
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< of the centre of mass (m)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body frame -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< (m/s)
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< (rad/s)
  double friction = 0.5;                                            ///< Coulomb coefficient (dimensionless)
  double restitution = 0.0;                                         ///< (dimensionless)
  std::uint64_t sibling_group = 0;                                  ///< non-zero: see the header comment (pieces of one fracture share one)
  /// Small debris never collides with other small debris (it still collides with everything
  /// else): the engine's cost of a heap of crumbs is then that of the crumbs alone.
  bool small_debris = false;
  /// How the adapter's messages (last_error) name this body, e.g. "vase, piece 3"; empty: "unnamed
  /// body". Not used otherwise.
  std::string name;
};

/// One contact point that carried an impulse during the steps since the last clear.
struct ContactEvent {
  BodyId a, b;                                        ///< the two bodies; invalid for a body the adapter does not track (e.g. a user's static ground)
  double inverse_mass_a = 0;                          ///< (1/kg); 0: static, kinematic or infinitely heavy
  double inverse_mass_b = 0;                          ///< (1/kg)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< (m), on a's surface
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   ///< unit, from b towards a
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  ///< received by a (normal and friction) in one step (N·s); b receives -impulse
  int step = 0;                                       ///< which engine (sub)step since the last clear, from 0
};

/// A view of the contact events, valid until the next step or clear.
struct ContactEvents {
  const ContactEvent* data = nullptr;
  std::size_t size = 0;
  const ContactEvent* begin() const { return data; }
  const ContactEvent* end() const { return data + size; }
};

/// The engine interface. See the header comment for the contract.
class World {
 public:
  virtual ~World() = default;

  /// Creates a dynamic rigid body; an invalid id when the description is unusable (no parts and
  /// no hulls, mass or inertia not positive and finite; see adapter_kit/check_body_desc.hpp),
  /// with last_error() saying why.
  virtual BodyId create_body(const RigidBodyDesc& desc) = 0;
  /// Removes a body the adapter created; ignores invalid or stale ids.
  virtual void destroy_body(BodyId id) = 0;
  /// Removes `remove` (when valid) and creates count bodies in one call; out[i] receives the id of
  /// descs[i] (invalid when refused). Adapters use the engine's batch path where it has one
  /// (neither Bullet 3.24 nor ODE 0.16 has one: both adapters loop after one removal); the default
  /// destroys, then creates one by one.
  virtual void create_bodies(const RigidBodyDesc* descs, std::size_t count, BodyId remove, BodyId* out) {
    destroy_body(remove);
    for (std::size_t i = 0; i < count; ++i) out[i] = create_body(descs[i]);
  }
  /// The margin (m) ready hulls (RigidBodyDesc::hulls) must be shrunk by: the engine's collision
  /// margin for new bodies (Bullet's), 0 for engines without one (ODE).
  virtual double collision_margin() const { return 0; }
  /// The state of a tracked body, nullopt for an invalid or stale id.
  virtual std::optional<BodyState> body_state(BodyId id) const = 0;
  /// Contact points with a non-zero impulse since the last clear_contact_events().
  virtual ContactEvents contact_events() const = 0;
  virtual void clear_contact_events() = 0;
  /// The engine's gravity (m/s^2).
  virtual Eigen::Vector3d gravity() const = 0;
  /// The length of one engine (sub)step (s): the last one taken, or the configured one before any.
  virtual double step_size() const = 0;
  /// Why the adapter's most recent refusal happened (any call that refused its input: an invalid
  /// id, nothing done), naming the call, the body and the problem, e.g. "create_body('vase, piece
  /// 3'): mass -1 kg is not positive and finite"; "" while nothing has been refused. A later
  /// success does not clear it. The default (an adapter without messages) is always "".
  virtual const std::string& last_error() const {
    static const std::string none;
    return none;
  }
};

}  // namespace fracture
