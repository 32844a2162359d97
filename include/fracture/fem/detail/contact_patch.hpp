#pragma once
// The pieces of a contact load (SPEC §1): a contact point on the surface, its Hertz contact
// (time, radius), the patch of surface nodes that carries its force, and the d'Alembert loads
// of the body's rigid acceleration (SPEC §2, inertia relief).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "fracture/fem/hertz_contact.hpp"
#include "fracture/fem/impact_types.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/result.hpp"

namespace fracture::detail {

using ForceRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

template <class Scalar>
Eigen::Vector3d rest_node(const PreparedBody<Scalar>& body, int i) {
  return body.mesh.nodes.row(i).transpose().template cast<double>();
}

/// A point of the body's surface and the contact's normal there.
struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // on the surface (m)
  Eigen::Vector3d outward = Eigen::Vector3d::Zero();  // the face's outward normal
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // the contact normal, into the body
  int face = -1;
  double edge = 0;      // the longest edge of the face (m): the mesh's scale there
  double distance = 0;  // from the given point to the surface (m)
};

/// `point` projected onto the nearest surface point; `normal` (into the body) kept when non-zero,
/// else minus the face normal.
template <class Scalar>
Result<SurfacePoint> project_onto_surface(const PreparedBody<Scalar>& body, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const auto hit = body.boundary.tree.closest(point.template cast<Scalar>());
  if (hit.face < 0) return Error{ErrorCode::InternalError, "impact: the body has no surface"};
  SurfacePoint s;
  s.face = hit.face;
  s.point = hit.point.template cast<double>();
  s.outward = body.boundary.face_normal.row(hit.face).transpose().template cast<double>();
  s.normal = normal.squaredNorm() > 0 ? Eigen::Vector3d(normal.normalized()) : Eigen::Vector3d(-s.outward);
  s.distance = static_cast<double>(hit.distance);
  for (int k = 0; k < 3; ++k)
    s.edge = std::max(
        s.edge, (rest_node(body, body.mesh.boundary_faces(hit.face, k)) - rest_node(body, body.mesh.boundary_faces(hit.face, (k + 1) % 3))).norm());
  return s;
}

