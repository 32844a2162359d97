// The four-case split of a single tet, both cut placements: volumes, closed regions, cracks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "fracture/split/tet_split.hpp"

using Vec3 = Eigen::Vector3d;
using fracture::CutPlacement;

namespace {

struct Region {
  double volume = 0;
  std::map<std::array<int, 3>, int> faces;                    // sorted face -> sub-tets using it
  std::map<std::array<int, 3>, std::array<int, 3>> oriented;  // sorted face -> as its sub-tet has it
};

// The faces of a region used by one of its sub-tets form its boundary: the directed edges of
// that boundary must pair up (closed and consistently oriented).
bool closed(const Region& r) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& [key, count] : r.faces) {
    if (count != 1) continue;
    const auto& f = r.oriented.at(key);
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges)
    if (n != 1 || edges.count({e.second, e.first}) == 0) return false;
  return !edges.empty();
}

}  // namespace

TEST_CASE("Each split case keeps the volume and gives closed regions", "[split]") {
  const CutPlacement placement = GENERATE(CutPlacement::Midpoint, CutPlacement::Bisector);
  const std::array<int, 4> pattern =
      GENERATE(std::array<int, 4>{0, 0, 0, 1}, std::array<int, 4>{1, 0, 0, 0}, std::array<int, 4>{0, 0, 1, 1}, std::array<int, 4>{0, 1, 0, 1},
               std::array<int, 4>{0, 0, 1, 2}, std::array<int, 4>{2, 1, 0, 0}, std::array<int, 4>{0, 1, 2, 3}, std::array<int, 4>{3, 1, 0, 2});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  // Many trials: Bisector cut points land anywhere in their clamping ranges, and a cone that is
  // not star-shaped shows only for some of them (overlapping sub-tets sum to more than the tet).
  for (int trial = 0; trial < 300; ++trial) {
    std::array<Vec3, 4> x = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    for (auto& p : x) p += 0.3 * Vec3(U(rng), U(rng), U(rng));
    if (fracture::tet_signed_volume(x[0], x[1], x[2], x[3]) < 0) std::swap(x[2], x[3]);
    // Owner points: near the nodes they own, as a partition would have them.
    std::array<Vec3, 4> points;
    for (int o = 0; o < 4; ++o) points[o] = Vec3(U(rng), U(rng), U(rng));
    for (int i = 0; i < 4; ++i) points[pattern[i]] = x[i] + 0.2 * Vec3(U(rng), U(rng), U(rng));
    // Global ids in every order: they pick the faces' diagonals and the cones' apexes.
    std::array<int, 4> ids = {7, 40, 99, 123};
    std::shuffle(ids.begin(), ids.end(), rng);
    fracture::TetSplit<double> split;
    fracture::SplitSettings settings;
    settings.placement = placement;
    fracture::split_tet<double>(
        5, ids, x, pattern, [&](int o) { return points[o]; }, settings, split);

    const double volume = fracture::tet_signed_volume(x[0], x[1], x[2], x[3]);
    std::map<int, Region> regions;
    double sum = 0;
    for (int t = 0; t < split.num_sub_tets; ++t) {
      const auto& st = split.sub_tets[t];
      const auto& P = split.points;
      const double v =
          fracture::tet_signed_volume(P[st.points[0]].position, P[st.points[1]].position, P[st.points[2]].position, P[st.points[3]].position);
      REQUIRE(v > 0);
      sum += v;
      Region& r = regions[st.owner];
      r.volume += v;
      for (const auto& f : fracture::kTetFaces) {
        std::array<int, 3> face = {st.points[f[0]], st.points[f[1]], st.points[f[2]]};
        std::array<int, 3> key = face;
        std::sort(key.begin(), key.end());
        ++r.faces[key];
        r.oriented[key] = face;
      }
    }
    CHECK(sum == Approx(volume).epsilon(1e-12));
    std::set<int> distinct(pattern.begin(), pattern.end());
    CHECK(regions.size() == distinct.size());
    for (const auto& [owner, region] : regions) {
      CHECK(region.volume > 0);
      CHECK(closed(region));
    }
    // Every crack triangle is a face of exactly one sub-tet of each of its two owners, facing
    // out of its owner's.
    std::map<int, std::map<std::array<int, 3>, std::array<int, 3>>> expected;  // owner -> its boundary, as listed
    auto list = [&](int o, const std::array<int, 3>& t) {
      std::array<int, 3> key = t;
      std::sort(key.begin(), key.end());
      CHECK(expected[o].count(key) == 0);
      expected[o][key] = t;
    };
    for (int k = 0; k < split.num_cracks; ++k) {
      const auto& c = split.cracks[k];
      CHECK(c.area == Approx(split.triangle_area(c.points)).epsilon(1e-14));
      list(c.owner, c.points);
      list(c.other, {c.points[0], c.points[2], c.points[1]});
    }
    // The face triangles tile every face of the parent, facing out of it.
    std::array<double, 4> face_area{};
    for (int k = 0; k < split.num_face_triangles; ++k) {
      const auto& ft = split.face_triangles[k];
      const auto& fv = fracture::kTetFaces[ft.face];
      const Vec3 n = (x[fv[1]] - x[fv[0]]).cross(x[fv[2]] - x[fv[0]]);
      const auto& P = split.points;
      const Vec3 m = (P[ft.points[1]].position - P[ft.points[0]].position).cross(P[ft.points[2]].position - P[ft.points[0]].position);
      CHECK(m.dot(n) > 0);
      for (int p : ft.points) CHECK(std::abs(n.normalized().dot(P[p].position - x[fv[0]])) < 1e-12);
      face_area[ft.face] += m.norm() / 2;
      list(ft.owner, ft.points);
    }
    for (int f = 0; f < 4; ++f) {
      const auto& fv = fracture::kTetFaces[f];
      CHECK(face_area[f] == Approx((x[fv[1]] - x[fv[0]]).cross(x[fv[2]] - x[fv[0]]).norm() / 2).epsilon(1e-12));
    }
    // ... and with the crack triangles they are each region's whole boundary, as oriented there.
    for (const auto& [owner, region] : regions) {
      std::map<std::array<int, 3>, std::array<int, 3>> boundary;
      for (const auto& [key, count] : region.faces)
        if (count == 1) boundary[key] = region.oriented.at(key);
      CHECK(boundary.size() == expected[owner].size());
      for (const auto& [key, face] : boundary) {
        REQUIRE(expected[owner].count(key) == 1);
        const auto& listed = expected[owner][key];
        // The same cyclic order.
        const bool same = (face == listed) || (face == std::array<int, 3>{listed[1], listed[2], listed[0]}) ||
                          (face == std::array<int, 3>{listed[2], listed[0], listed[1]});
        CHECK(same);
      }
    }
    CHECK(split.crack_area() > 0);
    // The point loop's crack area is split_tet's, bit for bit.
    CHECK(fracture::split_crack_area<double>(
              ids, x, pattern, [&](int o) { return points[o]; }, settings) == split.crack_area());
    // Only four owners need an interior point. Sub-tets and crack triangles: 1+3 4 and 1, 2+2 6
    // and 2, 2+1+1 12 and 5, 1+1+1+1 24 and 12.
    const size_t owners = distinct.size();
    const bool one_apart = owners == 2 && std::count(pattern.begin(), pattern.end(), pattern[0]) != 2;
    const int expected_points[] = {0, 0, one_apart ? 4 + 3 : 4 + 4, 4 + 5 + 2, 4 + 6 + 4 + 1};  // nodes, edges, faces, interior
    const int expected_sub_tets[] = {0, 0, one_apart ? 4 : 6, 12, 24};
    const int expected_cracks[] = {0, 0, one_apart ? 1 : 2, 5, 12};
    CHECK(split.num_points == expected_points[owners]);
    CHECK(split.num_sub_tets == expected_sub_tets[owners]);
    CHECK(split.num_cracks == expected_cracks[owners]);
    CHECK((split.points[split.num_points - 1].key.kind == fracture::SplitPointKind::Interior) == (owners == 4));
  }
}

TEST_CASE("Bisector cuts of a 1+3 tet are planar and on the bisector", "[split]") {
  const std::array<Vec3, 4> x = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  // Owner 0 holds node 0, owner 1 the rest; the bisector plane x + y + z = 0.45 cuts the three
  // edges at node 0 inside the clamping range.
  const Vec3 pa(-0.3, -0.3, -0.3), pb(0.6, 0.6, 0.6);
  fracture::TetSplit<double> split;
  fracture::SplitSettings settings;
  settings.placement = CutPlacement::Bisector;
  fracture::split_tet<double>(
      0, {0, 1, 2, 3}, x, {0, 1, 1, 1}, [&](int o) { return o == 0 ? pa : pb; }, settings, split);
  const Vec3 n = (pb - pa).normalized();
  const double d = n.dot((pa + pb) / 2);
  for (int k = 0; k < split.num_cracks; ++k)
    for (int p : split.cracks[k].points) CHECK(std::abs(split.points[p].position.dot(n) - d) < 1e-12);
}
