#pragma once
// nonlocal_average: the strength's tension and the crack energy density averaged over the
// material length, so that what decides fracture does not sharpen with the mesh.
//
// A tet's stress and energy density are constants over the tet; near a contact they grow without
// bound under refinement. The theory of critical distances compares the stress averaged over a
// region of the material length with the strength (Taylor, "The Theory of Critical Distances",
// Elsevier 2007, the volume method), and non-local damage drives damage by an average over the
// same kind of region (Pijaudier-Cabot & Bazant, J. Eng. Mech. 113(10):1512-1533, 1987).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// What nonlocal_average did.
struct NonlocalAverage {
  bool applied = false;                   ///< false: the radius is under the mesh's tets, which average over more already
  double radius = 0;                      ///< R (m): the Gaussian's sigma is R / sqrt 5
  double mesh_length = 0;                 ///< the edge of a regular tet of the body's mean volume (m)
  double grid_spacing = 0;                ///< of the sampling grid (m)
  int grid_nodes = 0;                     ///< sampling-grid nodes
  double local_max_principal_stress = 0;  ///< the largest per-tet principal stress before averaging (Pa)
};

namespace detail {

// Three values per node of a regular grid: volume, volume x energy density, volume x tension.
struct NonlocalGrid {
  static constexpr int kValues = 3;
  Eigen::Array3d origin = Eigen::Array3d::Zero();
  double spacing = 1;
  Eigen::Array3i dims = Eigen::Array3i::Zero();
  std::vector<double> values;  // kValues per node
  std::size_t node(int i, int j, int k) const { return (static_cast<std::size_t>(k) * dims.y() + j) * dims.x() + i; }
  // The cell holding x (clamped to the grid) and x's trilinear weight for each of its 8 corners.
  void corners(const Eigen::Vector3d& x, std::size_t corner[8], double weight[8]) const {
    const Eigen::Array3d u = (x.array() - origin) / spacing;
    const Eigen::Array3i cell = u.floor().template cast<int>().max(0).min(dims - 2);
    const Eigen::Array3d f = (u - cell.template cast<double>()).max(0.0).min(1.0);
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      corner[c] = node(cell.x() + di, cell.y() + dj, cell.z() + dk);
      weight[c] = (di ? f.x() : 1 - f.x()) * (dj ? f.y() : 1 - f.y()) * (dk ? f.z() : 1 - f.z());
    }
  }
  // Convolves the values with the Gaussian of standard deviation sigma, one axis at a time (it is
  // separable), taps to 3 sigma. A node without volume adds nothing and is skipped.
  void convolve(double sigma) {
    const int reach = static_cast<int>(std::ceil(3 * sigma / spacing));
    std::vector<double> taps(static_cast<std::size_t>(2 * reach + 1));
    for (int o = -reach; o <= reach; ++o) taps[static_cast<std::size_t>(o + reach)] = std::exp(-0.5 * std::pow(o * spacing / sigma, 2));
    std::vector<double> pass(values.size());
    for (int axis = 0; axis < 3; ++axis) {
      std::fill(pass.begin(), pass.end(), 0.0);
      for (int k = 0; k < dims.z(); ++k)
        for (int j = 0; j < dims.y(); ++j)
          for (int i = 0; i < dims.x(); ++i) {
            const double* from = &values[kValues * node(i, j, k)];
            if (from[0] == 0) continue;
            Eigen::Array3i to(i, j, k);
            const int at = to(axis);
            for (int o = std::max(-reach, -at); o <= std::min(reach, dims(axis) - 1 - at); ++o) {
              to(axis) = at + o;
              const double w = taps[static_cast<std::size_t>(o + reach)];
              double* into = &pass[kValues * node(to.x(), to.y(), to.z())];
              for (int v = 0; v < kValues; ++v) into[v] += w * from[v];
            }
          }
      std::swap(values, pass);
    }
  }
};

}  // namespace detail

