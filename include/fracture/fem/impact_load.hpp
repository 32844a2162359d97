#pragma once
// make_impact_load: nodal forces of an impact from the engine's contact impulses (SPEC §1) and
// the boundary condition that goes with them (SPEC §2): inertia relief (default) or the
// thesis' fixed nodes outside a radius.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/elastic_forces.hpp"
#include "fracture/fem/hertz_contact.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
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
  std::optional<Material> other_material;  ///< the other body's E and nu; nullopt: rigid
  double other_radius = std::numeric_limits<double>::infinity();    ///< other surface's radius of curvature at the contact (m); infinity: flat
  double contact_time = 0;  ///< (s) > 0: used instead of the Hertz contact time
  double patch_radius = 0;  ///< (m) > 0: used instead of the Hertz radius (still never smaller than about one surface triangle)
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

/// Settings of make_impact_load.
struct ImpactLoadSettings {
  BoundaryCondition boundary = BoundaryCondition::InertiaRelief;
  double local_radius = 0;  ///< r_coll (m) for LocalRadius: nodes farther than this from all contacts are fixed
  LoadDistribution distribution = LoadDistribution::HertzPatch;
  /// The patch radius is at least this many times the longest edge of the contact triangle, and
  /// always reaches at least three surface nodes.
  double min_patch_edges = 1.0;
};

/// Forces and supports of one quasi-static solve.
template <class Scalar = double>
struct NodalLoad {
  NodalMatrix<Scalar> forces;             ///< #N by 3 external nodal forces (N), body frame
  std::vector<int> fixed_nodes;           ///< empty: the body's 3-2-1 support; else every component of these nodes is prescribed
  NodalMatrix<Scalar> fixed_displacements;  ///< #fixed by 3 prescribed displacements (m); empty: zero
};

/// What became of one contact.
struct ContactPatch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< the contact point projected onto the surface (m)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit normal into the body
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< J / t_c (N)
  double projection_distance = 0;  ///< distance from the given point to the surface (m)
  double approach_speed = 0;       ///< normal approach speed used for t_c (m/s)
  bool speed_from_impulse = false; ///< the speed was estimated as |J_n| / M* (|J| / M* when J_n = 0): no approaching velocity given
  double effective_mass = 0;       ///< M*: the reduced mass at the contact point along the normal (kg)
  double effective_modulus = 0;    ///< E* (Pa)
  double radius_of_curvature = 0;  ///< the body's estimated local radius at the contact (m)
  double effective_radius = 0;     ///< R* (m)
  double contact_time = 0;         ///< t_c (s): Hertz, or as given
  double hertz_radius = 0;         ///< a = (3 F R* / 4 E*)^(1/3) (m)
  double patch_radius = 0;         ///< radius actually used (m)
  bool patch_clamped = false;      ///< the radius was raised to reach about one triangle (>= 3 nodes)
  int nodes = 0;                   ///< surface nodes that carry the force
};

/// The load of an impact and how it was formed.
template <class Scalar = double>
struct ImpactLoad {
  NodalLoad<Scalar> load;
  BoundaryCondition boundary = BoundaryCondition::InertiaRelief;
  std::vector<ContactPatch> patches;
  Eigen::Vector3d applied_force = Eigen::Vector3d::Zero();        ///< sum of the contact forces (N)
  Eigen::Vector3d applied_moment = Eigen::Vector3d::Zero();       ///< their moment about the centre of mass (N·m)
  Eigen::Vector3d rigid_acceleration = Eigen::Vector3d::Zero();   ///< a = F / m (m/s^2), InertiaRelief
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero(); ///< alpha = I^-1 M (rad/s^2), InertiaRelief
  double net_force_rel = 0;   ///< |sum f_i| / sum_k |F_k| of the final load
  double net_moment_rel = 0;  ///< |sum (X_i - c) × f_i| / (sum_k |F_k| · body size)
};

