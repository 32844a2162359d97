// bench_fracture: time of one fracture event against the number of pieces, by phase, on spot
// meshed at ~10k and ~50k tets; side by side in the same run, (a) the thesis' structure (a naive
// loop that rebuilds the whole partition and every split after each added point) and (b) voro++
// computing the same number of Voronoi cells in the body's bounding box.
#include <voro++/voro++.hh>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/break_body.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/detail/statistics.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Vec3 = Eigen::Vector3d;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

using fracture::detail::median;

// The thesis' structure: after every added point, every node's owner is recomputed from all
// points and every tet is split again to get the crack area. Same points as fracture_body.
struct NaiveOutcome {
  int points = 0;
  double crack_area = 0;
  double ms = 0;
};
NaiveOutcome naive_loop(const fracture::TetMesh<double>& mesh, const fracture::StrainEnergy<double>& energy, double Gc,
                        const fracture::FractureSettings& settings) {
  const auto t0 = Clock::now();
  const int T = mesh.num_tets(), N = mesh.num_nodes();
  const fracture::EnergyCdf cdf(energy.energy);
  fracture::Rng rng(settings.seed);
  fracture::SplitSettings split;
  split.placement = settings.cut;
  split.clamp = settings.cut_clamp;
  std::vector<Vec3> points;
  std::vector<int> in_tet(static_cast<size_t>(T), 0), owner(static_cast<size_t>(N));
  fracture::TetSplit<double> scratch;
  NaiveOutcome out;
  for (int k = 0; k < settings.max_points; ++k) {
    int t = -1;
    for (int attempt = 0; attempt < 64 && t < 0; ++attempt) {
      const int c = cdf.draw(rng);
      if (in_tet[static_cast<size_t>(c)] < 4) t = c;
    }
    if (t < 0) break;
    points.push_back(fracture::uniform_point_in_tet<double>(mesh.nodes.row(mesh.tets(t, 0)).transpose(), mesh.nodes.row(mesh.tets(t, 1)).transpose(),
                                                            mesh.nodes.row(mesh.tets(t, 2)).transpose(), mesh.nodes.row(mesh.tets(t, 3)).transpose(),
                                                            rng));
    ++in_tet[static_cast<size_t>(t)];
    for (int n = 0; n < N; ++n) {  // whole partition
      double best = std::numeric_limits<double>::infinity();
      for (size_t p = 0; p < points.size(); ++p) {
        const double d = (mesh.nodes.row(n).transpose() - points[p]).norm();
        if (d < best) {
          best = d;
          owner[static_cast<size_t>(n)] = static_cast<int>(p);
        }
      }
    }
    double area = 0;  // whole split
    for (int e = 0; e < T; ++e) {
      std::array<int, 4> ids{}, o{};
      std::array<Vec3, 4> x;
      for (int q = 0; q < 4; ++q) {
        ids[static_cast<size_t>(q)] = mesh.tets(e, q);
        o[static_cast<size_t>(q)] = owner[static_cast<size_t>(ids[static_cast<size_t>(q)])];
        x[static_cast<size_t>(q)] = mesh.nodes.row(ids[static_cast<size_t>(q)]).transpose();
      }
      if (o[0] == o[1] && o[1] == o[2] && o[2] == o[3]) continue;
      fracture::split_tet<double>(
          e, ids, x, o, [&](int i) { return points[static_cast<size_t>(i)]; }, split, scratch);
      area += scratch.crack_area();
    }
    if (k >= 1 && Gc * area > settings.eta * energy.total) break;
    out.points = static_cast<int>(points.size());
    out.crack_area = area;
  }
  out.ms = ms_since(t0);
  return out;
}

