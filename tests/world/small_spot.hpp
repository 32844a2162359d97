#pragma once
// The engine tests' breakable body: the embedded spot scaled to 0.3 m, centred, meshed once to
// about 2500 tets (one copy for every engine-level test, so their scenes cannot drift apart).
// Up: the OBJ's own y up (the conformance scenes), or turned z up (the stability scenes).

#include <Eigen/Dense>

#include "embedded_mesh.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"

namespace test {

enum class SpotUp { Y, Z };

inline fracture::TetMesh<double> mesh_small_spot(SpotUp up) {
  fracture::TriMesh<double> s = fracture::parse_obj(drop::kEmbeddedSpotObj).value();
  const Eigen::RowVector3d lo = s.vertices.colwise().minCoeff(), hi = s.vertices.colwise().maxCoeff();
  s.vertices = (s.vertices.rowwise() - 0.5 * (lo + hi)) * (0.3 / (hi - lo).maxCoeff());
  if (up == SpotUp::Z) {
    Eigen::Matrix3d y_up_to_z_up;
    y_up_to_z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    s.vertices = s.vertices * y_up_to_z_up.transpose();
  }
  fracture::TetrahedralizeSettings t;
  t.target_tets = 2500;
  t.measure = false;
  return fracture::tetrahedralize(s, t).value();
}

/// Meshed once per orientation, on first use.
inline const fracture::TetMesh<double>& small_spot(SpotUp up) {
  if (up == SpotUp::Y) {
    static const fracture::TetMesh<double> y = mesh_small_spot(SpotUp::Y);
    return y;
  }
  static const fracture::TetMesh<double> z = mesh_small_spot(SpotUp::Z);
  return z;
}

}  // namespace test
