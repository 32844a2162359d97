// Piece assembly corner cases: connectivity only through faces, merging of small pieces.
#include <catch2/catch.hpp>

#include "fracture/pieces/build_pieces.hpp"
#include "fracture_checks.hpp"

using Vec3 = Eigen::Vector3d;

TEST_CASE("Tets of one owner joined only by an edge or a vertex are separate pieces", "[pieces]") {
  fracture::TetMesh<double> mesh;
  // Two tets sharing the edge (0,1) only, and a third touching the second at vertex 5 only.
  mesh.nodes.resize(9, 3);
  mesh.nodes << 0, 0, 0, 1, 0, 0, 0.5, 1, 0.2, 0.5, 0.3, 1, 0.5, -1, 0.2, 0.5, -0.3, -1, 0.5, -0.3, -2, 1.5, -0.3, -2, 0.5, 0.7, -2;
  mesh.tets.resize(3, 4);
  mesh.tets << 0, 1, 2, 3, 0, 1, 4, 5, 5, 6, 7, 8;
  for (int t = 0; t < 3; ++t) {
    const Vec3 a = mesh.nodes.row(mesh.tets(t, 0)), b = mesh.nodes.row(mesh.tets(t, 1)), c = mesh.nodes.row(mesh.tets(t, 2)),
               d = mesh.nodes.row(mesh.tets(t, 3));
    if (fracture::tet_signed_volume(a, b, c, d) < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
  }
  REQUIRE(mesh.update_topology() == 0);
  const std::vector<int> owner(9, 0);
  auto set = fracture::build_pieces(
      mesh, owner, [](int) { return Vec3::Zero(); }, fracture::PieceSettings{});
  REQUIRE(set.pieces.size() == 3);
  for (const auto& piece : set.pieces) {
    CHECK(piece.mesh.num_tets() == 1);
    CHECK(fracture_test::surface_ok(piece.surface));
  }
  CHECK(set.crack_area == 0);
}

TEST_CASE("A piece under the minimum volume is merged into its neighbour and its crack disappears", "[pieces]") {
  // Two tets sharing a face; node 4 alone belongs to owner 1, so tet 1 is split and owner 1
  // holds a small corner of it.
  fracture::TetMesh<double> mesh;
  mesh.nodes.resize(5, 3);
  mesh.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  mesh.tets.resize(2, 4);
  mesh.tets << 0, 1, 2, 3, 1, 2, 3, 4;
  if (fracture::tet_signed_volume<double>(mesh.nodes.row(1), mesh.nodes.row(2), mesh.nodes.row(3), mesh.nodes.row(4)) < 0)
    std::swap(mesh.tets(1, 2), mesh.tets(1, 3));
  REQUIRE(mesh.update_topology() == 0);
  const std::vector<int> owner = {0, 0, 0, 0, 1};
  auto point = [](int o) { return o == 0 ? Vec3(0.2, 0.2, 0.2) : Vec3(1, 1, 1); };
  fracture::PieceSettings settings;
  auto two = fracture::build_pieces(mesh, owner, point, settings);
  REQUIRE(two.pieces.size() == 2);
  CHECK(two.crack_area > 0);
  const double small = std::min(two.pieces[0].volume, two.pieces[1].volume);
  settings.min_volume = small * 1.01;
  auto one = fracture::build_pieces(mesh, owner, point, settings);
  REQUIRE(one.pieces.size() == 1);
  CHECK(one.merged == 1);
  CHECK(one.crack_area == 0);
  CHECK(one.pieces[0].volume == Approx(two.pieces[0].volume + two.pieces[1].volume).epsilon(1e-14));
  CHECK(fracture_test::surface_ok(one.pieces[0].surface));
  for (int f = 0; f < one.pieces[0].surface.num_faces(); ++f) CHECK(one.pieces[0].surface.tags(f) == fracture::TriMesh<double>::kSurfaceTag);
}

TEST_CASE("Bisector cut points far outside a face are clamped inside it, and every piece stays closed", "[pieces][split]") {
  // Found by fuzz_pieces (12 jittered nodes of two cubes, 4 owners, Bisector cuts). The bisector
  // planes of three owners met far outside some faces; the old clamp (raise the small barycentric
  // coordinates to the clamp, renormalize) left those face points within 1e-6 of a node, their
  // sub-tets flat and the crack triangles' orientation test meaningless: two pieces' surfaces
  // were not closed (one enclosed 0.28 of its 0.59 m^3).
  fracture::TetMesh<double> mesh;
  mesh.nodes.resize(12, 3);
  mesh.nodes << 0.0062374708210395768, -0.13806706649094846, -0.036703066084289505, 1.1266759188545055, 0.12667591879040277, -0.14864284119921736,
      -0.14864284119921736, 0.85135715880078267, -0.14864284119921736, 0.85135715880078267, 0.85135715880078267, -0.14864284119921736,
      -0.14864284119921736, 1.8513571588007827, -0.14864284119921736, 0.85135715880078267, 1.8513613598316672, 0.12667591885450544,
      0.12667591885450544, 0.12667591885450544, 1.1266759188545055, 1.1266759188545055, 0.12667591885450544, 1.1266759188545055, 0.12667591885450544,
      1.1266759188545055, 1.1266759188545055, 1.1265845498407854, 1.0693984719352994, 0.82510478623830108, -0.17672576465563397, 1.9824951087565577,
      1.1853249619894834, 0.95352067809016838, 2.0513471208093703, 1.1867145662749627;
  mesh.tets.resize(12, 4);
  mesh.tets << 0, 1, 3, 9, 0, 7, 1, 9, 0, 3, 2, 9, 0, 2, 8, 9, 0, 6, 7, 9, 0, 8, 6, 9, 2, 3, 5, 11, 2, 9, 3, 11, 2, 5, 4, 11, 2, 4, 10, 11, 2, 8, 9,
      11, 2, 10, 8, 11;
  REQUIRE(mesh.update_topology() == 0);
  const std::vector<int> owner = {2, 2, 3, 2, 0, 3, 2, 3, 1, 1, 3, 2};
  const Vec3 points[] = {{1.3374604098596674, 1.4820262802285489, 1.4537860477697988},
                         {-0.43027812340262539, 2.4892299582694335, 1.4537860477697988},
                         {1.3873562555565333, 2.4892298183905455, 1.4537860477675382},
                         {0.77910213658568805, 2.4892299582694335, 1.4537860477697921}};
  double body = 0;
  for (int t = 0; t < mesh.num_tets(); ++t)
    body += fracture::tet_signed_volume<double>(mesh.nodes.row(mesh.tets(t, 0)), mesh.nodes.row(mesh.tets(t, 1)), mesh.nodes.row(mesh.tets(t, 2)),
                                                mesh.nodes.row(mesh.tets(t, 3)));
  fracture::PieceSettings settings;
  settings.split.placement = fracture::CutPlacement::Bisector;
  settings.split.clamp = 0.1;
  const double min_volume = GENERATE(0.0, 0.023245365433065362);  // the finding merged one piece
  settings.min_volume = min_volume;
  const auto set = fracture::build_pieces(
      mesh, owner, [&](int o) { return points[o]; }, settings);
  REQUIRE(set.pieces.size() >= 3);
  double total = 0;
  for (const auto& piece : set.pieces) {
    CHECK(fracture_test::surface_ok(piece.surface));
    double enclosed = 0;
    for (int f = 0; f < piece.surface.num_faces(); ++f)
      enclosed += piece.surface.vertices.row(piece.surface.faces(f, 0))
                      .dot(piece.surface.vertices.row(piece.surface.faces(f, 1)).cross(piece.surface.vertices.row(piece.surface.faces(f, 2)))) /
                  6;
    CHECK(enclosed == Approx(piece.volume).epsilon(1e-12));
    // Every sub-tet keeps a volume of the order of clamp^3 of its parent (the smallest here is 0.02 m^3).
    for (int t = 0; t < piece.mesh.num_tets(); ++t)
      CHECK(fracture::tet_signed_volume<double>(piece.mesh.nodes.row(piece.mesh.tets(t, 0)), piece.mesh.nodes.row(piece.mesh.tets(t, 1)),
                                                piece.mesh.nodes.row(piece.mesh.tets(t, 2)), piece.mesh.nodes.row(piece.mesh.tets(t, 3))) > 1e-8);
    total += piece.volume;
  }
  CHECK(total == Approx(body).epsilon(1e-12));
}