// Area-weighted mean of angle/distance between the contact face and the faces of its one-ring;
// see make_impact_load for the rule.
template <class Scalar>
double estimate_radius_of_curvature(const PreparedBody<Scalar>& body, int face, double h0) {
  const auto& mesh = body.mesh;
  const auto& surf = body.boundary;
  const auto& bf = mesh.boundary_faces;
  auto centroid = [&](int f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += rest_node(body, bf(f, k)) / 3;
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

/// |F·n|, or |F| for a force along the surface.
inline double normal_force_of(const ContactPatch& p) {
  const double Fn = std::abs(p.force.dot(p.normal));
  return Fn > 0 ? Fn : p.force.norm();
}

/// What the Hertz contact needs of the impact besides the contact point.
struct HertzInputs {
  double body_mass = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_inverse = Eigen::Matrix3d::Zero();
  double effective_modulus = 0;
};

/// The Hertz contact of `impulse` received at `at` (effective mass, radius, approach speed,
/// contact time, force and radius of the contact circle); see make_impact_load for the rules.
template <class Scalar>
Result<ContactPatch> hertz_contact(const PreparedBody<Scalar>& body, const ImpactInput& input, const HertzInputs& h, const SurfacePoint& at,
                                   const Eigen::Vector3d& impulse) {
  ContactPatch patch;
  patch.point = at.point;
  patch.normal = at.normal;
  patch.projection_distance = at.distance;
  const Eigen::Vector3d r = at.point - h.center;
  const Eigen::Vector3d rn = r.cross(at.normal);
  const double m_eff = 1 / (1 / h.body_mass + rn.dot(h.inertia_inverse * rn));
  patch.effective_mass = reduced_mass(m_eff, input.other_mass);
  patch.effective_modulus = h.effective_modulus;
  patch.radius_of_curvature = estimate_radius_of_curvature(body, at.face, at.edge);
  patch.effective_radius = hertz_effective_radius(patch.radius_of_curvature, input.other_radius);
  const double Jn = std::abs(impulse.dot(at.normal));
  const double v_point = -(input.body_velocity + input.body_angular_velocity.cross(r)).dot(at.normal);
  if (v_point > 0) {
    patch.approach_speed = v_point;
  } else {
    // No approach: the impulse gives the speed scale, its normal part or, for an impulse along
    // the surface only (friction an engine reports without a normal impulse: ODE's absolute
    // friction limit), all of it.
    patch.approach_speed = (Jn > 0 ? Jn : impulse.norm()) / patch.effective_mass;
    patch.speed_from_impulse = true;
  }
  if (input.contact_time > 0) {
    patch.contact_time = input.contact_time;
  } else {
    if (!(patch.approach_speed > 0))
      return Error{ErrorCode::InvalidArgument,
                   "impact: a contact has no approach speed (an infinite effective mass): no Hertz contact time (set contact_time)"};
    patch.contact_time = hertz_contact_time(patch.effective_mass, h.effective_modulus, patch.effective_radius, patch.approach_speed);
  }
  patch.force = impulse / patch.contact_time;
  patch.hertz_radius = hertz_contact_radius(normal_force_of(patch), patch.effective_radius, h.effective_modulus);
  return patch;
}

/// The surface nodes that carry a contact force and how: a force F at the patch's point becomes
/// f_i = w_i F / W + w_i (lambda + mu × r_i) with no moment about the point (see make_impact_load).
struct PatchWeights {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<int> nodes;
  std::vector<double> w;
  double W = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();                    // sum w_i r_i
  std::optional<Eigen::FullPivLU<Eigen::Matrix3d>> moment_solve;  // of J_c; none for a single node (no correction)

  /// Adds the nodal forces of F to `f`.
  template <class Scalar>
  void add(const PreparedBody<Scalar>& body, const Eigen::Vector3d& F, ForceRows& f) const {
    const Eigen::Vector3d mu = moment_solve ? Eigen::Vector3d(moment_solve->solve(-(s / W).cross(F))) : Eigen::Vector3d::Zero();  // J_c mu = -M0
    const Eigen::Vector3d lambda = s.cross(mu) / W;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const Eigen::Vector3d ri = rest_node(body, nodes[k]) - point;
      f.row(nodes[k]) += (w[k] / W * F + w[k] * (lambda + mu.cross(ri))).transpose();
    }
  }

  /// The weighted mean of a nodal field over the patch (its displacement as one indenter sees it).
  template <class Rows>
  Eigen::Vector3d mean(const Rows& u) const {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < nodes.size(); ++k) m += w[k] * u.row(nodes[k]).transpose().template cast<double>();
    return m / W;
  }
};

/// All the force on the surface node nearest `p` (LoadDistribution::Point).
template <class Scalar>
PatchWeights nearest_node_patch(const PreparedBody<Scalar>& body, const Eigen::Vector3d& p) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (const int i : body.boundary.nodes) {
    const double d = (rest_node(body, i) - p).squaredNorm();
    if (d < best_d) best_d = d, best = i;
  }
  PatchWeights pw;
  pw.point = p;
  pw.nodes = {best};
  pw.w = {1.0};
  pw.W = 1;
  pw.s = rest_node(body, best) - p;
  return pw;
}

