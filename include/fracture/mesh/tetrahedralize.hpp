#pragma once
// Tetrahedralize a closed triangle surface: OpenVDB signed distance, then isosurface stuffing
// on a BCC lattice (quality guaranteed: dihedral angles in [10.78°, 164.80°]). Needs the
// fracture::openvdb CMake component.

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/detail/timing.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/closest_point.hpp"
#include "fracture/mesh/connected_components.hpp"
#include "fracture/mesh/isosurface_stuffing.hpp"
#include "fracture/mesh/signed_distance_openvdb.hpp"
#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// How fine to mesh. Either a target tet count or an explicit lattice cell.
struct TetrahedralizeSettings {
  int target_tets = 10000;  ///< approximate number of tets, used when cell_size is 0 (within ~10%)
  double cell_size = 0;     ///< BCC cube edge h (m); when > 0 it overrides target_tets
  StuffingSettings stuffing;
  long long max_lattice_points = 200'000'000;  ///< refuse lattices above this (memory guard)
  bool measure = true;                         ///< fill the report's quality and distance fields (costs about a third of the meshing time)
};

/// What the mesher did and how good the result is.
struct TetrahedralizeReport {
  SurfaceReport surface;             ///< the input surface's checks
  double cell_size = 0;              ///< BCC cube edge h used (m)
  int passes = 0;                    ///< lattices tried to meet target_tets
  StuffingStats stuffing;            ///< of the last pass
  double surface_volume = 0;         ///< volume enclosed by the input surface (m^3)
  TetQuality<double> quality;        ///< of the output mesh
  int components = 0;                ///< face-connected components of the output
  double boundary_distance_max = 0;  ///< largest distance of a boundary node to the input surface (m)
  double surface_to_mesh_max = 0;    ///< largest distance of an input vertex to the mesh boundary (m): sharp-feature rounding
  double ms_surface = 0;             ///< surface checks (ms)
  double ms_distance = 0;            ///< signed distance, all passes (ms)
  double ms_stuffing = 0;            ///< stuffing, all passes (ms)
  double ms_report = 0;              ///< quality and distance measurements (ms)
  size_t distance_grid_bytes = 0;    ///< memory of the last signed-distance grid
};