namespace detail {

// Area-weighted mean of angle/distance between the contact face and the faces of its one-ring;
// see make_impact_load for the rule.
template <class Scalar>
double estimate_radius_of_curvature(const PreparedBody<Scalar>& body, int face, double h0) {
  const auto& mesh = body.mesh;
  const auto& surf = body.boundary;
  const auto& bf = mesh.boundary_faces;
  auto centroid = [&](int f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.nodes.row(bf(f, k)).transpose().template cast<double>() / 3;
    return c;
  };
  const Eigen::Vector3d n0 = surf.face_normal.row(face).transpose().template cast<double>();
  const Eigen::Vector3d c0 = centroid(face);
  const double flat = 0.5 * static_cast<double>(body.size);
  double sum = 0, weight = 0;
  for (int f = 0; f < static_cast<int>(bf.rows()); ++f) {
    if (f == face) continue;
    bool ring = false;
    for (int a = 0; a < 3 && !ring; ++a)
      for (int b = 0; b < 3; ++b) ring = ring || bf(f, a) == bf(face, b);
    if (!ring) continue;
    const Eigen::Vector3d d = centroid(f) - c0;
    const double dt = (d - d.dot(n0) * n0).norm();
    if (!(dt > 1e-3 * h0)) continue;
    const Eigen::Vector3d nf = surf.face_normal.row(f).transpose().template cast<double>();
    const double angle = std::atan2(nf.cross(n0).norm(), nf.dot(n0));
    const double sign = (nf - n0).dot(d) >= 0 ? 1.0 : -1.0;  // normals spreading apart: convex
    const double w = static_cast<double>(surf.face_area(f));
    sum += w * sign * angle / dt;
    weight += w;
  }
  const double kappa = weight > 0 ? sum / weight : 0.0;
  if (!(kappa > 1 / flat)) return flat;
  return std::clamp(1 / kappa, h0, flat);
}

inline bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace detail

/// The nodal load of `input` on `body`.
///
/// Per contact k (SPEC §1): the point is projected onto the nearest surface point p_k (face f);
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
/// input.patch_radius), raised to at least min_patch_edges × h and until three nodes lie strictly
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
  using V3 = Eigen::Vector3d;
  try {
    if (input.contacts.empty()) return Error{ErrorCode::InvalidArgument, "impact: no contacts"};
    for (size_t i = 0; i < input.contacts.size(); ++i) {
      const Contact& c = input.contacts[i];
      const char* bad = !detail::finite3(c.point) ? "point" : !detail::finite3(c.normal) ? "normal" : !detail::finite3(c.impulse) ? "impulse" : nullptr;
      if (bad)
        return Error{ErrorCode::NonFiniteValue, "impact: the " + std::string(bad) + " of contact " + std::to_string(i) +
                                                    " is not finite (NaN or Inf)"};
    }
    if (!detail::finite3(input.body_velocity) || !detail::finite3(input.body_angular_velocity))
      return Error{ErrorCode::NonFiniteValue, "impact: the body velocity is not finite"};
    if (!(input.other_mass > 0) || std::isnan(input.other_mass))
      return Error{ErrorCode::InvalidArgument, "impact: other_mass must be > 0 (kg) or infinity"};
    if (!(input.other_radius > 0) || std::isnan(input.other_radius))
      return Error{ErrorCode::InvalidArgument, "impact: other_radius must be > 0 (m) or infinity"};
    if (!std::isfinite(input.contact_time) || input.contact_time < 0)
      return Error{ErrorCode::InvalidArgument, "impact: contact_time must be finite and >= 0 (s; 0 = Hertz)"};
    if (!std::isfinite(input.patch_radius) || input.patch_radius < 0)
      return Error{ErrorCode::InvalidArgument, "impact: patch_radius must be finite and >= 0 (m; 0 = Hertz)"};
    if (!(settings.min_patch_edges >= 0) || !std::isfinite(settings.min_patch_edges))
      return Error{ErrorCode::InvalidArgument, "impact: min_patch_edges must be finite and >= 0"};
    if (settings.boundary == BoundaryCondition::LocalRadius && !(settings.local_radius > 0 && std::isfinite(settings.local_radius)))
      return Error{ErrorCode::InvalidArgument, "impact: LocalRadius needs a finite local_radius > 0 (m)"};
    if (input.other_material)
      if (Status s = validate_material(*input.other_material, "other body's material"); !s) return s.error();
    double total_impulse = 0;
    for (const Contact& c : input.contacts) total_impulse += c.impulse.norm();
    if (!(total_impulse > 0)) return Error{ErrorCode::InvalidArgument, "impact: every contact impulse is zero"};

    const auto& mesh = body.mesh;
    const auto& surf = body.boundary;
    const int N = mesh.num_nodes();
    const double m = static_cast<double>(body.mass.mass);
    const V3 c = body.mass.center.template cast<double>();
    const Eigen::Matrix3d I = body.mass.inertia.template cast<double>();
    const Eigen::Matrix3d I_inv = I.inverse();
    const double E_star = hertz_effective_modulus(body.material.youngs_modulus, body.material.poisson_ratio,
                                                  input.other_material ? input.other_material->youngs_modulus : std::numeric_limits<double>::infinity(),
                                                  input.other_material ? input.other_material->poisson_ratio : 0.0);
    auto X = [&](int i) -> V3 { return mesh.nodes.row(i).transpose().template cast<double>(); };

    ImpactLoad<Scalar> out;
    out.boundary = settings.boundary;
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> f = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(N, 3);
    double force_scale = 0;
    for (const Contact& contact : input.contacts) {
      // A contact that transmitted nothing (an engine reports the joints of a whole manifold,
      // some of them separating) loads nothing; another contact carries the impulse (checked above).
      if (!(contact.impulse.squaredNorm() > 0)) continue;
      ContactPatch patch;
      const auto hit = surf.tree.closest(contact.point.template cast<Scalar>());
      if (hit.face < 0) return Error{ErrorCode::InternalError, "impact: the body has no surface"};
      const int face = hit.face;
      const V3 p = hit.point.template cast<double>();
      const V3 n_out = surf.face_normal.row(face).transpose().template cast<double>();
      const V3 n = contact.normal.squaredNorm() > 0 ? V3(contact.normal.normalized()) : V3(-n_out);
      patch.point = p;
      patch.normal = n;
      patch.projection_distance = static_cast<double>(hit.distance);
      double h0 = 0;
      for (int k = 0; k < 3; ++k) h0 = std::max(h0, (X(mesh.boundary_faces(face, k)) - X(mesh.boundary_faces(face, (k + 1) % 3))).norm());

      // Hertz: effective mass, modulus, radius, approach speed, contact time.
      const V3 r = p - c;
      const V3 rn = r.cross(n);
      const double m_eff = 1 / (1 / m + rn.dot(I_inv * rn));
      patch.effective_mass = reduced_mass(m_eff, input.other_mass);
      patch.effective_modulus = E_star;
      patch.radius_of_curvature = detail::estimate_radius_of_curvature(body, face, h0);
      patch.effective_radius = hertz_effective_radius(patch.radius_of_curvature, input.other_radius);
      const double Jn = std::abs(contact.impulse.dot(n));
      const double v_point = -(input.body_velocity + input.body_angular_velocity.cross(r)).dot(n);
      if (v_point > 0) {
        patch.approach_speed = v_point;
      } else {
        // No approach: the impulse gives the speed scale, its normal part or, for an impulse
        // along the surface only (friction an engine reports without a normal impulse: ODE's
        // absolute friction limit), all of it.
        patch.approach_speed = (Jn > 0 ? Jn : contact.impulse.norm()) / patch.effective_mass;
        patch.speed_from_impulse = true;
      }
      if (input.contact_time > 0) {
        patch.contact_time = input.contact_time;
      } else {
        if (!(patch.approach_speed > 0))
          return Error{ErrorCode::InvalidArgument, "impact: a contact has no approach speed (an infinite effective mass): "
                                                   "no Hertz contact time (set contact_time)"};
        patch.contact_time = hertz_contact_time(patch.effective_mass, E_star, patch.effective_radius, patch.approach_speed);
      }
      patch.force = contact.impulse / patch.contact_time;
      force_scale += patch.force.norm();
      const double Fn = std::abs(patch.force.dot(n)) > 0 ? std::abs(patch.force.dot(n)) : patch.force.norm();
      patch.hertz_radius = hertz_contact_radius(Fn, patch.effective_radius, E_star);

      if (settings.distribution == LoadDistribution::Point) {
        int best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        for (const int i : surf.nodes) {
          const double d = (X(i) - p).squaredNorm();
          if (d < best_d) best_d = d, best = i;
        }
        f.row(best) += patch.force.transpose();
        patch.patch_radius = 0;
        patch.nodes = 1;
        out.patches.push_back(patch);
        continue;
      }

      // Patch nodes on this side of the surface, by distance.
      double a = input.patch_radius > 0 ? input.patch_radius : patch.hertz_radius;
      const double a_min = settings.min_patch_edges * h0;
      if (a < a_min) a = a_min, patch.patch_clamped = true;
      std::vector<std::pair<double, int>> candidates;  // (distance, boundary slot)
      for (int s = 0; s < static_cast<int>(surf.nodes.size()); ++s) {
        const V3 ns = surf.node_normal.row(s).transpose().template cast<double>();
        if (ns.dot(n_out) <= 0) continue;
        candidates.emplace_back((X(surf.nodes[static_cast<std::size_t>(s)]) - p).norm(), s);
      }
      if (candidates.size() < 3) return Error{ErrorCode::InternalError, "impact: fewer than three surface nodes face the contact"};
      std::nth_element(candidates.begin(), candidates.begin() + 2, candidates.end());
      const double third = std::max_element(candidates.begin(), candidates.begin() + 3)->first;
      if (!(third < a)) a = 1.25 * third, patch.patch_clamped = true;
      patch.patch_radius = a;

      std::vector<int> nodes;
      std::vector<double> w;
      double W = 0;
      V3 s_sum = V3::Zero();
      for (const auto& cd : candidates) {
        if (!(cd.first < a)) continue;
        const int i = surf.nodes[static_cast<std::size_t>(cd.second)];
        const double q = 1 - (cd.first * cd.first) / (a * a);
        const double wi = static_cast<double>(surf.node_area(cd.second)) * std::sqrt(std::max(q, 0.0));
        if (!(wi > 0)) continue;
        nodes.push_back(i);
        w.push_back(wi);
        W += wi;
        s_sum += wi * (X(i) - p);
      }
      patch.nodes = static_cast<int>(nodes.size());
      if (patch.nodes < 3 || !(W > 0)) return Error{ErrorCode::InternalError, "impact: contact patch with fewer than three weighted nodes"};
      // Moment correction (see the doc comment): J_c mu = -M0, lambda = (s × mu) / W.
      Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const V3 ri = X(nodes[k]) - p;
        J += w[k] * (ri.squaredNorm() * Eigen::Matrix3d::Identity() - ri * ri.transpose());
      }
      const Eigen::Matrix3d Jc = J - (s_sum.squaredNorm() * Eigen::Matrix3d::Identity() - s_sum * s_sum.transpose()) / W;
      const V3 M0 = (s_sum / W).cross(patch.force);
      const V3 mu = Jc.fullPivLu().solve(-M0);
      const V3 lambda = s_sum.cross(mu) / W;
      if (!mu.allFinite()) return Error{ErrorCode::InternalError, "impact: the contact patch nodes are collinear"};
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const V3 ri = X(nodes[k]) - p;
        f.row(nodes[k]) += (w[k] / W * patch.force + w[k] * (lambda + mu.cross(ri))).transpose();
      }
      out.patches.push_back(patch);
    }

    V3 F = V3::Zero(), M = V3::Zero();
    for (int i = 0; i < N; ++i) {
      const V3 fi = f.row(i).transpose();
      F += fi;
      M += (X(i) - c).cross(fi);
    }
    out.applied_force = F;
    out.applied_moment = M;

    if (settings.boundary == BoundaryCondition::InertiaRelief) {
      const V3 acc = F / m, alpha = I_inv * M;
      out.rigid_acceleration = acc;
      out.angular_acceleration = alpha;
      const double rho = body.material.density;
      std::vector<V3> node_acc(static_cast<std::size_t>(N));  // the rigid acceleration of each node, once (a node is in ~20 tets)
      for (int i = 0; i < N; ++i) node_acc[static_cast<std::size_t>(i)] = acc + alpha.cross(X(i) - c);
      for (int t = 0; t < mesh.num_tets(); ++t) {
        V3 abar[4], sum = V3::Zero();
        for (int k = 0; k < 4; ++k) {
          abar[k] = node_acc[static_cast<std::size_t>(mesh.tets(t, k))];
          sum += abar[k];
        }
        const double coef = rho * static_cast<double>(body.elements.volume(t)) / 20;  // consistent mass: rho V (1 + delta_ij) / 20
        for (int k = 0; k < 4; ++k) f.row(mesh.tets(t, k)) -= (coef * (abar[k] + sum)).transpose();
      }
    } else {
      for (int i = 0; i < N; ++i) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const ContactPatch& pt : out.patches) nearest = std::min(nearest, (X(i) - pt.point).norm());
        if (nearest > settings.local_radius) out.load.fixed_nodes.push_back(i);
      }
      const auto& fixed = out.load.fixed_nodes;
      bool spread = false;
      if (fixed.size() >= 3) {
        const V3 x0 = X(fixed[0]);
        int far = fixed[0];
        for (const int i : fixed)
          if ((X(i) - x0).squaredNorm() > (X(far) - x0).squaredNorm()) far = i;
        const V3 e = X(far) - x0;
        for (const int i : fixed)
          if (e.cross(X(i) - x0).norm() > 1e-9 * e.squaredNorm()) {
            spread = true;
            break;
          }
      }
      if (!spread)
        return Error{ErrorCode::InvalidArgument, "impact: LocalRadius with r_coll = " + std::to_string(settings.local_radius) + " m leaves " +
                                                     std::to_string(fixed.size()) +
                                                     " node(s) fixed; at least three non-collinear fixed nodes are needed (use a smaller radius)"};
    }

    V3 Fnet = V3::Zero(), Mnet = V3::Zero();
    for (int i = 0; i < N; ++i) {
      const V3 fi = f.row(i).transpose();
      Fnet += fi;
      Mnet += (X(i) - c).cross(fi);
    }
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
FRACTURE_EXTERN_TEMPLATE_FEM Result<ImpactLoad<double>> make_impact_load<double>(const PreparedBody<double>&, const ImpactInput&, const ImpactLoadSettings&);
}  // namespace fracture
#endif
