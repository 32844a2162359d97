// bench_hulls: collision hulls of real pieces, collision_hull (Qhull, fracture/pieces/collision_hull.hpp)
// against the Bullet adapter's shrink_hull (btConvexHullComputer). Spot is fractured into about
// --pieces pieces; each piece's nodes, in its body frame (centre of mass, principal axes, as
// piece_shape gives them), is one cloud. Per piece: the median CPU time (this thread's clock: the
// machine is shared) of --runs rounds in which the methods take turns, then the distribution over
// pieces. Volumes against the exact hull of the cloud: the polytope's, and the collision
// surface's (polytope + margin, Steiner's formula V + m A + m^2 M + 4/3 pi m^3).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <stdexcept>
#include <vector>

#include <LinearMath/btConvexHullComputer.h>

#include "common/json_line.hpp"
#include "fracture/bullet/convex_shape.hpp"
#include "fracture/break_body.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/pieces/collision_hull.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using fracture::ConvexHull;

// The p-quantile (nearest rank) of v.
double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}
double median(const std::vector<double>& v) { return quantile(v, 0.5); }

// This thread's CPU time (us): unlike the wall clock, it does not count the time other processes
// take the core (the benchmark machine is shared).
double cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

// Median CPU time (us) of each method over `runs` rounds, the methods taking turns so that they
// see the same machine load, in reverse order every other round (a method that always followed
// the same one would inherit its warm caches).
std::vector<double> median_us(int runs, const std::vector<std::function<void()>>& methods) {
  std::vector<std::vector<double>> t(methods.size());
  for (int r = 0; r < runs; ++r)
    for (size_t k = 0; k < methods.size(); ++k) {
      const size_t m = r % 2 ? methods.size() - 1 - k : k;
      const double t0 = cpu_us();
      methods[m]();
      t[m].push_back(cpu_us() - t0);
    }
  std::vector<double> out;
  for (const auto& tm : t) out.push_back(median(tm));
  return out;
}

// Volume (m^3) of the polytope and of its collision surface (swept by a sphere of its margin):
// Steiner's formula V + m A + m^2 M + 4/3 pi m^3, M = sum over edges of length x exterior angle / 2.
struct Volumes {
  double polytope = 0, surface = 0;
};
Volumes volumes(const ConvexHull& h) {
  double six_v = 0, area = 0, mean = 0;
  std::map<std::pair<int, int>, int> edge_face;  // directed edge -> its face
  const Vec3 o = h.vertices[0];
  for (int f = 0; f < h.num_faces(); ++f) {
    const int begin = h.face_offsets[static_cast<size_t>(f)], count = h.face_offsets[static_cast<size_t>(f) + 1] - begin;
    auto v = [&](int k) { return h.vertices[static_cast<size_t>(h.face_vertices[static_cast<size_t>(begin + k % count)])]; };
    for (int k = 1; k + 1 < count; ++k) {
      const Vec3 c = (v(k) - v(0)).cross(v(k + 1) - v(0));
      six_v += (v(0) - o).dot(c);
      area += c.norm() / 2;
    }
    for (int k = 0; k < count; ++k)
      edge_face[{h.face_vertices[static_cast<size_t>(begin + k)], h.face_vertices[static_cast<size_t>(begin + (k + 1) % count)]}] = f;
  }
  for (const auto& [e, f] : edge_face)
    if (e.first < e.second) {
      const int g = edge_face.at({e.second, e.first});
      const double cosine = std::clamp(h.planes[static_cast<size_t>(f)].head<3>().dot(h.planes[static_cast<size_t>(g)].head<3>()), -1.0, 1.0);
      mean += (h.vertices[static_cast<size_t>(e.first)] - h.vertices[static_cast<size_t>(e.second)]).norm() * std::acos(cosine) / 2;
    }
  const double m = h.margin;
  return {six_v / 6, six_v / 6 + m * area + m * m * mean + 4.0 / 3.0 * M_PI * m * m * m};
}