double voro_cells_ms(const std::vector<Vec3>& points, const Vec3& lo, const Vec3& hi, double* volume) {
  const auto t0 = Clock::now();
  const int n = std::max(1, static_cast<int>(std::cbrt(points.size() / 5.0)));
  voro::container con(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), n, n, n, false, false, false, 8);
  for (size_t i = 0; i < points.size(); ++i) con.put(static_cast<int>(i), points[i].x(), points[i].y(), points[i].z());
  voro::c_loop_all loop(con);
  voro::voronoicell cell;
  double v = 0;
  if (loop.start()) do
      if (con.compute_cell(cell, loop)) v += cell.volume();
    while (loop.inc());
  *volume = v;
  return ms_since(t0);
}

struct Body {
  fracture::PreparedBody<double> prepared;
  fracture::ImpactInput impact;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fracture-event benchmark"};
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj";
  std::vector<int> resolutions = {10000, 50000};
  std::vector<int> targets = {10, 100, 1000};
  int runs = 5;
  bool naive = true;
  std::string csv;
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--tets", resolutions, "Target tet counts");
  app.add_option("--pieces", targets, "Target piece counts");
  app.add_option("--runs", runs, "Repetitions (medians are reported)");
  app.add_flag("!--no-naive", naive, "Skip the naive loop");
  app.add_option("--csv", csv, "Write one row per (tets, pieces) here");
  CLI11_PARSE(app, argc, argv);

