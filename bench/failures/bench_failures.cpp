// bench_failures: where naive methods fail (issue 7, chart 4; issue 8's stability suite). Writes
// three CSVs that bench/plot_failures.py charts:
//  1. failure_rotation.csv: strain energy of one impact on a block rotated by theta, linear
//     against corotational (the exact answer is the unrotated energy for every theta);
//  2. failure_refinement.csv: strain energy of one impact under mesh refinement, the force on the
//     nearest node (point load) against the Hertz patch (resolved by the meshes);
//  3. failure_dt.csv: a 0.3 m glass spot landing at 6.3 m/s in each engine at steps from 1/30 to
//     1/960 s: the library (Hertz contact time) from FractureSystem's first event, and what the
//     naive force J / dt gives for the impulse J that engine reported (the same landing load,
//     solve, energy cap and fracture, with t_c = dt); with glass's tensile strength and with the
//     energy alone deciding (strength 0: every impact is evaluated, so its energy is recorded).
// Usage: bench_failures [--out DIR] [--quick]. Not a test: it measures, never asserts.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "embedded_mesh.hpp"
#include "engine_scene.hpp"
#include "fem/box_mesh.hpp"
#include "fracture/break_body.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/world/fracture_system.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using fracture::Contact;
using fracture::ImpactInput;
constexpr double kPi = 3.14159265358979323846;

template <class T>
T value_or_die(fracture::Result<T>&& r, const char* what) {
  if (!r) {
    std::fprintf(stderr, "bench_failures: %s: %s\n", what, r.error().message.c_str());
    std::exit(1);
  }
  return std::move(r.value());
}

// --- 1. rotation -------------------------------------------------------------------------------
void rotation_sweep(const std::string& path, bool quick) {
  const fracture::TetMesh<double> mesh = fracture::test::box_mesh(6, 4, 3, 1.0, 0.6, 0.5);
  const fracture::Material material{2e6, 0.3, 800, 1};
  auto body = value_or_die(fracture::prepare_body(mesh, material), "prepare");
  ImpactInput in;
  Contact a, b;
  a.point = Vector3d(0.31, 0.22, 0.5);
  a.impulse = Vector3d(0.3, -0.1, -2.0);
  b.point = Vector3d(0.62, 0.35, 0.5);
  b.impulse = Vector3d(-0.1, 0.2, -1.0);
  in.contacts = {a, b};
  in.body_velocity = Vector3d(0, 0, -3.0);
  auto load = value_or_die(fracture::make_impact_load(body, in), "load");
  const Vector3d axis = Vector3d(0.3, 1.0, -0.6).normalized();
  std::ofstream csv(path);
  csv << "angle_deg,linear_energy_J,corotational_energy_J,exact_energy_J,linear_rel_error,corotational_rel_error,corotational_iterations\n";
  double exact = 0;
  for (double deg = 0; deg <= 180 + 1e-9; deg += quick ? 30 : 5) {
    const Matrix3d Q = Eigen::AngleAxisd(deg * kPi / 180, axis).toRotationMatrix();
    fracture::NodalLoad<double> rotated = load.load;
    for (int i = 0; i < mesh.num_nodes(); ++i) rotated.forces.row(i) = (Q * load.load.forces.row(i).transpose()).transpose();
    fracture::SolveSettings lin, cor;
    lin.body_rotation = cor.body_rotation = Q;
    cor.mode = fracture::SolveMode::Corotational;
    cor.tolerance = 1e-12;
    cor.max_iterations = 60;
    auto sl = value_or_die(fracture::solve_impact(body, rotated, lin), "linear solve");
    auto sc = value_or_die(fracture::solve_impact(body, rotated, cor), "corotational solve");
    const double El = value_or_die(fracture::strain_energy(body, sl), "energy").total;
    const double Ec = value_or_die(fracture::strain_energy(body, sc), "energy").total;
    if (deg == 0) exact = Ec;
    csv << deg << ',' << El << ',' << Ec << ',' << exact << ',' << std::abs(El - exact) / exact << ',' << std::abs(Ec - exact) / exact << ','
        << sc.iterations << '\n';
    std::printf("rotation %5.1f deg: linear %.5e J, corotational %.5e J (%d it)\n", deg, El, Ec, sc.iterations);
  }
}

