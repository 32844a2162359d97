// libFuzzer target: the partition + split + pieces pipeline on random small tet meshes.
//
// The input (through FuzzedDataProvider) picks a block of up to 2 x 2 x 3 cubes, which cubes are
// present (so the body may be several parts, or parts joined only by an edge or a vertex), a
// jitter of every node, a scale (1 mm to 1 km), then either random owners per node or random
// fracture points (with random scales) partitioned by NodePartition (some removed again, to
// exercise its undo), the cut placement, the clamp and the minimum piece volume. Checked:
//   - NodePartition's owners are the brute-force nearest (scaled) points, ties to the earlier;
//   - the pieces' volumes sum to the body's (relative 1e-9), each piece's volume is its tets';
//   - every piece surface is closed (watertight), consistently oriented and outward, and encloses
//     the piece's volume;
//   - no piece tet is inverted, every coordinate is finite, the crack area is finite and >= 0.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <array>
#include <vector>

#include "fracture/fem/mass_properties.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/pieces/build_pieces.hpp"
#include "fracture/split/node_partition.hpp"
#include "fuzz_checks.hpp"

namespace {

using Vec3 = Eigen::Vector3d;

// Closed and consistently oriented (watertight): every directed edge (a, b) of the faces is
// matched by as many (b, a), no face repeats a vertex, and the enclosed volume is positive. Edges
// and vertices shared by more than one fan are allowed: the random bodies below (cubes removed
// from a block) have such edges and vertices themselves, and their pieces inherit them.
bool surface_ok(const fracture::TriMesh<double>& s, double& volume) {
  const int F = s.num_faces(), V = s.num_vertices();
  volume = 0;
  if (F == 0) return false;
  std::vector<std::pair<int, int>> forward, backward;
  forward.reserve(static_cast<size_t>(3 * F));
  backward.reserve(static_cast<size_t>(3 * F));
  for (int f = 0; f < F; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = s.faces(f, k), b = s.faces(f, (k + 1) % 3);
      if (a < 0 || a >= V || a == b) return false;
      forward.push_back({a, b});
      backward.push_back({b, a});
    }
    volume += s.vertices.row(s.faces(f, 0)).dot(s.vertices.row(s.faces(f, 1)).cross(s.vertices.row(s.faces(f, 2)))) / 6;
  }
  std::sort(forward.begin(), forward.end());
  std::sort(backward.begin(), backward.end());
  return forward == backward && volume > 0;
}