// The merged-face hull of Bullet's vertices, with Bullet's margin (to count its faces and measure it).
fracture::Result<ConvexHull> hull_of(const fracture::bullet::ShrunkHull& shrunk) {
  fracture::CollisionHullSettings exact;
  exact.max_vertices = 1 << 30;
  auto h = fracture::collision_hull(shrunk.vertices, exact);
  if (h) h->margin = shrunk.margin;
  return h;
}

std::vector<std::vector<Vec3>> piece_clouds(const std::string& mesh_path, int tets, int target, int* pieces_out) {
  auto surface = fracture::read_obj(mesh_path);
  if (!surface) throw std::runtime_error(surface.error().message);
  fracture::TetrahedralizeSettings ms;
  ms.target_tets = tets;
  ms.measure = false;
  auto mesh = fracture::tetrahedralize(surface.value(), ms);
  if (!mesh) throw std::runtime_error(mesh.error().message);
  const fracture::Material glass = fracture::materials::glass();
  auto prepared = fracture::prepare_body(mesh.value(), glass);
  if (!prepared) throw std::runtime_error(prepared.error().message);
  const auto& body = prepared.value();
  // A drop onto the ground at 6 m/s: one contact at the lowest node, impulse m v (as bench_fracture).
  int lowest = 0;
  body.mesh.nodes.col(2).minCoeff(&lowest);
  fracture::BreakInput in;
  fracture::Contact contact;
  contact.point = body.mesh.nodes.row(lowest).transpose();
  contact.normal = Vec3(0, 0, 1);
  contact.impulse = Vec3(0, 0, body.mass.mass * 6.0);
  in.impact.contacts.push_back(contact);
  in.impact.body_velocity = Vec3(0, 0, -6.0);
  in.motion.center = body.mass.center;
  fracture::BreakSettings settings;
  settings.cap_energy = false;        // as bench_fracture: the energy of the solve
  settings.collision_shapes = false;  // the hulls are what this benchmark times, below
  settings.fracture.max_points = 4 * target + 64;
  settings.fracture.min_piece_volume_fraction = 1e-6;
  settings.fracture.tensile_strength = 0;  // energy alone decides (bench_fracture does the same)
  fracture::BreakScratch scratch;
  double lo_g = 1e-3, hi_g = 1e4;  // toughness for about `target` pieces: bisection on log Gc
  fracture::FractureResult<double> r;
  for (int it = 0; it < 40; ++it) {
    settings.fracture.toughness = std::sqrt(lo_g * hi_g);
    auto broken = fracture::break_body(body, in, settings, scratch);
    if (!broken) throw std::runtime_error(broken.error().message);
    r = std::move(broken->result);
    const double n = static_cast<double>(r.pieces.size());
    if (std::abs(n / target - 1) < 0.1) break;
    (n > target ? lo_g : hi_g) = settings.fracture.toughness;
  }
  *pieces_out = static_cast<int>(r.pieces.size());
  std::vector<std::vector<Vec3>> clouds;
  for (size_t i = 0; i < r.pieces.size(); ++i) {
    const auto& nodes = r.pieces[i].mesh.nodes;
    const Vec3 center = r.mass[i].center;
    const Eigen::Matrix3d axes = r.principal[i].axes;
    std::vector<Vec3> cloud;
    for (Eigen::Index n = 0; n < nodes.rows(); ++n) cloud.push_back(axes.transpose() * (nodes.row(n).transpose() - center));
    clouds.push_back(std::move(cloud));
  }
  return clouds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Collision hulls of real pieces: Qhull (collision_hull) against Bullet (shrink_hull)"};
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj";
  int tets = 10000, target = 100, runs = 15, max_vertices = 32;
  double margin = 0.004;
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--tets", tets, "Target tet count of the body");
  app.add_option("--pieces", target, "Target piece count");
  app.add_option("--runs", runs, "Repetitions per piece and method (medians are reported)");
  app.add_option("--margin", margin, "Collision margin (m)");
  app.add_option("--max-vertices", max_vertices, "Vertex budget of both methods");
  CLI11_PARSE(app, argc, argv);

  int pieces = 0;
  std::vector<std::vector<Vec3>> clouds;
  try {
    clouds = piece_clouds(mesh_path, tets, target, &pieces);
  } catch (const std::exception& e) {
    return std::fprintf(stderr, "%s\n", e.what()), 2;
  }
  fracture::CollisionHullSettings ours;
  ours.margin = margin;
  ours.max_vertices = max_vertices;
  fracture::CollisionHullSettings exact;
  exact.max_vertices = 1 << 30;
  fracture::bullet::HullSettings bullet;
  bullet.margin = margin;
  bullet.inner_radius_fraction = ours.inner_radius_fraction;
  bullet.max_vertices = max_vertices;

  std::vector<double> t_qhull, t_reused, t_exact, t_bullet, t_bullet_faces, n_points, n_input, q_vertices, q_faces, b_vertices, b_faces, q_margin,
      b_margin, q_poly, q_surface, b_poly, b_surface;
  int failures = 0;
  for (const std::vector<Vec3>& cloud : clouds) {
    auto probe = fracture::collision_hull(cloud, ours);
    if (!probe) {
      std::fprintf(stderr, "collision_hull failed on a %zu-point piece: %s\n", cloud.size(), probe.error().message.c_str());
      ++failures;
      continue;
    }
    const ConvexHull q = probe.value();
    const ConvexHull e = fracture::collision_hull(cloud, exact).value();
    const fracture::bullet::ShrunkHull b = fracture::bullet::shrink_hull(cloud, bullet);
    const auto bullet_hull = hull_of(b);
    if (b.degenerate || !bullet_hull) {
      std::fprintf(stderr, "shrink_hull gave a degenerate hull for a %zu-point piece\n", cloud.size());
      ++failures;
      continue;
    }
    const ConvexHull& bh = bullet_hull.value();
    const std::vector<double> t =
        median_us(runs, {
                            [&] { (void)fracture::collision_hull(cloud, ours); },
                            [&] {
                              thread_local fracture::detail::QhullContext context;  // one qhT for all calls instead of one per call
                              (void)fracture::detail::collision_hull(cloud, ours, context);
                            },
                            [&] { (void)fracture::collision_hull(cloud, exact); },
                            [&] { (void)fracture::bullet::shrink_hull(cloud, bullet); },
                            [&] {  // what a consumer that needs faces and planes (ODE, SAT) adds to Bullet's path: one more hull
                              const fracture::bullet::ShrunkHull h = fracture::bullet::shrink_hull(cloud, bullet);
                              btConvexHullComputer faces;
                              faces.compute(h.vertices[0].data(), static_cast<int>(sizeof(Vec3)), static_cast<int>(h.vertices.size()), 0, 0);
                            },
                        });
    t_qhull.push_back(t[0]);
    t_reused.push_back(t[1]);
    t_exact.push_back(t[2]);
    t_bullet.push_back(t[3]);
    t_bullet_faces.push_back(t[4]);
    const double v_exact = volumes(e).polytope;
    n_points.push_back(static_cast<double>(cloud.size()));
    n_input.push_back(e.num_vertices());
    q_vertices.push_back(q.num_vertices());
    q_faces.push_back(q.num_faces());
    b_vertices.push_back(static_cast<double>(b.vertices.size()));
    b_faces.push_back(bh.num_faces());
    q_margin.push_back(q.margin);
    b_margin.push_back(b.margin);
    q_poly.push_back(volumes(q).polytope / v_exact);
    q_surface.push_back(volumes(q).surface / v_exact);
    b_poly.push_back(volumes(bh).polytope / v_exact);
    b_surface.push_back(volumes(bh).surface / v_exact);
  }

  std::printf("%d pieces of %s (%d tets), margin %g m, max_vertices %d, %d runs per piece; %d pieces skipped\n", pieces, mesh_path.c_str(), tets,
              margin, max_vertices, runs, failures);
  std::printf("piece points: median %.0f, max %.0f; exact hull vertices: median %.0f, max %.0f\n", median(n_points), quantile(n_points, 1),
              median(n_input), quantile(n_input, 1));
  std::printf("%-34s %9s %9s %9s %9s\n", "CPU us per piece", "median", "p90", "max", "total ms");
  auto row = [](const char* name, const std::vector<double>& t) {
    double total = 0;
    for (double x : t) total += x;
    std::printf("%-34s %9.1f %9.1f %9.1f %9.2f\n", name, median(t), quantile(t, 0.9), quantile(t, 1), total / 1000);
  };
  row("qhull collision_hull", t_qhull);
  row("qhull, one qhT reused (thread_local)", t_reused);
  row("qhull exact hull (margin 0, all)", t_exact);
  row("bullet shrink_hull", t_bullet);
  row("bullet shrink_hull + its faces", t_bullet_faces);
  std::vector<double> speedup;
  for (size_t i = 0; i < t_qhull.size(); ++i) speedup.push_back(t_bullet[i] / t_qhull[i]);
  std::printf("bullet / qhull time per piece: median %.1f, min %.1f\n", median(speedup), quantile(speedup, 0));
  std::printf("%-34s %9s %9s %9s\n", "per piece, median (min - max)", "qhull", "bullet", "");
  auto stat = [](const char* name, const std::vector<double>& q, const std::vector<double>& b, const char* format) {
    std::printf("%-34s ", name);
    for (const auto* v : {&q, &b}) {
      char cell[64];
      std::snprintf(cell, sizeof cell, format, median(*v), quantile(*v, 0), quantile(*v, 1));
      std::printf("%-24s ", cell);
    }
    std::printf("\n");
  };
  stat("vertices", q_vertices, b_vertices, "%.0f (%.0f-%.0f)");
  stat("faces (merged)", q_faces, b_faces, "%.0f (%.0f-%.0f)");
  for (auto* v : {&q_margin, &b_margin})
    for (double& x : *v) x *= 1000;
  stat("margin applied (mm)", q_margin, b_margin, "%.2f (%.2f-%.2f)");
  stat("polytope volume / exact hull", q_poly, b_poly, "%.3f (%.3f-%.3f)");
  stat("collision volume / exact hull", q_surface, b_surface, "%.3f (%.3f-%.3f)");

  fracture::tools::JsonLine json;
  json.add("pieces", static_cast<int>(t_qhull.size()))
      .add("failures", failures)
      .add("qhull_us_median", median(t_qhull))
      .add("qhull_us_p90", quantile(t_qhull, 0.9))
      .add("qhull_us_max", quantile(t_qhull, 1))
      .add("qhull_thread_local_us_median", median(t_reused))
      .add("bullet_us_median", median(t_bullet))
      .add("bullet_us_p90", quantile(t_bullet, 0.9))
      .add("bullet_us_max", quantile(t_bullet, 1))
      .add("bullet_with_faces_us_median", median(t_bullet_faces))
      .add("ratio_bullet_over_qhull", median(speedup))
      .add("qhull_faces_median", median(q_faces))
      .add("bullet_faces_median", median(b_faces))
      .add("qhull_volume_ratio_median", median(q_poly))
      .add("bullet_volume_ratio_median", median(b_poly))
      .add("qhull_collision_volume_ratio_median", median(q_surface))
      .add("bullet_collision_volume_ratio_median", median(b_surface))
      .add("max_vertices", max_vertices)
      .add("margin", margin);
  std::printf("%s\n", json.str().c_str());
  return 0;
}
