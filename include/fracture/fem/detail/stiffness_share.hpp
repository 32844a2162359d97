#pragma once
// ContactShare::Stiffness (SPEC §1): an impact's force shared among its contact regions by the
// body's own stiffness, so that the load does not depend on how an engine split the impulse
// among simultaneous contact points (a statically indeterminate choice each engine makes its
// own way).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "fracture/fem/detail/contact_patch.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/result.hpp"

namespace fracture::detail {

/// One contact region: where it is, how many touching points it joins and how far they spread.
struct ContactRegion {
  SurfacePoint at;
  int members = 0;
  double extent = 0;  // largest distance of a member from `at` (m)
};

/// Touching points that lie within each other's reach (closer than the sum of their radii) form
/// one region; then the two closest regions merge until at most `max_regions` are left. A
/// region is the mean of its points projected back onto the surface, with the mean normal.
template <class Scalar>
Result<std::vector<ContactRegion>> contact_regions(const PreparedBody<Scalar>& body, const std::vector<SurfacePoint>& points,
                                                   const std::vector<double>& radii, int max_regions) {
  const std::size_t n = points.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((points[i].point - points[j].point).norm() < radii[i] + radii[j]) {
        const std::size_t a = root(i), b = root(j);
        parent[std::max(a, b)] = std::min(a, b);
      }
  // Groups of point indices, in order of their first point.
  std::vector<std::vector<std::size_t>> groups;
  std::vector<int> group_of(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = root(i);
    if (group_of[r] < 0) {
      group_of[r] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of[r])].push_back(i);
  }
  auto mean = [&](const std::vector<std::size_t>& g) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const std::size_t i : g) m += points[i].point;
    return Eigen::Vector3d(m / static_cast<double>(g.size()));
  };
  while (static_cast<int>(groups.size()) > std::max(1, max_regions)) {
    std::size_t a = 0, b = 1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < groups.size(); ++i)
      for (std::size_t j = i + 1; j < groups.size(); ++j)
        if (const double d = (mean(groups[i]) - mean(groups[j])).squaredNorm(); d < best) best = d, a = i, b = j;
    groups[a].insert(groups[a].end(), groups[b].begin(), groups[b].end());
    groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(b));
  }
  std::vector<ContactRegion> regions;
  for (const std::vector<std::size_t>& g : groups) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const std::size_t i : g) normal += points[i].normal;
    if (normal.squaredNorm() > 0) normal.normalize();
    Result<SurfacePoint> at = project_onto_surface(body, mean(g), normal);
    if (!at) return at.error();
    ContactRegion r;
    r.at = at.value();
    r.members = static_cast<int>(g.size());
    for (const std::size_t i : g) r.extent = std::max(r.extent, (points[i].point - r.at.point).norm());
    regions.push_back(r);
  }
  return regions;
}

/// Euclidean projection onto the probability simplex (Duchi et al. 2008).
inline Eigen::VectorXd project_onto_simplex(const Eigen::VectorXd& v) {
  std::vector<double> u(v.data(), v.data() + v.size());
  std::sort(u.begin(), u.end(), std::greater<double>());
  double sum = 0, theta = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    sum += u[k];
    const double t = (sum - 1) / static_cast<double>(k + 1);
    if (u[k] - t > 0) theta = t;
  }
  return (v.array() - theta).max(0.0).matrix();
}

/// The point of the regions' convex hull through which the impulse J turns the body least: the
/// convex weights beta minimizing L^T I^-1 L, L = sum beta_j (q_j - c) × J. With J given, this
/// is Moreau's rule that an inelastic impact's velocity change is the kinetic-energy-metric
/// projection (J. J. Moreau, "Unilateral contact and dry friction in finite freedom dynamics",
/// 1988): unique even where the contact forces are not. Projected gradient from equal weights.
inline Eigen::Vector3d least_rotation_point(const std::vector<ContactRegion>& regions, const Eigen::Vector3d& center, const Eigen::Vector3d& J,
                                            const Eigen::Matrix3d& inertia_inverse) {
  const int m = static_cast<int>(regions.size());
  Eigen::Matrix3Xd A(3, m);
  for (int j = 0; j < m; ++j) A.col(j) = (regions[static_cast<std::size_t>(j)].at.point - center).cross(J);
  const Eigen::MatrixXd H = A.transpose() * inertia_inverse * A;
  const double lipschitz = 2 * H.trace();
  Eigen::VectorXd beta = Eigen::VectorXd::Constant(m, 1.0 / m);
  if (lipschitz > 0)
    for (int k = 0; k < 400; ++k) beta = project_onto_simplex(beta - (2 / lipschitz) * (H * beta));
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < m; ++j) p += beta(j) * regions[static_cast<std::size_t>(j)].at.point;
  return p;
}