double mesh_volume(const fracture::TetMesh<double>& m) {
  double v = 0;
  for (int t = 0; t < m.num_tets(); ++t)
    v += fracture::tet_signed_volume<double>(m.nodes.row(m.tets(t, 0)), m.nodes.row(m.tets(t, 1)), m.nodes.row(m.tets(t, 2)),
                                             m.nodes.row(m.tets(t, 3)));
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const int nx = in.ConsumeIntegralInRange(1, 2), ny = in.ConsumeIntegralInRange(1, 2), nz = in.ConsumeIntegralInRange(1, 3);
  const double scales[] = {1e-3, 1.0, 1e3};
  const double h = scales[in.ConsumeIntegralInRange(0, 2)];
  const double jitter = 0.2 * in.ConsumeProbability<double>();
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  fracture::TetMesh<double>::Nodes nodes((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        for (int a = 0; a < 3; ++a) {
          const int c[3] = {i, j, k};
          nodes(id(i, j, k), a) = h * (c[a] + jitter * (2 * in.ConsumeProbability<double>() - 1));
        }
  // Kuhn split of every present cube into six tets (conforming between cubes).
  std::vector<std::array<int, 4>> tets;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!tets.empty() && !in.ConsumeBool()) continue;  // the first cube is always present
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          std::array<int, 4> v{};
          v[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            v[static_cast<size_t>(s + 1)] = id(c[0], c[1], c[2]);
          }
          tets.push_back(v);
        }
      }
  fracture::TetMesh<double>::Tets tet_matrix(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int k = 0; k < 4; ++k) tet_matrix(static_cast<Eigen::Index>(t), k) = tets[t][static_cast<size_t>(k)];
  auto made = fracture::make_tet_mesh<double>(nodes, tet_matrix, nullptr, "fuzz mesh");
  if (!made) {  // jitter may fold a tet (inverted or overlapping): a clear refusal is all we ask
    fracture_fuzz::check_error(made.error());
    return 0;
  }
  const fracture::TetMesh<double>& mesh = made.value();
  fracture_fuzz::check_tet_mesh(mesh);
  const int N = mesh.num_nodes();
  const double body_volume = mesh_volume(mesh);

  // Owners: random per node, or the partition of random points.
  const int K = in.ConsumeIntegralInRange(1, 12);
  std::vector<Vec3> points(static_cast<size_t>(K));
  const Vec3 lo = mesh.nodes.colwise().minCoeff().transpose(), hi = mesh.nodes.colwise().maxCoeff().transpose();
  for (auto& p : points)
    for (int a = 0; a < 3; ++a) p(a) = lo(a) + (hi(a) - lo(a)) * (1.4 * in.ConsumeProbability<double>() - 0.2);
  std::vector<int> owner(static_cast<size_t>(N), 0);
  if (in.ConsumeBool()) {
    for (int n = 0; n < N; ++n) owner[static_cast<size_t>(n)] = in.ConsumeIntegralInRange(0, K - 1);
  } else {
    fracture::NodePartition<double> partition(mesh.nodes);
    std::vector<double> scale;
    std::vector<fracture::NodePartition<double>::Change> changes;
    for (int k = 0; k < K; ++k) {
      const double s = in.ConsumeBool() ? 1.0 : 0.25 + 4 * in.ConsumeProbability<double>();
      changes.clear();
      partition.add_point(points[static_cast<size_t>(k)], s, changes);
      if (k > 0 && in.ConsumeIntegralInRange(0, 3) == 0) {
        // Undo a tentative point (as fracture_body does when a point would cost too much), then re-add it.
        const std::vector<int> before_undo = partition.owners();
        partition.remove_last_point(changes);
        changes.clear();
        partition.add_point(points[static_cast<size_t>(k)], s, changes);
        FRACTURE_FUZZ_CHECK(partition.owners() == before_undo);
      }
      scale.push_back(s);
    }
    for (int n = 0; n < N; ++n) {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k) {
        const double d = scale[static_cast<size_t>(k)] * (mesh.nodes.row(n).transpose() - points[static_cast<size_t>(k)]).norm();
        if (d < best_d) best_d = d, best = k;
      }
      const int got = partition.owner(n);
      FRACTURE_FUZZ_CHECK(got >= 0 && got < K, "node " + std::to_string(n));
      // The partition computes the same products in the same order: the owner must be the
      // brute-force one, or one at exactly the same distance.
      const double got_d = scale[static_cast<size_t>(got)] * (mesh.nodes.row(n).transpose() - points[static_cast<size_t>(got)]).norm();
      FRACTURE_FUZZ_CHECK(got == best || got_d == best_d, "node " + std::to_string(n));
      owner[static_cast<size_t>(n)] = got;
    }
  }

  fracture::PieceSettings settings;
  settings.split.placement = in.ConsumeBool() ? fracture::CutPlacement::Bisector : fracture::CutPlacement::Midpoint;
  settings.split.clamp = in.ConsumeBool() ? 0.1 : 0.25 * in.ConsumeProbability<double>();
  settings.min_volume = in.ConsumeBool() ? 0.0 : 0.3 * body_volume * in.ConsumeProbability<double>();
  settings.density = 2500;
  const auto set = fracture::build_pieces(
      mesh, owner, [&](int o) { return points[static_cast<size_t>(o)]; }, settings);

  FRACTURE_FUZZ_CHECK(!set.pieces.empty());
  FRACTURE_FUZZ_CHECK(std::isfinite(set.crack_area) && set.crack_area >= 0, std::to_string(set.crack_area));
  double total = 0;
  for (size_t i = 0; i < set.pieces.size(); ++i) {
    const auto& piece = set.pieces[i];
    const std::string name = "piece " + std::to_string(i);
    FRACTURE_FUZZ_CHECK(piece.mesh.num_tets() > 0, name);
    FRACTURE_FUZZ_CHECK(piece.mesh.nodes.allFinite() && piece.surface.vertices.allFinite(), name);
    FRACTURE_FUZZ_CHECK(piece.owner >= 0 && piece.owner < K, name);
    for (int t = 0; t < piece.mesh.num_tets(); ++t)
      for (int k = 0; k < 4; ++k) FRACTURE_FUZZ_CHECK(piece.mesh.tets(t, k) >= 0 && piece.mesh.tets(t, k) < piece.mesh.num_nodes(), name);
    FRACTURE_FUZZ_CHECK(fracture::tet_quality(piece.mesh).inverted == 0, name);
    const double v = mesh_volume(piece.mesh);
    FRACTURE_FUZZ_CHECK(std::abs(v - piece.volume) <= 1e-9 * body_volume, name);
    FRACTURE_FUZZ_CHECK(std::abs(piece.mass.volume - piece.volume) <= 1e-9 * body_volume, name);
    FRACTURE_FUZZ_CHECK(piece.surface.tags.size() == piece.surface.num_faces(), name);
    FRACTURE_FUZZ_CHECK(static_cast<int>(piece.surface_parent_tet.size()) == piece.surface.num_faces(), name);
    double surface_volume = 0;
    FRACTURE_FUZZ_CHECK(surface_ok(piece.surface, surface_volume), name + " surface not closed/oriented/outward");
    FRACTURE_FUZZ_CHECK(std::abs(surface_volume - piece.volume) <= 1e-9 * body_volume, name + " surface volume");
    total += piece.volume;
  }
  FRACTURE_FUZZ_CHECK(std::abs(total - body_volume) <= 1e-9 * body_volume, std::to_string(total) + " vs " + std::to_string(body_volume));
  return 0;
}
