#pragma once
// make_impact_load: nodal forces of an impact from the engine's contact impulses (SPEC §1) and
// the boundary condition that goes with them (SPEC §2): inertia relief (default) or the
// thesis' fixed nodes outside a radius; the force shared among simultaneous contacts by the
// body's stiffness (default) or as the engine split it.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <new>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/detail/contact_patch.hpp"
#include "fracture/fem/detail/stiffness_share.hpp"
#include "fracture/fem/impact_types.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/result.hpp"

namespace fracture {

namespace detail {

inline Status check_impact_input(const ImpactInput& input, const ImpactLoadSettings& settings) {
  if (input.contacts.empty()) return Status(ErrorCode::InvalidArgument, "impact: no contacts");
  for (size_t i = 0; i < input.contacts.size(); ++i) {
    const Contact& c = input.contacts[i];
    const char* bad = !c.point.allFinite() ? "point" : !c.normal.allFinite() ? "normal" : !c.impulse.allFinite() ? "impulse" : nullptr;
    if (bad)
      return Status(ErrorCode::NonFiniteValue,
                    "impact: the " + std::string(bad) + " of contact " + std::to_string(i) + " is not finite (NaN or Inf)");
  }
  if (!input.body_velocity.allFinite() || !input.body_angular_velocity.allFinite())
    return Status(ErrorCode::NonFiniteValue, "impact: the body velocity is not finite");
  if (!(input.other_mass > 0) || std::isnan(input.other_mass))
    return Status(ErrorCode::InvalidArgument, "impact: other_mass must be > 0 (kg) or infinity");
  if (!(input.other_radius > 0) || std::isnan(input.other_radius))
    return Status(ErrorCode::InvalidArgument, "impact: other_radius must be > 0 (m) or infinity");
  if (!std::isfinite(input.contact_time) || input.contact_time < 0)
    return Status(ErrorCode::InvalidArgument, "impact: contact_time must be finite and >= 0 (s; 0 = Hertz)");
  if (!std::isfinite(input.patch_radius) || input.patch_radius < 0)
    return Status(ErrorCode::InvalidArgument, "impact: patch_radius must be finite and >= 0 (m; 0 = Hertz)");
  if (!(settings.min_patch_edges >= 0) || !std::isfinite(settings.min_patch_edges))
    return Status(ErrorCode::InvalidArgument, "impact: min_patch_edges must be finite and >= 0");
  if (!(settings.min_patch_radius >= 0) || !std::isfinite(settings.min_patch_radius))
    return Status(ErrorCode::InvalidArgument, "impact: min_patch_radius must be finite and >= 0 (m)");
  if (settings.max_regions < 1) return Status(ErrorCode::InvalidArgument, "impact: max_regions must be >= 1");
  if (settings.boundary == BoundaryCondition::LocalRadius && !(settings.local_radius > 0 && std::isfinite(settings.local_radius)))
    return Status(ErrorCode::InvalidArgument, "impact: LocalRadius needs a finite local_radius > 0 (m)");
  if (input.other_material)
    if (Status s = validate_material(*input.other_material, "other body's material"); !s) return s;
  double total_impulse = 0;
  for (const Contact& c : input.contacts) total_impulse += c.impulse.norm();
  if (!(total_impulse > 0)) return Status(ErrorCode::InvalidArgument, "impact: every contact impulse is zero");
  return {};
}

// The patch of one contact (or region) whose Hertz contact is `patch`: Point's nearest node, or
// the Hertzian patch of radius input.patch_radius or the Hertz radius of `normal_force`.
template <class Scalar>
Result<PatchWeights> contact_patch_weights(const PreparedBody<Scalar>& body, const ImpactInput& input, const ImpactLoadSettings& settings,
                                           const SurfacePoint& at, double normal_force, double extent, ContactPatch& patch) {
  if (settings.distribution == LoadDistribution::Point) {
    patch.patch_radius = 0;
    patch.nodes = 1;
    return nearest_node_patch(body, at.point);
  }
  const double hertz = hertz_contact_radius(normal_force, patch.effective_radius, patch.effective_modulus);
  // A region of several touching points is covered whole (its extent, plus a tenth).
  return hertz_patch_weights(body, at, std::max({input.patch_radius > 0 ? input.patch_radius : hertz, 1.1 * extent, settings.min_patch_radius}),
                             settings.min_patch_edges * at.edge, patch);
}

// ContactShare::Engine: each contact's impulse J_k / t_c on its own patch.
template <class Scalar>
Status add_engine_contacts(const PreparedBody<Scalar>& body, const ImpactInput& input, const ImpactLoadSettings& settings, const HertzInputs& h,
                           ForceRows& f, std::vector<ContactPatch>& patches) {
  for (const Contact& contact : input.contacts) {
    // A contact that transmitted nothing (an engine reports the joints of a whole manifold,
    // some of them separating) loads nothing; another contact carries the impulse (checked).
    if (!(contact.impulse.squaredNorm() > 0)) continue;
    Result<SurfacePoint> at = project_onto_surface(body, contact.point, contact.normal);
    if (!at) return at.error();
    Result<ContactPatch> patch = hertz_contact(body, input, h, at.value(), contact.impulse);
    if (!patch) return patch.error();
    Result<PatchWeights> weights = contact_patch_weights(body, input, settings, at.value(), normal_force_of(patch.value()), 0.0, patch.value());
    if (!weights) return weights.error();
    weights->add(body, patch->force, f);
    patches.push_back(patch.value());
  }
  return {};
}

// The points that take part in the impact: those within delta = v t_c + a tenth of a surface
// edge (the distance the body approaches during the contact, from the Hertz contact at the
// foremost point, plus the mesh's tolerance) of the foremost one along the mean normal n. A flat
// counterpart (input.flat_counterpart; by default static geometry: a floor, a wall): every surface
// node that close to its plane touches it, whether the engine reported it or not (engines report
// a few points of a manifold, each its own). Otherwise only where the engine said: a point
// farther back was touched later in the engine's steps (the body rolling onto it), not in this
// impact.
template <class Scalar>
Result<std::vector<SurfacePoint>> touching_points(const PreparedBody<Scalar>& body, const ImpactInput& input, const HertzInputs& h,
                                                  const std::vector<SurfacePoint>& touched, const Eigen::Vector3d& n, const Eigen::Vector3d& J) {
  const bool flat = input.flat_counterpart.value_or(std::isinf(input.other_mass));
  SurfacePoint foremost = touched.front();
  for (const SurfacePoint& t : touched)
    if (t.point.dot(n) < foremost.point.dot(n)) foremost = t;
  if (flat)
    for (const int i : body.boundary.nodes)
      if (rest_node(body, i).dot(n) < foremost.point.dot(n)) {
        Result<SurfacePoint> at = project_onto_surface(body, rest_node(body, i), n);
        if (!at) return at.error();
        foremost = at.value();
      }
  Result<ContactPatch> first = hertz_contact(body, input, h, foremost, J);
  if (!first) return first.error();
  const double delta = first->approach_speed * first->contact_time + 0.1 * foremost.edge;
  std::vector<SurfacePoint> points;
  if (flat) {
    for (const int i : body.boundary.nodes)
      if ((rest_node(body, i) - foremost.point).dot(n) <= delta) {
        Result<SurfacePoint> at = project_onto_surface(body, rest_node(body, i), n);
        if (!at) return at.error();
        points.push_back(at.value());
      }
  } else {
    for (const SurfacePoint& t : touched)
      if ((t.point - foremost.point).dot(n) <= delta) points.push_back(t);
  }
  return points;
}

// The impulse of the impact as the engines agree on it. Normal: the impulse that stops the
// approach, M* v_n (the compression phase of a Hertz impact, where the stress peaks; restitution
// only unloads), with M* the reduced mass at the contact's centre p along n and v_n the approach
// speed there (the engine's impulse also holds a body's restitution and an engine's soft
// contacts, which spread or add to it). Tangential: the engine's, limited to what stops the
// contact's slip (Coulomb friction under an impulse can at most bring the sliding to rest;
// Stronge, "Impact Mechanics", 2000, ch. 5): engines add their own as a body pivots within a
// step (Bullet: a sixth of the normal impulse in a straight drop, where there is no slip to
// stop). Where no approach is given, the engine's impulse as it is.
inline Eigen::Vector3d impact_impulse(const ImpactInput& input, const HertzInputs& h, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                      const Eigen::Vector3d& J) {
  const Eigen::Vector3d r = p - h.center;
  auto effective_mass = [&](const Eigen::Vector3d& dir) {
    const Eigen::Vector3d rd = r.cross(dir);
    return reduced_mass(1 / (1 / h.body_mass + rd.dot(h.inertia_inverse * rd)), input.other_mass);
  };
  const Eigen::Vector3d v = input.body_velocity + input.body_angular_velocity.cross(r);
  const double approach = -v.dot(n);
  if (!(approach > 0)) return J;  // no approach given: the engine's impulse as it is
  const Eigen::Vector3d slip = v - v.dot(n) * n;
  const Eigen::Vector3d Jt = J - J.dot(n) * n;
  const double limit = slip.squaredNorm() > 0 ? effective_mass(slip.normalized()) * slip.norm() : 0.0;
  const double jt = Jt.norm();
  return effective_mass(n) * approach * n + (jt > limit ? Jt * (limit / jt) : Jt);
}

// ContactShare::Stiffness: regions, one Hertz contact time, the share (see make_impact_load).
template <class Scalar>
Status add_stiffness_contacts(const PreparedBody<Scalar>& body, const ImpactInput& input, const ImpactLoadSettings& settings, const HertzInputs& h,
                              ForceRows& f, ImpactLoad<Scalar>& out) {
  std::vector<SurfacePoint> touched;
  Eigen::Vector3d J = Eigen::Vector3d::Zero(), normal_sum = Eigen::Vector3d::Zero();
  for (const Contact& contact : input.contacts) {
    J += contact.impulse;
    if (!(contact.impulse.squaredNorm() > 0)) continue;  // not touching
    Result<SurfacePoint> at = project_onto_surface(body, contact.point, contact.normal);
    if (!at) return at.error();
    touched.push_back(at.value());
    normal_sum += at->normal;
  }
  if (!(J.squaredNorm() > 0)) return Status(ErrorCode::InvalidArgument, "impact: the contact impulses cancel (zero total impulse)");
  const Eigen::Vector3d n = normal_sum.squaredNorm() > 0 ? Eigen::Vector3d(normal_sum.normalized()) : touched.front().normal;
  Result<std::vector<SurfacePoint>> points = touching_points(body, input, h, touched, n, J);
  if (!points) return points.error();
  std::vector<double> radii;
  for (const SurfacePoint& t : points.value())
    radii.push_back(std::max({settings.min_patch_edges * t.edge, t.edge, input.patch_radius}));  // min_patch_radius: not here, it would merge regions
  Result<std::vector<ContactRegion>> regions = contact_regions(body, points.value(), radii, settings.max_regions);
  if (!regions) return regions.error();

  // One Hertz contact for the whole impact, at the least-rotation point with the mean normal
  // (the curvature of the region nearest to it), with the impulse the engines agree on there.
  Eigen::Vector3d p = least_rotation_point(regions.value(), h.center, n, h.inertia_inverse);
  J = impact_impulse(input, h, p, n, J);
  p = least_rotation_point(regions.value(), h.center, J, h.inertia_inverse);
  SurfacePoint at = regions->front().at;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const ContactRegion& r : regions.value()) {
    normal += r.at.normal;
    if ((r.at.point - p).squaredNorm() < (at.point - p).squaredNorm()) at = r.at;
  }
  at.point = p;
  if (normal.squaredNorm() > 0) at.normal = normal.normalized();
  Result<ContactPatch> hertz = hertz_contact(body, input, h, at, J);
  if (!hertz) return hertz.error();
  const Eigen::Vector3d F = hertz->force;
  const double share_of_force = normal_force_of(hertz.value()) / static_cast<double>(regions->size());