// --- 2. refinement -----------------------------------------------------------------------------
void refinement_sweep(const std::string& path, bool quick) {
  const double L = 0.4;
  const fracture::Material foam{1e6, 0.3, 100, 1};
  ImpactInput in;
  Contact c;
  c.point = Vector3d(L / 2 + 0.013, L / 2 - 0.007, L);
  c.impulse = Vector3d(0, 0, -0.4);
  in.contacts = {c};
  in.contact_time = 1e-4;
  std::ofstream csv(path);
  csv << "cubes_per_side,tets,h_m,patch_energy_J,point_energy_J,patch_radius_m,patch_nodes,patch_clamped\n";
  std::vector<int> res = quick ? std::vector<int>{6, 9, 12} : std::vector<int>{4, 6, 8, 10, 12, 15, 18, 21, 24};
  for (const int n : res) {
    const auto mesh = fracture::test::box_mesh(n, n, n, L, L, L);
    auto body = value_or_die(fracture::prepare_body(mesh, foam), "prepare");
    double E[2];
    fracture::ContactPatch patch;
    for (int k = 0; k < 2; ++k) {
      fracture::ImpactLoadSettings ls;
      ls.distribution = k == 0 ? fracture::LoadDistribution::HertzPatch : fracture::LoadDistribution::Point;
      auto load = value_or_die(fracture::make_impact_load(body, in, ls), "load");
      if (k == 0) patch = load.patches[0];
      auto sol = value_or_die(fracture::solve_impact(body, load.load), "solve");
      E[k] = value_or_die(fracture::strain_energy(body, sol), "energy").total;
    }
    csv << n << ',' << mesh.num_tets() << ',' << L / n << ',' << E[0] << ',' << E[1] << ',' << patch.patch_radius << ',' << patch.nodes << ','
        << (patch.patch_clamped ? 1 : 0) << '\n';
    std::printf("refinement %2d^3 cubes (%6d tets): patch %.5e J (radius %.4f m, %d nodes%s), point %.5e J\n", n, mesh.num_tets(), E[0],
                patch.patch_radius, patch.nodes, patch.patch_clamped ? ", widened" : "", E[1]);
  }
}

// --- 3. the contact time against the engine's step ----------------------------------------------
const fracture::TetMesh<double>& spot_z_up() {
  static const fracture::TetMesh<double> mesh = [] {
    fracture::TriMesh<double> s = fracture::parse_obj(drop::kEmbeddedSpotObj).value();
    const Eigen::RowVector3d lo = s.vertices.colwise().minCoeff(), hi = s.vertices.colwise().maxCoeff();
    s.vertices = (s.vertices.rowwise() - 0.5 * (lo + hi)) * (0.3 / (hi - lo).maxCoeff());
    Matrix3d y_up_to_z_up;
    y_up_to_z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    s.vertices = s.vertices * y_up_to_z_up.transpose();
    fracture::TetrahedralizeSettings t;
    t.target_tets = 2500;
    t.measure = false;
    return value_or_die(fracture::tetrahedralize(s, t), "mesh");
  }();
  return mesh;
}

struct Outcome {
  double energy_uncapped = 0, energy = 0, contact_time = 0, impulse = 0;
  int pieces = 1;
};

// The naive outcome of a landing with impulse J and force J / dt on the body's lowest node.
Outcome naive_landing(const fracture::PreparedBody<double>& body, double speed, double J, double dt, std::uint64_t seed, double strength) {
  int lowest = 0;
  body.mesh.nodes.col(2).minCoeff(&lowest);
  fracture::BreakInput in;
  Contact c;
  c.point = body.mesh.nodes.row(lowest).transpose();
  c.impulse = Vector3d(0, 0, J);
  in.impact.contacts = {c};
  in.impact.body_velocity = Vector3d(0, 0, -speed);
  in.impact.contact_time = dt;
  in.motion.center = body.mass.center;
  in.kinetic_energy_removed = 0.5 * body.mass.mass * speed * speed;  // fully inelastic landing
  fracture::BreakSettings bs;
  bs.fracture.max_points = 32;
  bs.fracture.seed = seed;
  bs.fracture.tensile_strength = strength;
  bs.collision_shapes = false;
  fracture::BreakScratch scratch;
  const fracture::BrokenBody b = value_or_die(fracture::break_body(body, in, bs, scratch), "break");
  Outcome o;
  o.energy_uncapped = b.strain_energy_uncapped;
  o.energy = b.strain_energy;
  o.contact_time = dt;
  o.impulse = J;
  o.pieces = b.broken ? static_cast<int>(b.result.pieces.size()) : 1;
  return o;
}