/// The Hertzian patch of radius `radius` (raised to at least min_radius and until three nodes
/// lie strictly inside) on the side of `at` (node normal · face normal > 0): weights
/// w_i = A_i sqrt(1 - r_i^2/a^2), and the moment correction. Records the radius used in `patch`.
template <class Scalar>
Result<PatchWeights> hertz_patch_weights(const PreparedBody<Scalar>& body, const SurfacePoint& at, double radius, double min_radius,
                                         ContactPatch& patch) {
  const auto& surf = body.boundary;
  double a = radius;
  if (a < min_radius) a = min_radius, patch.patch_clamped = true;
  std::vector<std::pair<double, int>> candidates;  // (distance, boundary slot)
  for (int s = 0; s < static_cast<int>(surf.nodes.size()); ++s) {
    const Eigen::Vector3d ns = surf.node_normal.row(s).transpose().template cast<double>();
    if (ns.dot(at.outward) <= 0) continue;
    candidates.emplace_back((rest_node(body, surf.nodes[static_cast<std::size_t>(s)]) - at.point).norm(), s);
  }
  if (candidates.size() < 3) return Error{ErrorCode::InternalError, "impact: fewer than three surface nodes face the contact"};
  std::nth_element(candidates.begin(), candidates.begin() + 2, candidates.end());
  const double third = std::max_element(candidates.begin(), candidates.begin() + 3)->first;
  if (!(third < a)) a = 1.25 * third, patch.patch_clamped = true;
  patch.patch_radius = a;

  PatchWeights pw;
  pw.point = at.point;
  for (const auto& cd : candidates) {
    if (!(cd.first < a)) continue;
    const int i = surf.nodes[static_cast<std::size_t>(cd.second)];
    const double q = 1 - (cd.first * cd.first) / (a * a);
    const double wi = static_cast<double>(surf.node_area(cd.second)) * std::sqrt(std::max(q, 0.0));
    if (!(wi > 0)) continue;
    pw.nodes.push_back(i);
    pw.w.push_back(wi);
    pw.W += wi;
    pw.s += wi * (rest_node(body, i) - at.point);
  }
  patch.nodes = static_cast<int>(pw.nodes.size());
  if (patch.nodes < 3 || !(pw.W > 0)) return Error{ErrorCode::InternalError, "impact: contact patch with fewer than three weighted nodes"};
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < pw.nodes.size(); ++k) {
    const Eigen::Vector3d ri = rest_node(body, pw.nodes[k]) - at.point;
    J += pw.w[k] * (ri.squaredNorm() * Eigen::Matrix3d::Identity() - ri * ri.transpose());
  }
  const Eigen::Matrix3d Jc = J - (pw.s.squaredNorm() * Eigen::Matrix3d::Identity() - pw.s * pw.s.transpose()) / pw.W;
  pw.moment_solve.emplace(Jc);
  if (!pw.moment_solve->isInvertible()) return Error{ErrorCode::InternalError, "impact: the contact patch nodes are collinear"};
  return pw;
}

/// Adds the d'Alembert loads of the rigid acceleration (acc, alpha about `center`):
/// -rho ∫ N_i (acc + alpha × (X - c)) dV with each tet's consistent mass matrix.
template <class Scalar>
void add_inertia_relief(const PreparedBody<Scalar>& body, const Eigen::Vector3d& acc, const Eigen::Vector3d& alpha, ForceRows& f) {
  const auto& mesh = body.mesh;
  const Eigen::Vector3d c = body.mass.center.template cast<double>();
  const double rho = body.material.density;
  std::vector<Eigen::Vector3d> node_acc(static_cast<std::size_t>(mesh.num_nodes()));  // once per node (a node is in ~20 tets)
  for (int i = 0; i < mesh.num_nodes(); ++i) node_acc[static_cast<std::size_t>(i)] = acc + alpha.cross(rest_node(body, i) - c);
  for (int t = 0; t < mesh.num_tets(); ++t) {
    Eigen::Vector3d abar[4], sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      abar[k] = node_acc[static_cast<std::size_t>(mesh.tets(t, k))];
      sum += abar[k];
    }
    const double coef = rho * static_cast<double>(body.elements.volume(t)) / 20;  // consistent mass: rho V (1 + delta_ij) / 20
    for (int k = 0; k < 4; ++k) f.row(mesh.tets(t, k)) -= (coef * (abar[k] + sum)).transpose();
  }
}

}  // namespace fracture::detail
