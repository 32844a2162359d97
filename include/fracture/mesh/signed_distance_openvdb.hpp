#pragma once
// Signed distance to a closed triangle surface, sampled by OpenVDB on a narrow band
// (openvdb::tools::meshToLevelSet). Needs the fracture::openvdb CMake component.

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <Eigen/Core>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Signed distance (m, negative inside) to a closed surface: exact within `band` of the
/// surface (up to float precision), +-band with the correct sign farther away.
class OpenVdbSignedDistance {
 public:
  /// @param surface     closed, outward-oriented surface (see prepare_closed_surface)
  /// @param voxel       voxel edge (m)
  /// @param half_width  narrow-band half width, in voxels (>= 2)
  template <class Scalar>
  static Result<OpenVdbSignedDistance> build(const TriMesh<Scalar>& surface, double voxel, double half_width = 3.0) {
    if (!(voxel > 0) || !std::isfinite(voxel) || !(half_width >= 1))
      return Error{ErrorCode::InvalidArgument, "signed distance: voxel size must be positive and finite"};
    try {
      openvdb::initialize();
      std::vector<openvdb::Vec3s> points(static_cast<size_t>(surface.num_vertices()));
      for (int v = 0; v < surface.num_vertices(); ++v)
        points[static_cast<size_t>(v)] = openvdb::Vec3s(static_cast<float>(surface.vertices(v, 0)), static_cast<float>(surface.vertices(v, 1)),
                                                        static_cast<float>(surface.vertices(v, 2)));
      std::vector<openvdb::Vec3I> triangles(static_cast<size_t>(surface.num_faces()));
      for (int f = 0; f < surface.num_faces(); ++f)
        triangles[static_cast<size_t>(f)] =
            openvdb::Vec3I(static_cast<openvdb::Index32>(surface.faces(f, 0)), static_cast<openvdb::Index32>(surface.faces(f, 1)),
                           static_cast<openvdb::Index32>(surface.faces(f, 2)));
      OpenVdbSignedDistance sdf;
      sdf.transform_ = openvdb::math::Transform::createLinearTransform(voxel);
      sdf.grid_ = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*sdf.transform_, points, triangles, static_cast<float>(half_width));
      sdf.voxel_ = voxel;
      return sdf;
    } catch (const std::exception& e) {
      return Error{ErrorCode::InternalError, std::string("signed distance (OpenVDB): ") + e.what()};
    }
  }

  /// Trilinear sample at x (m). At voxel centres (multiples of voxel()) this is the voxel's value.
  template <class Derived>
  double operator()(const Eigen::MatrixBase<Derived>& x) const {
    const openvdb::Vec3d world(static_cast<double>(x(0)), static_cast<double>(x(1)), static_cast<double>(x(2)));
    const openvdb::Vec3d index = transform_->worldToIndex(world);
    return static_cast<double>(openvdb::tools::BoxSampler::sample(grid_->tree(), index));
  }

  double voxel() const { return voxel_; }
  /// Distance (m) up to which values are exact.
  double band() const { return static_cast<double>(grid_->background()); }
  /// Memory held by the grid (bytes).
  size_t memory_bytes() const { return static_cast<size_t>(grid_->memUsage()); }

 private:
  openvdb::math::Transform::Ptr transform_;
  openvdb::FloatGrid::Ptr grid_;
  double voxel_ = 0;
};

}  // namespace fracture