void dt_sweep(const std::string& path, bool quick) {
  std::ofstream csv(path);
  csv << "engine,tensile_strength_Pa,dt_s,hz,seed,method,contact_time_s,impulse_Ns,strain_energy_uncapped_J,strain_energy_J,pieces\n";
  const double speed = 6.3;
  auto body = value_or_die(fracture::prepare_body(spot_z_up(), fracture::materials::glass()), "prepare");
  const std::vector<double> hz = quick ? std::vector<double>{60, 240} : std::vector<double>{30, 60, 120, 240, 480, 960};
  const int seeds = quick ? 1 : 3;
  for (const double strength : {0.0, fracture::materials::glass().tensile_strength})
    for (const std::string& engine : drop::available_engines())
      for (const double f : hz)
        for (int seed = 1; seed <= seeds; ++seed) {
          const double dt = 1 / f;
          auto scene = drop::make_scene(engine, 0.5, 0.0);
          fracture::FractureSystemSettings settings;
          settings.max_depth = 1;
          fracture::FractureSystem system(scene->world(), settings);
          fracture::BreakableDesc d;
          d.mesh = spot_z_up();
          d.material = fracture::materials::glass();
          d.position = Vector3d(0, 0, 0.05 - spot_z_up().nodes.col(2).minCoeff());
          d.linear_velocity = Vector3d(0, 0, -speed);
          d.fracture.max_points = 32;
          d.fracture.seed = static_cast<std::uint64_t>(seed);
          d.fracture.tensile_strength = strength;  // 0: the energy decides (every impact is evaluated the same way at every dt)
          auto id = system.add_body(d);
          if (!id) continue;
          Outcome lib;
          bool found = false;
          double impulse_total = 0;  // everything the body received until the first event, in case it does not break
          for (int k = 0; k < static_cast<int>(0.3 / dt) && !found; ++k) {
            scene->step(dt);
            for (const auto& e : scene->world().contact_events())
              if (e.a == id.value())
                impulse_total += e.impulse.z();
              else if (e.b == id.value())
                impulse_total -= e.impulse.z();
            const fracture::StepReport& r = system.update();
            for (const auto& e : r.events) {
              found = true;
              lib.contact_time = e.contact_time;
              lib.impulse = e.impulse.norm();
              lib.energy_uncapped = e.strain_energy_uncapped;
              lib.energy = e.strain_energy;
              lib.pieces = static_cast<int>(e.pieces.size());
            }
            for (const auto& u : r.unbroken)
              if (u.body == id.value() && !found) {
                found = true;
                lib.impulse = u.speed_change * body.mass.mass;
                lib.energy = u.strain_energy;
              }
          }
          const double J = lib.impulse > 0 ? lib.impulse : std::abs(impulse_total);
          const Outcome naive = naive_landing(body, speed, J, dt, static_cast<std::uint64_t>(seed), strength);
          for (const auto& [name, o] : {std::make_pair("hertz", lib), std::make_pair("impulse_over_dt", naive)})
            csv << engine << ',' << strength << ',' << dt << ',' << f << ',' << seed << ',' << name << ',' << o.contact_time << ',' << o.impulse
                << ',' << o.energy_uncapped << ',' << o.energy << ',' << o.pieces << '\n';
          std::printf(
              "%s strength %.0f MPa %4.0f Hz seed %d: Hertz t_c %.3e s, E_S %.4e J (capped %.4e), %d pieces | J/dt: J %.3f N s, E_S %.4e J (capped "
              "%.4e), %d "
              "pieces\n",
              engine.c_str(), strength / 1e6, f, seed, lib.contact_time, lib.energy_uncapped, lib.energy, lib.pieces, J, naive.energy_uncapped,
              naive.energy, naive.pieces);
          std::fflush(stdout);
        }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_failures: where naive methods fail (CSV for bench/plot_failures.py)"};
  std::string out = FRACTURE_RESULTS_DIR;
  bool quick = false;
  app.add_option("--out", out, "directory of the CSVs");
  app.add_flag("--quick", quick, "fewer points (a smoke run)");
  CLI11_PARSE(app, argc, argv);
  const auto t0 = std::chrono::steady_clock::now();
  rotation_sweep(out + "/failure_rotation.csv", quick);
  refinement_sweep(out + "/failure_refinement.csv", quick);
  dt_sweep(out + "/failure_dt.csv", quick);
  std::printf("wrote %s/failure_{rotation,refinement,dt}.csv in %.1f s\n", out.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}
