// convex_parts: nearly convex parts for collision hulls; surface_mass_properties agrees with the tets.
#include <catch2/catch.hpp>

#include "../fem/box_mesh.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/pieces/convex_parts.hpp"

namespace {

// An L: a 2 x 2 x 1 block of unit cells with the cell x > 1, z > 0.5 removed... built as the
// union of a 2 x 1 x 0.5 slab and a 1 x 1 x 1 tower, from one structured mesh by dropping tets.
fracture::TetMesh<double> l_shape() {
  fracture::TetMesh<double> box = fracture::test::box_mesh(8, 4, 8, 2, 1, 2);
  std::vector<int> keep;
  for (int t = 0; t < box.num_tets(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += box.nodes.row(box.tets(t, k)).transpose() / 4;
    if (!(c.x() > 0.5 && c.z() > 0.5)) keep.push_back(t);
  }
  fracture::TetMesh<double> l;
  l.nodes = box.nodes;
  l.tets.resize(static_cast<int>(keep.size()), 4);
  for (size_t i = 0; i < keep.size(); ++i) l.tets.row(static_cast<int>(i)) = box.tets.row(keep[i]);
  return l;
}

}  // namespace

TEST_CASE("A box is one convex part holding all its nodes", "[pieces][parts]") {
  const fracture::TetMesh<double> box = fracture::test::box_mesh(4, 3, 2, 1, 0.7, 0.3);
  const auto parts = fracture::convex_parts(box);
  REQUIRE(parts.points.size() == 1);
  CHECK(parts.outside_fraction[0] == 0);
  CHECK(static_cast<int>(parts.points[0].size()) == box.num_nodes());
}

TEST_CASE("An L-shaped body is cut into parts that are each nearly convex and cover every tet once", "[pieces][parts]") {
  const fracture::TetMesh<double> l = l_shape();
  fracture::ConvexPartsSettings settings;
  const auto parts = fracture::convex_parts(l, settings);
  REQUIRE(parts.points.size() >= 2);
  REQUIRE(static_cast<int>(parts.points.size()) <= settings.max_parts);
  std::vector<int> seen(static_cast<size_t>(l.num_tets()), 0);
  for (const auto& part : parts.tets)
    for (int t : part) ++seen[static_cast<size_t>(t)];
  CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
  for (double f : parts.outside_fraction) CHECK(f <= settings.max_outside_fraction);
  // The whole L measured the same way is clearly concave.
  fracture::Rng rng(1);
  std::vector<int> all(static_cast<size_t>(l.num_tets()));
  std::iota(all.begin(), all.end(), 0);
  CHECK(fracture::detail::outside_fraction(l, all, 256, rng) > 0.1);
  // Deterministic.
  CHECK(fracture::convex_parts(l, settings).tets == parts.tets);
}

TEST_CASE("A part budget of one gives the whole body as one part", "[pieces][parts]") {
  fracture::ConvexPartsSettings settings;
  settings.max_parts = 1;
  CHECK(fracture::convex_parts(l_shape(), settings).points.size() == 1);
}

TEST_CASE("surface_mass_properties of a tet mesh's boundary equals mass_properties of the tets", "[pieces][mass]") {
  fracture::TetMesh<double> box = fracture::test::box_mesh(3, 2, 4, 1.5, 0.5, 2);
  box.nodes.rowwise() += Eigen::RowVector3d(10, -3, 2);  // away from the origin
  fracture::TriMesh<double> surface;
  surface.vertices = box.nodes;
  surface.faces = box.boundary_faces;
  const auto tets = fracture::mass_properties(box, 2500.0);
  const auto surf = fracture::surface_mass_properties(surface, 2500.0);
  CHECK(surf.mass == Approx(tets.mass).epsilon(1e-12));
  CHECK(surf.mass == Approx(2500.0 * 1.5 * 0.5 * 2).epsilon(1e-12));
  CHECK((surf.center - tets.center).norm() < 1e-12);
  CHECK((surf.inertia - tets.inertia).norm() < 1e-9 * tets.inertia.norm());
}
