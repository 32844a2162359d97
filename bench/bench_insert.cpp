// bench_insert: what creating debris bodies costs the game thread, per engine adapter (Bullet,
// ODE): `--bodies` random convex pieces of 1-10 cm (16-32 hull vertices) created into a world
// with a ground plane, from ready hulls (RigidBodyDesc::hulls, as FractureSystem computes them on
// its workers) and from point clouds (RigidBodyDesc::parts: the adapter computes the hulls), each
// through one World::create_bodies call (which also removes the broken parent) and one by one
// (destroy_body, then create_body per piece). Prints microseconds per body, the median of
// `--runs` runs (each into a fresh world; only the creation calls are timed), and ends with one
// JSON line.
//
// The pieces are one fracture's: packed on a 5 cm grid (neighbours overlap), one sibling group,
// small debris. Each piece's cloud is n points on a random ellipsoid (its hull vertices, n in
// 16..32) plus n points inside it, as a piece's surface mesh carries points that are not hull
// vertices. Its ready hulls are made (untimed) from that cloud with the adapters' own hull code:
// for ODE the cloud's hull (margin 0), for Bullet that hull shrunk by the margin
// (fracture::bullet::shrink_hull; the shrink splits vertices where more than three faces meet, so
// these have up to 48); both with btConvexHullComputer's faces.
//
// Usage: bench_insert [--bodies 200] [--runs 9] [--seed 1]
// Not a test: it measures, never asserts.
#include <CLI/CLI.hpp>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "fracture/bullet/bullet_world.hpp"
#include "fracture/bullet/convex_shape.hpp"
#include "fracture/ode/ode_world.hpp"
#include "fracture/detail/statistics.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using fracture::BodyId;
using fracture::ConvexHull;
using fracture::RigidBodyDesc;

using fracture::detail::median;

struct Piece {
  std::vector<Vec3> cloud;
  Vec3 semi_axes;
};

// n points on an ellipsoid of semi-axes in [size/4, size/2] and n inside it.
Piece random_piece(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  Piece p;
  p.semi_axes = 0.5 * size * Vec3(0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng));
  const int n = 16 + int(rng() % 17);
  for (int i = 0; i < 2 * n; ++i) {
    const double x = g(rng), y = g(rng), z = g(rng);
    const double r = i < n ? 1.0 : 0.5 * std::cbrt(u(rng));
    p.cloud.push_back(r * Vec3(x, y, z).normalized().cwiseProduct(p.semi_axes));
  }
  return p;
}

// The hull of `points` as a ConvexHull (btConvexHullComputer's faces, Newell normals, offsets
// through the furthest vertex) with the given margin; its inner radius is the nearest plane's
// offset + the margin.
ConvexHull ready_hull(const std::vector<Vec3>& points, double margin) {
  btConvexHullComputer hull;
  hull.compute(points[0].data(), int(sizeof(Vec3)), int(points.size()), 0, 0);
  ConvexHull h;
  for (int v = 0; v < hull.vertices.size(); ++v) h.vertices.push_back(points[std::size_t(hull.original_vertex_index[v])]);
  h.margin = margin;
  h.inner_radius = INFINITY;
  for (int f = 0; f < hull.faces.size(); ++f) {
    h.face_offsets.push_back(int(h.face_vertices.size()));
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    do {
      h.face_vertices.push_back(e->getTargetVertex());
      e = e->getNextEdgeOfFace();
    } while (e != first);
    Vec3 n = Vec3::Zero();
    for (std::size_t k = std::size_t(h.face_offsets.back()); k < h.face_vertices.size(); ++k) {
      const std::size_t next = k + 1 < h.face_vertices.size() ? k + 1 : std::size_t(h.face_offsets.back());
      n += h.vertices[std::size_t(h.face_vertices[k])].cross(h.vertices[std::size_t(h.face_vertices[next])]);
    }
    n.normalize();
    double w = -INFINITY;
    for (const Vec3& v : h.vertices) w = std::max(w, n.dot(v));
    h.planes.emplace_back(n.x(), n.y(), n.z(), w);
    h.inner_radius = std::min(h.inner_radius, w + margin);
  }
  h.face_offsets.push_back(int(h.face_vertices.size()));
  return h;
}

// Piece i of one fracture: on a 5 cm grid in a block 1 m above the ground (neighbours overlap,
// as a body's pieces do), all in one sibling group.
RigidBodyDesc piece_desc(const Piece& p, int i, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  RigidBodyDesc d;
  const Vec3& a = p.semi_axes;
  d.mass = 2500 * 4.0 / 3 * M_PI * a.prod();
  const Vec3 s = a.cwiseProduct(a);
  d.principal_inertia = d.mass / 5 * Vec3(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());  // the ellipsoid's
  d.position = 0.05 * Vec3(i % 6, (i / 6) % 6, i / 36) + Vec3(0, 0, 1);
  const double angle = 3 * u(rng), x = u(rng), y = u(rng);  // in this order on every compiler
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Vec3(x, y, 1).normalized()));
  d.sibling_group = 1;
  d.small_debris = true;
  return d;
}

struct Descs {
  std::vector<RigidBodyDesc> ready, cloud;
  int min_vertices = 1000, max_vertices = 0;
};