  auto surface = fracture::read_obj(mesh_path);
  if (!surface) return std::fprintf(stderr, "%s\n", surface.error().message.c_str()), 2;
  const fracture::Material glass = fracture::materials::glass();
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "tets,target_pieces,pieces,points,toughness,ms_solve,ms_points,ms_split,ms_pieces,ms_velocity,ms_total,"
           "naive_ms,naive_ratio,voro_ms,voro_ratio\n";
  }
  std::printf("%8s %7s %7s %7s %10s | %8s %8s %8s %8s %8s %9s | %10s %7s | %8s %6s\n", "tets", "target", "pieces", "points", "Gc J/m^2", "solve",
              "points", "split", "pieces", "velocity", "total ms", "naive ms", "ratio", "voro ms", "ratio");
  for (int resolution : resolutions) {
    fracture::TetrahedralizeSettings ms;
    ms.target_tets = resolution;
    ms.measure = false;
    auto mesh = fracture::tetrahedralize(surface.value(), ms);
    if (!mesh) return std::fprintf(stderr, "%s\n", mesh.error().message.c_str()), 2;
    auto prepared = fracture::prepare_body(mesh.value(), glass);
    if (!prepared) return std::fprintf(stderr, "%s\n", prepared.error().message.c_str()), 2;
    const auto& body = prepared.value();
    // A drop onto the ground at 6 m/s: one contact at the lowest node, impulse m v (1 + e), e = 0.
    int lowest = 0;
    body.mesh.nodes.col(2).minCoeff(&lowest);
    fracture::BreakInput input;
    fracture::Contact contact;
    contact.point = body.mesh.nodes.row(lowest).transpose();
    contact.normal = Vec3(0, 0, 1);
    contact.impulse = Vec3(0, 0, body.mass.mass * 6.0);
    input.impact.contacts.push_back(contact);
    input.impact.body_velocity = Vec3(0, 0, -6.0);
    input.motion.center = body.mass.center;
    fracture::BreakSettings break_settings;
    break_settings.cap_energy = false;  // the solve's energy as it is (this benchmark never capped it)
    break_settings.collision_shapes = false;

    // The energy field of the impact, for the toughness search and the naive loop (BrokenBody has
    // its total only): the stages break_body runs, with its settings.
    auto load = fracture::make_impact_load(body, input.impact, break_settings.load);
    auto solution = fracture::solve_impact(body, load->load, break_settings.solve);
    const fracture::StrainEnergy<double> energy = fracture::strain_energy(body, solution.value()).value();
    const Vec3 lo = body.mesh.nodes.colwise().minCoeff().transpose(), hi = body.mesh.nodes.colwise().maxCoeff().transpose();

    for (int target : targets) {
      fracture::FractureSettings settings;
      settings.max_points = 4 * target + 64;
      settings.min_piece_volume_fraction = 1e-6;
      // Energy alone decides, as in the thesis: with the material's tensile strength (the
      // default since the stress criterion) this 6 m/s drop does not crack spot at ~10k tets, and
      // the table measures the cost of an event against its number of pieces.
      settings.tensile_strength = 0;
      // Toughness that gives about `target` pieces: bisection on log Gc.
      double lo_g = 1e-3, hi_g = 1e4;
      fracture::FractureResult<double> r;
      for (int it = 0; it < 40; ++it) {
        settings.toughness = std::sqrt(lo_g * hi_g);
        r = fracture::fracture_body(body.mesh, energy, glass, input.motion, settings).value();
        const double n = static_cast<double>(r.pieces.size());
        if (std::abs(n / target - 1) < 0.1) break;
        (n > target ? lo_g : hi_g) = settings.toughness;
      }
      if (!r.fractured) std::fprintf(stderr, "warning: no fracture at Gc %g J/m^2: %s\n", settings.toughness, r.reason.c_str());
      std::vector<double> t_solve, t_points, t_split, t_pieces, t_velocity, t_total;
      fracture::BreakScratch scratch;  // as an engine keeps one (FractureSystem does)
      break_settings.fracture = settings;
      for (int run = 0; run < runs; ++run) {
        fracture::BrokenBody b = fracture::break_body(body, input, break_settings, scratch).value();
        r = std::move(b.result);
        t_total.push_back(b.ms.total);
        t_solve.push_back(b.ms.load + b.ms.solve);
        t_points.push_back(b.ms.points);
        t_split.push_back(b.ms.split);
        t_pieces.push_back(b.ms.pieces);
        t_velocity.push_back(b.ms.velocity);
      }
      const double split_and_pieces = median(t_points) + median(t_split) + median(t_pieces);
      double naive_ms = 0, naive_ratio = 0;
      if (naive) {
        const NaiveOutcome n = naive_loop(body.mesh, energy, settings.toughness, settings);
        naive_ms = n.ms;
        naive_ratio = n.ms / (median(t_points) + median(t_split));
        if (n.points != r.points) std::fprintf(stderr, "warning: naive loop stopped at %d points, the library at %d\n", n.points, r.points);
      }
      std::vector<Vec3> cell_points;
      fracture::Rng rng(7);
      for (int i = 0; i < r.points; ++i) cell_points.push_back(lo + Vec3(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(hi - lo));
      std::vector<double> t_voro;
      double voro_volume = 0;
      for (int run = 0; run < runs; ++run) t_voro.push_back(voro_cells_ms(cell_points, lo, hi, &voro_volume));
      const double voro_ratio = median(t_voro) / split_and_pieces;
      std::printf("%8d %7d %7zu %7d %10.4g | %8.2f %8.2f %8.2f %8.2f %8.2f %9.2f | %10.1f %7.0f | %8.2f %6.2f\n", body.num_tets(), target,
                  r.pieces.size(), r.points, settings.toughness, median(t_solve), median(t_points), median(t_split), median(t_pieces),
                  median(t_velocity), median(t_total), naive_ms, naive_ratio, median(t_voro), voro_ratio);
      std::fflush(stdout);
      if (out)
        out << body.num_tets() << ',' << target << ',' << r.pieces.size() << ',' << r.points << ',' << settings.toughness << ',' << median(t_solve)
            << ',' << median(t_points) << ',' << median(t_split) << ',' << median(t_pieces) << ',' << median(t_velocity) << ',' << median(t_total)
            << ',' << naive_ms << ',' << naive_ratio << ',' << median(t_voro) << ',' << voro_ratio << '\n';
    }
  }
  std::printf(
      "naive ratio: naive loop time / the library's points + split time for the same event.\n"
      "voro ratio: voro++ time for as many cells / the library's points + split + pieces time.\n");
  return 0;
}