  std::vector<PatchWeights> weights;
  std::vector<ContactPatch> patches;
  for (std::size_t j = 0; j < regions->size(); ++j) {
    const SurfacePoint& q = regions.value()[j].at;
    Result<ContactPatch> patch = hertz_contact(body, input, h, q, J);  // its curvature; force and time set below
    if (!patch) return patch.error();
    patch->contact_time = hertz->contact_time;
    patch->approach_speed = hertz->approach_speed;
    patch->speed_from_impulse = hertz->speed_from_impulse;
    patch->hertz_radius = hertz_contact_radius(share_of_force, patch->effective_radius, h.effective_modulus);
    patch->contacts = regions.value()[j].members;
    Result<PatchWeights> w = contact_patch_weights(body, input, settings, q, share_of_force, regions.value()[j].extent, patch.value());
    if (!w) return w.error();
    weights.push_back(std::move(w.value()));
    patches.push_back(patch.value());
  }
  Result<StiffnessShare> share = share_by_stiffness(body, weights, regions.value(), F);
  if (!share) return share.error();
  f += share->inertial;
  for (std::size_t j = 0; j < patches.size(); ++j) {
    if (!(share->forces[j].squaredNorm() > 0)) continue;  // dropped: pulled on
    patches[j].force = share->forces[j];
    weights[j].add(body, share->forces[j], f);
    out.patches.push_back(patches[j]);
  }
  out.action_point = share->action_point;
  out.share_solves = share->solves;
  out.tensile_regions = share->tensile_regions;
  out.applied_force = F;
  out.applied_moment = share->moment;
  out.rigid_acceleration = F / h.body_mass;
  out.angular_acceleration = h.inertia_inverse * share->moment;
  return {};
}

// LocalRadius: the nodes farther than local_radius from every contact patch.
template <class Scalar>
Status fix_far_nodes(const PreparedBody<Scalar>& body, const ImpactLoadSettings& settings, ImpactLoad<Scalar>& out) {
  const int N = body.mesh.num_nodes();
  for (int i = 0; i < N; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const ContactPatch& pt : out.patches) nearest = std::min(nearest, (rest_node(body, i) - pt.point).norm());
    if (nearest > settings.local_radius) out.load.fixed_nodes.push_back(i);
  }
  const auto& fixed = out.load.fixed_nodes;
  bool spread = false;
  if (fixed.size() >= 3) {
    const Eigen::Vector3d x0 = rest_node(body, fixed[0]);
    int far = fixed[0];
    for (const int i : fixed)
      if ((rest_node(body, i) - x0).squaredNorm() > (rest_node(body, far) - x0).squaredNorm()) far = i;
    const Eigen::Vector3d e = rest_node(body, far) - x0;
    for (const int i : fixed)
      if (e.cross(rest_node(body, i) - x0).norm() > 1e-9 * e.squaredNorm()) {
        spread = true;
        break;
      }
  }
  if (!spread)
    return Status(ErrorCode::InvalidArgument, "impact: LocalRadius with r_coll = " + std::to_string(settings.local_radius) + " m leaves " +
                                                  std::to_string(fixed.size()) +
                                                  " node(s) fixed; at least three non-collinear fixed nodes are needed (use a smaller radius)");
  return {};
}