/// Replaces `energy`'s energy_density by its non-local average over the material length R =
/// `radius` (m), and max_principal_stress by the largest non-local average of the tension
/// max(sigma_1, 0): the positive part, as non-local damage averages Mazars' equivalent strain,
/// so that the compression under a contact does not cancel the tension beside it. Weights
/// V_t exp(-|x - x_t|^2 / 2 sigma^2) with sigma = R / sqrt 5 (the second moment of a uniform
/// ball of radius R), normalized over the body (a tet near the surface averages over the body
/// only). On a regular grid of spacing sigma / 1.5 (coarser if it would have over four nodes per
/// tet), each tet's volume integrals are spread to the corners of its cell (trilinear weights),
/// convolved with the Gaussian one axis at a time, and interpolated back to each centroid the
/// same way. A source's averaged peak then moves under 1% with the mesh (a test); on a grid of
/// spacing sigma it moved 25%. The cost is O(T) plus 3 x 3 x 11 flops per grid node, whatever
/// R/h (a search of each tet's neighbourhood would grow as (R/h)^3); eigenvalues only for tets
/// whose Gershgorin bound is positive.
/// The tets' own energies (energy.energy, energy.total) and stresses stay the solve's: E_S, the cap
/// and the pieces' energies are integrals, which need no regularization.
/// Nothing changes when R is under the mesh's length (a regular tet of the mean volume): a tet
/// already averages over more than R, and the result would be the grid's, not the material's.
/// Errors: InvalidArgument for a negative or non-finite radius or a field that does not match.
template <class Scalar>
Result<NonlocalAverage> nonlocal_average(const TetMesh<Scalar>& mesh, const TetElements<Scalar>& elements, double radius,
                                         StrainEnergy<Scalar>& energy) try {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  constexpr int K = detail::NonlocalGrid::kValues;
  NonlocalAverage out;
  out.radius = radius;
  out.local_max_principal_stress = energy.max_principal_stress;
  const int T = mesh.num_tets();
  if (!(radius >= 0) || !std::isfinite(radius)) return Error{ErrorCode::InvalidArgument, "nonlocal_average: the radius must be finite and >= 0 (m)"};
  if (static_cast<int>(energy.stress.size()) != T || energy.energy_density.size() != T || elements.num_tets() != T)
    return Error{ErrorCode::InvalidArgument, "nonlocal_average: the strain-energy field does not match the mesh"};
  if (T == 0) return out;
  const double mean_volume = static_cast<double>(elements.volume.sum()) / T;
  out.mesh_length = std::cbrt(6 * std::sqrt(2.0) * mean_volume);
  if (radius < out.mesh_length) return out;

  auto centroid = [&](int t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += mesh.nodes.row(mesh.tets(t, k)).transpose().template cast<double>();
    return Eigen::Vector3d(c / 4);
  };
  const Eigen::Array3d lo = mesh.nodes.colwise().minCoeff().transpose().template cast<double>().array();
  const Eigen::Array3d hi = mesh.nodes.colwise().maxCoeff().transpose().template cast<double>().array();
  detail::NonlocalGrid grid;
  const Eigen::Array3d extent = (hi - lo).max(1e-12);
  const double sigma = radius / std::sqrt(5.0);
  grid.origin = lo;
  grid.spacing = std::max(sigma / 1.5, std::cbrt(extent.prod() / (4.0 * T + 1000)));
  grid.dims = (extent / grid.spacing).floor().template cast<int>() + 2;
  out.grid_spacing = grid.spacing;
  out.grid_nodes = grid.dims.prod();
  grid.values.assign(K * static_cast<std::size_t>(out.grid_nodes), 0.0);

  // Spread: each tet's volume, energy and tension to its cell's corners.
  std::size_t corner[8];
  double weight[8];
  for (int t = 0; t < T; ++t) {
    const Matrix3& s = energy.stress[static_cast<std::size_t>(t)];
    const Eigen::Matrix<Scalar, 3, 1> row_sum = s.cwiseAbs().rowwise().sum();
    const Scalar bound = (s.diagonal() + (row_sum - s.diagonal().cwiseAbs())).maxCoeff();  // >= sigma_1 (Gershgorin)
    const double tension = bound > 0 ? std::max(0.0, static_cast<double>(detail::symmetric_eigenvalues(s)(2))) : 0.0;
    const double V = static_cast<double>(elements.volume(t));
    const double value[K] = {V, V * static_cast<double>(energy.energy_density(t)), V * tension};
    grid.corners(centroid(t), corner, weight);
    for (int c = 0; c < 8; ++c)
      for (int v = 0; v < K; ++v) grid.values[K * corner[c] + v] += weight[c] * value[v];
  }
  grid.convolve(sigma);
  // Gather: interpolate at each centroid, divided by the interpolated volume.
  double largest = 0;
  for (int t = 0; t < T; ++t) {
    grid.corners(centroid(t), corner, weight);
    double a[K] = {0, 0, 0};
    for (int c = 0; c < 8; ++c)
      for (int v = 0; v < K; ++v) a[v] += weight[c] * grid.values[K * corner[c] + v];
    if (!(a[0] > 0)) {  // no volume reached it (a coarse grid, an isolated tet): its own values
      largest = std::max(largest, static_cast<double>(detail::symmetric_eigenvalues(energy.stress[static_cast<std::size_t>(t)])(2)));
      continue;
    }
    energy.energy_density(t) = static_cast<Scalar>(a[1] / a[0]);
    largest = std::max(largest, a[2] / a[0]);
  }
  energy.max_principal_stress = largest;
  out.applied = true;
  return out;
} catch (const std::exception& e) {
  return Error{ErrorCode::InternalError, std::string("nonlocal_average: ") + e.what()};
}

}  // namespace fracture