/// Fills the closed surface `input` with quality tets.
/// @param source  a name for error messages (usually the file name)
/// Errors: the surface's problems (open, non-manifold, flat, NaN: see prepare_closed_surface),
/// InvalidArgument for bad settings, TooSmall when the body is thinner than the lattice can
/// resolve, BudgetExceeded when the lattice would exceed max_lattice_points.
template <class Scalar>
Result<TetMesh<Scalar>> tetrahedralize(const TriMesh<Scalar>& input, const TetrahedralizeSettings& settings = {},
                                       TetrahedralizeReport* report = nullptr, const std::string& source = "surface") {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Clock = std::chrono::steady_clock;
  TetrahedralizeReport local;
  TetrahedralizeReport& r = report ? *report : local;
  r = TetrahedralizeReport{};

  const bool by_cell = settings.cell_size != 0;  // NaN counts as set, and is refused
  if (by_cell ? !(std::isfinite(settings.cell_size) && settings.cell_size > 0) : (settings.target_tets < 1 || settings.target_tets > 50'000'000))
    return Error{ErrorCode::InvalidArgument, source + ": mesh resolution must be a finite positive cell size or 1..5e7 target tets"};

  auto t0 = Clock::now();
  Result<TriMesh<Scalar>> prepared = prepare_closed_surface(input, source, &r.surface);
  r.ms_surface = detail::elapsed_ms(t0);
  if (!prepared) return prepared.error();
  const TriMesh<Scalar>& surface = prepared.value();
  r.surface_volume = static_cast<double>(r.surface.volume);

  // Scale-free meshing: a body far from metre size (diagonal below 2^-5 m or above 2^14 m) is
  // meshed scaled by a power of two, which is exact in binary floating point, and the nodes are
  // scaled back. Without it OpenVDB refuses the voxels of sub-millimetre bodies (a transform with
  // |det| < 3e-15, voxels below 1.4e-5 m: "Non-zero scale values required"). Bodies in between
  // are meshed as they are (unit = 1), so their meshes do not change.
  const double diagonal = static_cast<double>((surface.vertices.colwise().maxCoeff() - surface.vertices.colwise().minCoeff()).norm());
  const int exponent = diagonal < std::ldexp(1.0, -5) || diagonal > std::ldexp(1.0, 14) ? -std::ilogb(diagonal) : 0;
  const double unit = std::ldexp(1.0, exponent);  // lattice and distance lengths per metre
  TriMesh<Scalar> scaled;
  if (exponent != 0) {
    scaled = surface;
    scaled.vertices *= static_cast<Scalar>(unit);
  }
  const TriMesh<Scalar>& work = exponent != 0 ? scaled : surface;

  const Vec3 lo = work.vertices.colwise().minCoeff().transpose(), hi = work.vertices.colwise().maxCoeff().transpose();
  const double min_extent = static_cast<double>((hi - lo).minCoeff()) / unit;
  // A BCC lattice holds 12 tets per cube inside the body; the first guess ignores the extra
  // tets of the boundary stencils, later passes correct for them.
  double h = by_cell ? settings.cell_size : std::cbrt(12.0 * r.surface_volume / settings.target_tets);  // (m)

  TetMesh<Scalar> mesh;
  for (int pass = 1; pass <= 4; ++pass) {
    r.passes = pass;
    // Two cells of margin keep the outer lattice layer outside the narrow band. The origin is
    // a multiple of h so that lattice nodes coincide with voxel centres of the h/2 grid.
    const double hw = h * unit;  // the cell in the lattice's (scaled) lengths
    BccLattice<Scalar> lattice;
    lattice.cell = static_cast<Scalar>(hw);
    for (int a = 0; a < 3; ++a) {
      const double first = std::floor(static_cast<double>(lo(a)) / hw) - 2;
      lattice.origin(a) = static_cast<Scalar>(first * hw);
      lattice.cells(a) = static_cast<int>(std::ceil(static_cast<double>(hi(a)) / hw) + 2 - first);
    }
    const long long points = 2LL * (lattice.cells.x() + 1LL) * (lattice.cells.y() + 1LL) * (lattice.cells.z() + 1LL);
    if (points > settings.max_lattice_points)
      return Error{ErrorCode::BudgetExceeded, source + ": cell size " + std::to_string(h) + " m needs " + std::to_string(points) +
                                                  " lattice nodes (limit " + std::to_string(settings.max_lattice_points) + ")"};

    t0 = Clock::now();
    Result<OpenVdbSignedDistance> sdf = OpenVdbSignedDistance::build(work, hw / 2, 3.0);
    r.ms_distance += detail::elapsed_ms(t0);
    if (!sdf) return sdf.error();
    r.distance_grid_bytes = sdf->memory_bytes();

    t0 = Clock::now();
    const OpenVdbSignedDistance& phi = sdf.value();
    mesh = isosurface_stuffing(
        lattice, [&phi](const Vec3& x) { return static_cast<Scalar>(phi(x)); }, settings.stuffing, &r.stuffing);
    r.ms_stuffing += detail::elapsed_ms(t0);
    r.cell_size = h;

    if (by_cell || mesh.num_tets() == 0) break;
    const double ratio = static_cast<double>(mesh.num_tets()) / settings.target_tets;
    if (std::abs(ratio - 1) <= 0.1) break;
    h *= std::cbrt(ratio);
  }
  if (exponent != 0) mesh.nodes /= static_cast<Scalar>(unit);  // exact: back to metres
  if (mesh.num_tets() == 0)
    return Error{ErrorCode::TooSmall, source + ": nothing left to mesh at cell size " + std::to_string(h) + " m; the body's smallest extent is " +
                                          std::to_string(min_extent) + " m. Use a smaller cell or more target tets."};

  if (!settings.measure) return mesh;
  t0 = Clock::now();
  r.quality = [&] {
    const TetQuality<Scalar> q = tet_quality(mesh);
    return TetQuality<double>{static_cast<double>(q.volume), static_cast<double>(q.min_volume), static_cast<double>(q.min_dihedral_deg),
                              static_cast<double>(q.max_dihedral_deg), q.inverted};
  }();
  r.components = face_connected_components(mesh);
  const ClosestPointTree<Scalar> to_input(surface);
  for (int f = 0; f < mesh.boundary_faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      r.boundary_distance_max =
          std::max(r.boundary_distance_max, static_cast<double>(to_input.closest(mesh.nodes.row(mesh.boundary_faces(f, k)).transpose()).distance));
  TriMesh<Scalar> boundary;
  boundary.vertices = mesh.nodes;
  boundary.faces = mesh.boundary_faces;
  const ClosestPointTree<Scalar> to_mesh(boundary);
  for (int v = 0; v < surface.num_vertices(); ++v)
    r.surface_to_mesh_max = std::max(r.surface_to_mesh_max, static_cast<double>(to_mesh.closest(surface.vertices.row(v).transpose()).distance));
  r.ms_report = detail::elapsed_ms(t0);
  return mesh;
}

/// About `target_tets` tets of a closed surface, without the quality report: the mesher of
/// bodies given by their surface (FractureSystemSettings::mesher = fracture::tetrahedralize_to).
inline Result<TetMesh<double>> tetrahedralize_to(const TriMesh<double>& surface, int target_tets) {
  TetrahedralizeSettings t;
  t.target_tets = target_tets;
  t.measure = false;
  return tetrahedralize(surface, t);
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_OPENVDB Result<TetMesh<double>> tetrahedralize<double>(const TriMesh<double>&, const TetrahedralizeSettings&,
                                                                                TetrahedralizeReport*, const std::string&);
}  // namespace fracture
#endif
