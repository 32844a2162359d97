#include <catch2/catch.hpp>

#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/mesh/tet_mesh.hpp"

using fracture::TetMesh;

namespace {
// A unit cube split into six tets around the diagonal (0,0,0)-(1,1,1) (Kuhn triangulation).
TetMesh<double> kuhn_cube() {
  TetMesh<double> m;
  m.nodes.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.nodes.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  const int paths[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  m.tets.resize(6, 4);
  for (int t = 0; t < 6; ++t) {
    const int a = paths[t][0], b = a | paths[t][1];
    m.tets.row(t) << 0, a, b, 7;
    const Eigen::Vector3d p0 = m.nodes.row(0), p1 = m.nodes.row(a), p2 = m.nodes.row(b), p3 = m.nodes.row(7);
    if (fracture::tet_signed_volume(p0, p1, p2, p3) < 0) std::swap(m.tets(t, 1), m.tets(t, 2));
  }
  return m;
}
}  // namespace

TEST_CASE("kTetFaces are outward for a positive tet", "[mesh]") {
  const Eigen::Vector3d p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  REQUIRE(fracture::tet_signed_volume(p[0], p[1], p[2], p[3]) == Approx(1.0 / 6.0));
  for (int f = 0; f < 4; ++f) {
    const auto& face = fracture::kTetFaces[f];
    const Eigen::Vector3d n = (p[face[1]] - p[face[0]]).cross(p[face[2]] - p[face[0]]);
    CHECK(n.dot(p[f] - p[face[0]]) < 0);  // the opposite node is behind the face
  }
}

TEST_CASE("Topology of a Kuhn cube: 12 boundary triangles, outward, closed", "[mesh]") {
  TetMesh<double> m = kuhn_cube();
  REQUIRE(m.update_topology() == 0);
  REQUIRE(m.boundary_faces.rows() == 12);
  // Interior faces: 6 tets * 4 faces = 24 = 12 boundary + 2 * 6 interior.
  int matched = 0;
  for (int t = 0; t < 6; ++t)
    for (int f = 0; f < 4; ++f) matched += m.neighbors(t, f) >= 0;
  CHECK(matched == 12);
  // Divergence theorem on the boundary gives the volume only if every face is outward.
  double volume = 0;
  for (int b = 0; b < m.boundary_faces.rows(); ++b) {
    const Eigen::Vector3d a = m.nodes.row(m.boundary_faces(b, 0)), c = m.nodes.row(m.boundary_faces(b, 1)), d = m.nodes.row(m.boundary_faces(b, 2));
    volume += a.dot(c.cross(d)) / 6.0;
  }
  CHECK(volume == Approx(1.0).epsilon(1e-14));
  const auto q = fracture::tet_quality(m);
  CHECK(q.volume == Approx(1.0).epsilon(1e-14));
  CHECK(q.inverted == 0);
  CHECK(q.min_dihedral_deg == Approx(45.0));
  CHECK(q.max_dihedral_deg == Approx(90.0));
}

TEST_CASE("Dihedral angles of the regular tet are acos(1/3)", "[mesh]") {
  const Eigen::Vector3d a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  const auto angles = fracture::tet_dihedral_angles(a, b, c, d);
  for (int e = 0; e < 6; ++e) CHECK(angles(e) == Approx(std::acos(1.0 / 3.0)));
}

TEST_CASE("Topology of meshes with more than 2^21 nodes (the wide-key path)", "[mesh]") {
  TetMesh<double> small = kuhn_cube(), big;
  const int offset = 1 << 21;
  big.nodes = TetMesh<double>::Nodes::Zero(offset + 8, 3);
  big.nodes.bottomRows(8) = small.nodes;
  big.tets = small.tets.array() + offset;
  REQUIRE(small.update_topology() == 0);
  REQUIRE(big.update_topology() == 0);
  CHECK(big.neighbors == small.neighbors);
  REQUIRE(big.boundary_faces.rows() == small.boundary_faces.rows());
  CHECK(big.boundary_faces == (small.boundary_faces.array() + offset).matrix());
}
