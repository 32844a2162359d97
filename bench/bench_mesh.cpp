// bench_mesh: time and memory of tetrahedralizing a surface (signed distance + stuffing),
// median of several runs, per phase. Run one configuration per process so that the peak
// resident memory it reports belongs to that configuration.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "common/json_line.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/detail/statistics.hpp"

namespace {
using fracture::detail::median;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tetrahedralization benchmark"};
  std::string mesh_path = std::string(FRACTURE_ASSETS_DIR) + "/spot.obj";
  int target = 10000, runs = 5;
  app.add_option("--mesh", mesh_path, "Closed OBJ surface");
  app.add_option("--target-tets", target, "Target tet count");
  app.add_option("--runs", runs, "Repetitions (the median is reported)");
  CLI11_PARSE(app, argc, argv);

  auto surface = fracture::read_obj(mesh_path);
  if (!surface) {
    std::fprintf(stderr, "%s\n", surface.error().message.c_str());
    return 2;
  }
  std::vector<double> total, distance, stuffing, checks;
  fracture::TetrahedralizeReport report;
  int tets = 0;
  fracture::TetrahedralizeSettings settings;
  settings.target_tets = target;
  settings.measure = false;  // time the mesher alone
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto mesh = fracture::tetrahedralize(surface.value(), settings, &report);
    total.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!mesh) {
      std::fprintf(stderr, "%s\n", mesh.error().message.c_str());
      return 2;
    }
    tets = mesh->num_tets();
    distance.push_back(report.ms_distance);
    stuffing.push_back(report.ms_stuffing);
    checks.push_back(report.ms_surface);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux

  const std::string name = std::filesystem::path(mesh_path).filename().string();
  std::printf(
      "%s, target %d: %d tets, cell %.4g m, %d pass(es); median of %d: total %.1f ms "
      "(surface checks %.1f, signed distance %.1f, stuffing %.1f); peak RSS %.1f MB\n",
      name.c_str(), target, tets, report.cell_size, report.passes, runs, median(total), median(checks), median(distance), median(stuffing), peak_mb);
  fracture::tools::JsonLine json;
  json.add("mesh", name).add("target_tets", target).add("tets", tets).add("cell", report.cell_size).add("passes", report.passes);
  json.add("runs", runs).add("ms_total", median(total)).add("ms_surface", median(checks)).add("ms_distance", median(distance));
  json.add("ms_stuffing", median(stuffing)).add("peak_rss_mb", peak_mb);
  std::printf("%s\n", json.str().c_str());
  return 0;
}
