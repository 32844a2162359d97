#pragma once
// The inputs and outputs of make_impact_load (SPEC §1-§2): contacts as an engine reports them,
// the settings of the load rule, and the nodal load with the record of how it was formed.

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// One contact point of an impact, in the body's rest frame (an engine adapter transforms the
/// world-frame contact into body coordinates).
struct Contact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< contact point (m); projected onto the nearest surface point
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   ///< unit normal into this body; zero: minus the surface normal at the projected point
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  ///< impulse received by this body (N·s)
};

/// An impact on a body, as an engine reports it.
struct ImpactInput {
  std::vector<Contact> contacts;  ///< at least one, with a non-zero impulse in total
  /// Velocity of the body's centre of mass relative to the other body just before the impact (m/s),
  /// body frame. Zero (or separating): the approach speed is estimated from the impulse (see make_impact_load).
  Eigen::Vector3d body_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_angular_velocity = Eigen::Vector3d::Zero();  ///< (rad/s) before the impact, body frame
  double other_mass = std::numeric_limits<double>::infinity();      ///< (kg); infinity: static ground
  std::optional<Material> other_material;                           ///< the other body's E and nu; nullopt: rigid
  double other_radius = std::numeric_limits<double>::infinity();    ///< other surface's radius of curvature at the contact (m); infinity: flat
  double contact_time = 0;                                          ///< (s) > 0: used instead of the Hertz contact time
  double patch_radius = 0;  ///< (m) > 0: used instead of the Hertz radius (still never smaller than about one surface triangle)
  /// ContactShare::Stiffness: is the counterpart's surface a plane larger than the body (a floor, a
  /// wall)? Then every surface node within the approach distance of it touches it, reported or
  /// not; else only the reported points touch (a ball, a corner, another body). Unset: flat when
  /// other_mass is infinite (static geometry).
  std::optional<bool> flat_counterpart;
};

/// How the supports of the quasi-static problem are chosen.
enum class BoundaryCondition {
  InertiaRelief,  ///< free body: d'Alembert loads of the rigid acceleration, body's 3-2-1 support (default)
  LocalRadius,    ///< the thesis: nodes farther than local_radius from every contact are fixed
};

/// How each contact force reaches the mesh.
enum class LoadDistribution {
  HertzPatch,  ///< spread over the surface nodes of the contact patch, Hertzian profile (default)
  Point,       ///< all on the nearest surface node: the naive point load (its energy grows without bound under refinement)
};

/// How an impact's force is shared among its contact points.
enum class ContactShare {
  /// By the body's own stiffness (default): the engine's total impulse, on the line of action
  /// through the contact region that turns the body least, shared among the contact regions so
  /// that they move as one rigid counterpart would (see make_impact_load). The engine's split of
  /// the impulse among its contact points (statically indeterminate) is not used.
  Stiffness,
  Engine,  ///< as the engine split it: each contact point's own impulse (the thesis; always with LocalRadius)
};

/// "stiffness" or "engine".
inline const char* to_string(ContactShare share) { return share == ContactShare::Stiffness ? "stiffness" : "engine"; }

/// Parses "stiffness" or "engine".
inline Result<ContactShare> contact_share_by_name(const std::string& name) {
  if (name == "stiffness") return ContactShare::Stiffness;
  if (name == "engine") return ContactShare::Engine;
  return Error{ErrorCode::InvalidArgument, "unknown contact share '" + name + "' (known: stiffness, engine)"};
}

/// Settings of make_impact_load.
struct ImpactLoadSettings {
  BoundaryCondition boundary = BoundaryCondition::InertiaRelief;
  ContactShare share = ContactShare::Stiffness;
  int max_regions = 8;      ///< Stiffness: contact regions at most (the closest ones merge); each costs three solves
  double local_radius = 0;  ///< r_coll (m) for LocalRadius: nodes farther than this from all contacts are fixed
  LoadDistribution distribution = LoadDistribution::HertzPatch;
  /// The patch radius is at least this many times the longest edge of the contact triangle, and
  /// always reaches at least three surface nodes.
  double min_patch_edges = 1.0;
  /// (m) and never smaller than this: break_body puts the material length (Material::length)
  /// here, so a contact is not sharper than the material resolves.
  double min_patch_radius = 0;
};

/// Forces and supports of one quasi-static solve.
template <class Scalar = double>
struct NodalLoad {
  NodalMatrix<Scalar> forces;               ///< #N by 3 external nodal forces (N), body frame
  std::vector<int> fixed_nodes;             ///< empty: the body's 3-2-1 support; else every component of these nodes is prescribed
  NodalMatrix<Scalar> fixed_displacements;  ///< #fixed by 3 prescribed displacements (m); empty: zero
};

/// What became of one contact (ContactShare::Engine) or of one contact region (Stiffness).
struct ContactPatch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< the contact point projected onto the surface (m)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit normal into the body
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< J / t_c (N)
  double projection_distance = 0;                    ///< distance from the given point to the surface (m)
  double approach_speed = 0;                         ///< normal approach speed used for t_c (m/s)
  bool speed_from_impulse = false;                   ///< the speed was estimated as |J_n| / M* (|J| / M* when J_n = 0): no approaching velocity given
  double effective_mass = 0;                         ///< M*: the reduced mass at the contact point along the normal (kg)
  double effective_modulus = 0;                      ///< E* (Pa)
  double radius_of_curvature = 0;                    ///< the body's estimated local radius at the contact (m)
  double effective_radius = 0;                       ///< R* (m)
  double contact_time = 0;                           ///< t_c (s): Hertz, or as given
  double hertz_radius = 0;                           ///< a = (3 F R* / 4 E*)^(1/3) (m)
  double patch_radius = 0;                           ///< radius actually used (m)
  bool patch_clamped = false;                        ///< the radius was raised to reach about one triangle (>= 3 nodes)
  int nodes = 0;                                     ///< surface nodes that carry the force
  int contacts = 1;                                  ///< input contacts in this region (Stiffness)
};

/// The load of an impact and how it was formed.
template <class Scalar = double>
struct ImpactLoad {
  NodalLoad<Scalar> load;
  BoundaryCondition boundary = BoundaryCondition::InertiaRelief;
  std::vector<ContactPatch> patches;
  Eigen::Vector3d applied_force = Eigen::Vector3d::Zero();         ///< sum of the contact forces (N)
  Eigen::Vector3d applied_moment = Eigen::Vector3d::Zero();        ///< their moment about the centre of mass (N·m)
  Eigen::Vector3d rigid_acceleration = Eigen::Vector3d::Zero();    ///< a = F / m (m/s^2), InertiaRelief
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  ///< alpha = I^-1 M (rad/s^2), InertiaRelief
  ContactShare share = ContactShare::Stiffness;                    ///< the rule used (Engine with LocalRadius)
  Eigen::Vector3d action_point = Eigen::Vector3d::Zero();          ///< Stiffness: where the total force's line of action meets the contact region (m)
  int share_solves = 0;                                            ///< Stiffness: solves with the body's factorization spent on the share
  int tensile_regions = 0;                                         ///< Stiffness: regions dropped because the share pulled on them
  double net_force_rel = 0;                                        ///< |sum f_i| / sum_k |F_k| of the final load
  double net_moment_rel = 0;                                       ///< |sum (X_i - c) × f_i| / (sum_k |F_k| · body size)
};

}  // namespace fracture