// Sum and moment about the centre of mass of nodal forces.
template <class Scalar>
std::pair<Eigen::Vector3d, Eigen::Vector3d> net_force_and_moment(const PreparedBody<Scalar>& body, const ForceRows& f) {
  const Eigen::Vector3d c = body.mass.center.template cast<double>();
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  for (int i = 0; i < f.rows(); ++i) {
    const Eigen::Vector3d fi = f.row(i).transpose();
    F += fi;
    M += (rest_node(body, i) - c).cross(fi);
  }
  return {F, M};
}

}  // namespace detail

/// The nodal load of `input` on `body`.
///
/// ContactShare::Stiffness (the default with InertiaRelief; SPEC §1): the contacts with an impulse
/// are projected onto the surface and grouped into regions (points within each other's patch
/// radius, the closest regions merged down to max_regions). The engine's total impulse J acts on
/// the line through the point p of the regions' hull that turns the body least
/// (detail::least_rotation_point: Moreau's kinetic-energy projection with J given), with one
/// Hertz contact time at p (below, with the mean normal, the curvature of the nearest region and
/// J); F = J / t_c, M = (p - c) × F. The body carries its d'Alembert loads of F and M, and each
/// region a Hertzian patch (radius from F over the number of regions) whose force F_j is its
/// share by the body's stiffness: the F_j that move every patch (its weighted mean displacement)
/// as one rigid counterpart would, with sum F_j = F and their moment M (a region pulled on is
/// dropped; detail::share_by_stiffness: 3 solves per region, none for one region). So the share
/// among simultaneous contacts comes from the body, not from the engine's indeterminate split.
///
/// ContactShare::Engine, and always with LocalRadius: per contact k (SPEC §1): the point is projected onto the nearest surface point p_k (face f);
/// the normal n (into the body) is the given one or minus the face normal. Force F_k = J_k / t_c
/// with the Hertz contact time t_c = 2.868 (M*^2 / (E*^2 R* v))^(1/5) (Johnson 1985, §11.4) unless
/// input.contact_time is set. There
///  - M* is the reduced mass of the other body and this body's effective mass at p_k along n,
///    (1/m + (r × n)·I^-1 (r × n))^-1 with r = p_k - c (a body struck off-centre also rotates);
///  - E* = ((1-nu^2)/E + (1-nu_o^2)/E_o)^-1, the other body rigid when no material is given;
///  - R* = (1/R_body + 1/R_other)^-1 with R_body estimated from the surface: the area-weighted mean
///    curvature angle(n_f, n_0) / d over the one-ring of the contact face (the boundary faces f
///    sharing a node with it; n_0 its normal, d the tangential distance between the centroids,
///    concave bending counted negative), inverted and clamped to [h, size/2] (h the longest edge of
///    the contact face); a flat or concave surface gives size/2 (half the bounding-box diagonal): the
///    documented stand-in for "flat-ish" where Hertz theory has no radius of its own. A sharp edge
///    next to the contact face reads as a small radius (about h);
///  - v = -(v_body + w × r)·n, or, when that is not positive (no velocity given), |J·n| / M*: the
///    speed that a perfectly inelastic impact with this impulse would have stopped.
/// HertzPatch spreads F_k over the surface nodes i on p_k's side (node normal · face normal > 0)
/// within the patch radius a (the Hertz radius (3 |F_n| R*/(4 E*))^(1/3), Johnson ch. 4, or
/// input.patch_radius), raised to at least min_patch_radius and min_patch_edges × h and until three nodes lie strictly
/// inside (a = 1.25 × the third-nearest node distance): weights w_i = A_i sqrt(1 - r_i^2/a^2),
/// A_i the nodal surface area. Force and moment are then kept exactly: f_i = w_i F/W +
/// w_i (lambda + mu × r_i), r_i = X_i - p_k, with (lambda, mu) the smallest weighted correction that
/// makes sum f_i = F_k and sum r_i × f_i = 0 (a 3×3 solve with the patch's weighted inertia; it
/// exists when the patch nodes are not collinear). Point puts F_k on the nearest surface node.
///
/// InertiaRelief (SPEC §2) adds the d'Alembert loads of the rigid acceleration a = F/m,
/// alpha = I^-1 M (M about the centre of mass c): -rho ∫ N_i (a + alpha × (X - c)) dV, integrated
/// with the consistent mass matrix of each tet. Its net force is m a and its net moment I alpha
/// exactly (the exact inertia I of the tets; lumped masses would need the lumped inertia), so the
/// load is self-equilibrated to rounding (net_force_rel, net_moment_rel) and the body's 3-2-1
/// support carries no reaction. LocalRadius fixes the nodes farther than local_radius from every
/// contact (no inertial loads; contact forces that land on fixed nodes go straight into the
/// support); this makes the matrix impact-dependent: solve_impact factors it for this impact.
///
/// Errors: InvalidArgument for no contacts, a zero total impulse, bad settings (local_radius <= 0
/// for LocalRadius, negative times or radii), fewer than three non-collinear fixed nodes for
/// LocalRadius, or an invalid other material; NonFiniteValue for NaN/Inf inputs.
template <class Scalar>
Result<ImpactLoad<Scalar>> make_impact_load(const PreparedBody<Scalar>& body, const ImpactInput& input, const ImpactLoadSettings& settings = {}) {
  try {
    if (Status s = detail::check_impact_input(input, settings); !s) return s.error();
    detail::HertzInputs h;
    h.body_mass = static_cast<double>(body.mass.mass);
    h.center = body.mass.center.template cast<double>();
    h.inertia_inverse = body.mass.inertia.template cast<double>().inverse();
    h.effective_modulus =
        hertz_effective_modulus(body.material.youngs_modulus, body.material.poisson_ratio,
                                input.other_material ? input.other_material->youngs_modulus : std::numeric_limits<double>::infinity(),
                                input.other_material ? input.other_material->poisson_ratio : 0.0);
    ImpactLoad<Scalar> out;
    out.boundary = settings.boundary;
    out.share = settings.boundary == BoundaryCondition::LocalRadius ? ContactShare::Engine : settings.share;
    detail::ForceRows f = detail::ForceRows::Zero(body.mesh.num_nodes(), 3);
    if (out.share == ContactShare::Stiffness) {
      if (Status s = detail::add_stiffness_contacts(body, input, settings, h, f, out); !s) return s.error();
    } else {
      if (Status s = detail::add_engine_contacts(body, input, settings, h, f, out.patches); !s) return s.error();
      std::tie(out.applied_force, out.applied_moment) = detail::net_force_and_moment(body, f);
      if (settings.boundary == BoundaryCondition::InertiaRelief) {
        out.rigid_acceleration = out.applied_force / h.body_mass;
        out.angular_acceleration = h.inertia_inverse * out.applied_moment;
        detail::add_inertia_relief(body, out.rigid_acceleration, out.angular_acceleration, f);
      } else if (Status s = detail::fix_far_nodes(body, settings, out); !s) {
        return s.error();
      }
    }
    double force_scale = 0;
    for (const ContactPatch& p : out.patches) force_scale += p.force.norm();
    const auto [Fnet, Mnet] = detail::net_force_and_moment(body, f);
    out.net_force_rel = Fnet.norm() / force_scale;
    out.net_moment_rel = Mnet.norm() / (force_scale * static_cast<double>(body.size));
    out.load.forces = f.template cast<Scalar>();
    return out;
  } catch (const std::bad_alloc&) {
    return Error{ErrorCode::InternalError, "make_impact_load: out of memory"};
  } catch (const std::exception& e) {
    return Error{ErrorCode::InternalError, std::string("make_impact_load: ") + e.what()};
  }
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<ImpactLoad<double>> make_impact_load<double>(const PreparedBody<double>&, const ImpactInput&,
                                                                                 const ImpactLoadSettings&);
}  // namespace fracture
#endif