// The same pieces as ready hulls (shrunk as Bullet's adapter would with `shrink`, else margin 0)
// and as clouds.
Descs make_descs(int bodies, unsigned seed, const fracture::bullet::HullSettings* shrink) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Descs out;
  for (int i = 0; i < bodies; ++i) {
    const Piece p = random_piece(rng, 0.01 * std::pow(10.0, u(rng)));
    RigidBodyDesc d = piece_desc(p, i, rng);
    d.parts = {p.cloud};
    out.cloud.push_back(d);
    d.parts.clear();
    if (shrink) {
      const fracture::bullet::ShrunkHull s = fracture::bullet::shrink_hull(p.cloud, *shrink);
      d.hulls = {ready_hull(s.vertices, s.margin)};
      d.hulls[0].inner_radius = s.origin_inner_radius;
    } else {
      d.hulls = {ready_hull(p.cloud, 0)};
    }
    out.min_vertices = std::min(out.min_vertices, d.hulls[0].num_vertices());
    out.max_vertices = std::max(out.max_vertices, d.hulls[0].num_vertices());
    out.ready.push_back(std::move(d));
  }
  return out;
}

using Clock = std::chrono::steady_clock;

// Microseconds per body to create `descs` (and remove a parent) into a fresh world.
template <class MakeWorld>
double us_per_body(const MakeWorld& make_world, const std::vector<RigidBodyDesc>& descs, bool batch) {
  std::vector<BodyId> ids(descs.size());
  auto world = make_world();
  const BodyId parent = world->create_body(descs.front());
  const auto t0 = Clock::now();
  if (batch) {
    world->create_bodies(descs.data(), descs.size(), parent, ids.data());
  } else {
    world->destroy_body(parent);
    for (std::size_t i = 0; i < descs.size(); ++i) ids[i] = world->create_body(descs[i]);
  }
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / double(descs.size());
  for (BodyId id : ids)
    if (!id.valid()) std::fprintf(stderr, "bench_insert: a body was refused\n");
  return us;
}

struct Figures {
  double ready = 0, cloud = 0, ready_one_by_one = 0, cloud_one_by_one = 0;
};

// Medians over runs; each run measures the four cases in turn, batch and one by one alternately
// first (the first of a pair measured about 8 % slower either way), after one unrecorded run,
// which pays for the process's first touch of its heap.
template <class MakeWorld>
Figures measure(const char* engine, const MakeWorld& make_world, const Descs& d, int runs) {
  std::vector<double> t[4];  // ready batch, ready one by one, cloud batch, cloud one by one
  for (int r = -1; r < runs; ++r) {
    for (int k : r % 2 ? std::vector<int>{1, 0, 3, 2} : std::vector<int>{0, 1, 2, 3}) {
      const double us = us_per_body(make_world, k < 2 ? d.ready : d.cloud, k % 2 == 0);
      if (r >= 0) t[k].push_back(us);
    }
  }
  const Figures f{median(t[0]), median(t[2]), median(t[1]), median(t[3])};
  std::printf("%-6s ready hulls (%d-%d vertices): %7.1f us/body create_bodies, %7.1f one by one\n", engine, d.min_vertices, d.max_vertices, f.ready,
              f.ready_one_by_one);
  std::printf("%-6s point clouds:                 %7.1f us/body create_bodies, %7.1f one by one (%.0fx ready)\n", engine, f.cloud, f.cloud_one_by_one,
              f.cloud / f.ready);
  return f;
}

void print_json(const char* engine, const Figures& f, bool last) {
  std::printf(
      "\"%s\":{\"ready_us_per_body\":%.2f,\"cloud_us_per_body\":%.2f,\"ready_one_by_one_us_per_body\":%.2f,"
      "\"cloud_one_by_one_us_per_body\":%.2f}%s",
      engine, f.ready, f.cloud, f.ready_one_by_one, f.cloud_one_by_one, last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Cost of creating debris bodies from ready hulls and from point clouds (Bullet, ODE)"};
  int bodies = 200, runs = 9;
  unsigned seed = 1;
  app.add_option("--bodies", bodies, "Pieces created per run");
  app.add_option("--runs", runs, "Runs per figure (medians)");
  app.add_option("--seed", seed, "Random seed of the pieces");
  CLI11_PARSE(app, argc, argv);
  bodies = std::max(1, bodies);
  runs = std::max(1, runs);

  auto bullet_world = [] {
    auto w = fracture::bullet::BulletWorld::make_default();
    w->add_ground_plane({0, 0, 1}, 0);
    return w;
  };
  auto ode_world = [] {
    auto w = fracture::ode::OdeWorld::make_default();
    w->add_ground_plane();
    return w;
  };
  const fracture::bullet::HullSettings bullet_hull = fracture::bullet::BodySettings{}.hull;
  std::printf("bench_insert: %d debris bodies of 1-10 cm per run, median of %d runs\n", bodies, runs);
  const Figures b = measure("bullet", bullet_world, make_descs(bodies, seed, &bullet_hull), runs);
  const Figures o = measure("ode", ode_world, make_descs(bodies, seed, nullptr), runs);
  std::printf("{");
  print_json("bullet", b, false);
  print_json("ode", o, true);
  std::printf(",\"bodies\":%d,\"runs\":%d}\n", bodies, runs);
}