/// Load vectors over the unknowns of the body's support, and displacements back.
template <class Scalar>
struct SupportFrame {
  const DofMap<Scalar>& dofs;

  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> gather(const ForceRows& f) const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(dofs.num_free);
    for (int i = 0; i < f.rows(); ++i) {
      if (f.row(i).isZero(0)) continue;
      Eigen::Vector3d v = f.row(i).transpose();
      if (const auto* B = dofs.basis(i)) v = B->template cast<double>().transpose() * v;
      for (int k = 0; k < 3; ++k)
        if (const int d = dofs.index(3 * i + k); d >= 0) b(d) = static_cast<Scalar>(v(k));
    }
    return b;
  }
  template <class Column>
  Eigen::Vector3d displacement(const Column& x, int i) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (const int d = dofs.index(3 * i + k); d >= 0) v(k) = static_cast<double>(x(d));
    if (const auto* B = dofs.basis(i)) v = B->template cast<double>() * v;
    return v;
  }
  // Each patch's weighted mean displacement under the solution x.
  template <class Column>
  std::vector<Eigen::Vector3d> patch_means(const Column& x, const std::vector<PatchWeights>& patches) const {
    std::vector<Eigen::Vector3d> out;
    for (const PatchWeights& p : patches) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < p.nodes.size(); ++k) m += p.w[k] * displacement(x, p.nodes[k]);
      out.push_back(m / p.W);
    }
    return out;
  }
};

inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& r) {
  Eigen::Matrix3d X;
  X << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return X;
}

/// How the total force was shared.
struct StiffnessShare {
  std::vector<Eigen::Vector3d> forces;                     // F_j per region (zero for a dropped one)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();        // M = (p - c) × F about the centre
  Eigen::Vector3d action_point = Eigen::Vector3d::Zero();  // p, least_rotation_point of the regions kept
  ForceRows inertial;                                      // the d'Alembert loads of F and M
  int solves = 0, tensile_regions = 0;
};

/// The forces F_j of the regions (patches) that carry the total force F: its line of action
/// through p = least_rotation_point of the regions, M = (p - c) × F, the body loaded by its
/// d'Alembert loads of F and M (net -F, -M); the F_j are those for which every patch's mean
/// displacement is that of one rigid counterpart, t + omega × (q_j - c) (the patches stick to
/// it), with sum F_j = F and sum (q_j - c) × F_j = M. The displacements come from 3 m + 1 solves
/// with the body's factored support (the rigid motions it leaves are absorbed by t and omega).
/// The contact is one-sided: the region the share pulls on hardest is dropped, p and M are found
/// again for the rest (one more solve), and they share again (tensile_regions). Minimum-norm
/// solution where the regions do not fix all six rigid motions (one or two regions).
template <class Scalar>
Result<StiffnessShare> share_by_stiffness(const PreparedBody<Scalar>& body, const std::vector<PatchWeights>& patches,
                                          const std::vector<ContactRegion>& regions, const Eigen::Vector3d& F) {
  const int m = static_cast<int>(patches.size());
  const int N = body.mesh.num_nodes();
  const double mass = static_cast<double>(body.mass.mass), fs = F.norm(), L = static_cast<double>(body.size);
  const Eigen::Vector3d c = body.mass.center.template cast<double>();
  const Eigen::Matrix3d I_inv = body.mass.inertia.template cast<double>().inverse();
  StiffnessShare out;
  out.forces.assign(static_cast<std::size_t>(m), Eigen::Vector3d::Zero());
  std::vector<int> active(static_cast<std::size_t>(m));
  std::iota(active.begin(), active.end(), 0);
  auto aim = [&] {  // line of action and d'Alembert loads for the active regions
    std::vector<ContactRegion> kept;
    for (const int i : active) kept.push_back(regions[static_cast<std::size_t>(i)]);
    out.action_point = least_rotation_point(kept, c, F, I_inv);
    out.moment = (out.action_point - c).cross(F);
    out.inertial = ForceRows::Zero(N, 3);
    add_inertia_relief(body, F / mass, I_inv * out.moment, out.inertial);
  };
  aim();
  if (m == 1) {
    out.forces[0] = F;
    return out;
  }
  if (!body.system.factored())
    return Error{ErrorCode::InvalidArgument, "impact: the stiffness share needs the body's support factorization (prepare with factorize)"};
  const SupportFrame<Scalar> frame{body.system.dofs};
  using Block = typename LinearSolver<Scalar>::Matrix;
  // Column 0: the d'Alembert loads; 1 + 3 j + k: a unit force along axis k at patch j. One block solve.
  Block B(body.system.num_free(), 1 + 3 * m), X;
  B.col(0) = frame.gather(out.inertial);
  ForceRows unit = ForceRows::Zero(N, 3);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < 3; ++k) {
      unit.setZero();
      patches[static_cast<std::size_t>(j)].add(body, Eigen::Vector3d::Unit(k), unit);
      B.col(1 + 3 * j + k) = frame.gather(unit);
    }
  if (Status s = body.system.solver->solve_block(B, X); !s) return s.error();
  out.solves += static_cast<int>(B.cols());
  std::vector<Eigen::Vector3d> base = frame.patch_means(X.col(0), patches);
  // compliance[j][k]: the patch means under a unit force along axis k at patch j.
  std::vector<std::array<std::vector<Eigen::Vector3d>, 3>> compliance(static_cast<std::size_t>(m));
  double scale = 0;
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < 3; ++k) {
      std::vector<Eigen::Vector3d> u = frame.patch_means(X.col(1 + 3 * j + k), patches);
      for (const Eigen::Vector3d& v : u) scale = std::max(scale, v.cwiseAbs().maxCoeff());
      compliance[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] = std::move(u);
    }
  const double ds = std::max(scale * fs, 1e-300);  // displacement scale
  for (;;) {
    const int a = static_cast<int>(active.size());
    const int n = 3 * a + 6;
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);  // unknowns F_j / fs, t / ds, omega L / ds
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (int ii = 0; ii < a; ++ii) {
      const std::size_t i = static_cast<std::size_t>(active[static_cast<std::size_t>(ii)]);
      const Eigen::Vector3d r = regions[i].at.point - c;
      for (int jj = 0; jj < a; ++jj)
        for (int k = 0; k < 3; ++k)
          S.block<3, 1>(3 * ii, 3 * jj + k) =
              compliance[static_cast<std::size_t>(active[static_cast<std::size_t>(jj)])][static_cast<std::size_t>(k)][i] * fs / ds;
      S.block<3, 3>(3 * ii, 3 * a) = Eigen::Matrix3d::Identity();
      S.block<3, 3>(3 * ii, 3 * a + 3) = -cross_matrix(r) / L;
      rhs.segment<3>(3 * ii) = -base[i] / ds;
      S.block<3, 3>(3 * a, 3 * ii) = Eigen::Matrix3d::Identity();
      S.block<3, 3>(3 * a + 3, 3 * ii) = cross_matrix(r) / L;
    }
    rhs.segment<3>(3 * a) = F / fs;
    rhs.segment<3>(3 * a + 3) = out.moment / (fs * L);
    const Eigen::VectorXd x = S.completeOrthogonalDecomposition().solve(rhs);
    if (!x.allFinite()) return Error{ErrorCode::InternalError, "impact: the stiffness share has no solution"};
    int worst = -1;
    double worst_pull = 1e-9 * fs;
    for (int ii = 0; ii < a; ++ii) {
      const std::size_t i = static_cast<std::size_t>(active[static_cast<std::size_t>(ii)]);
      out.forces[i] = fs * x.segment<3>(3 * ii);
      const double pull = -out.forces[i].dot(regions[i].at.normal);
      if (pull > worst_pull) worst_pull = pull, worst = ii;
    }
    if (worst < 0) break;
    out.forces[static_cast<std::size_t>(active[static_cast<std::size_t>(worst)])].setZero();
    active.erase(active.begin() + worst);
    ++out.tensile_regions;
    aim();
    if (active.size() == 1) {
      out.forces[static_cast<std::size_t>(active[0])] = F;
      break;
    }
    typename LinearSolver<Scalar>::Vector u;  // under the new d'Alembert loads
    if (Status st = body.system.solver->solve(frame.gather(out.inertial), u); !st) return st.error();
    ++out.solves;
    base = frame.patch_means(u, patches);
  }
  return out;
}

}  // namespace fracture::detail
