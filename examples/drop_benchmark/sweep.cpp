#include "sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "fracture/detail/statistics.hpp"

namespace drop {
namespace {

using fracture::detail::median;

}  // namespace

double sweep_value(const SweepSpec& spec, int i) {
  if (spec.steps <= 1) return spec.from;
  const double t = static_cast<double>(i) / (spec.steps - 1);
  if (spec.parameter == "toughness") return spec.from * std::pow(spec.to / spec.from, t);
  return spec.from + t * (spec.to - spec.from);
}

std::vector<DropRun> run_sweep(const DropConfig& base, const SweepSpec& spec, const std::function<void(int, int)>& progress) {
  std::vector<DropRun> runs;
  const int points = spec.parameter.empty() ? 1 : spec.steps;
  for (int i = 0; i < points; ++i)
    for (const std::string& engine : spec.engines)
      for (int k = 0; k < spec.repeat; ++k) {
        DropRun r;
        r.config = base;
        r.config.engine = engine;
        r.config.seed = base.seed + static_cast<std::uint64_t>(k);
        if (spec.parameter == "height") r.config.height = sweep_value(spec, i);
        if (spec.parameter == "toughness") r.config.toughness = sweep_value(spec, i);
        r.point = i;
        runs.push_back(std::move(r));
      }
  // Independent drops: each thread takes the next one (results land in their own slot).
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  auto work = [&] {
    for (size_t i; (i = next++) < runs.size();) {
      runs[i].result = run_drop(runs[i].config);
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(report);
      if (progress) progress(finished, static_cast<int>(runs.size()));
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, spec.jobs); ++t) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  return runs;
}

bool write_csv(const std::string& path, const std::vector<DropRun>& runs) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f,
               "engine,mesh,tets,material,Gc,height,dt,seed,fractured,events,pieces,strain_energy,fracture_energy,fracture_ms,"
               "mass_rel_error,momentum_rel_error,max_energy_ratio,hash,ms_load,ms_solve,ms_points,ms_split,ms_pieces,ms_velocity,"
               "ms_world,ms_shapes,prepare_ms,step_ms,collision_parts,impact_speed_change,max_piece_speed,dissipated_energy,point,error,max_"
               "principal_stress\n");
  for (const DropRun& run : runs) {
    const DropConfig& c = run.config;
    const DropResult& r = run.result;
    const double Gc = c.toughness > 0 ? c.toughness : c.material.toughness;
    std::fprintf(f,
                 "%s,\"%s\",%d,%s,%.6g,%.6g,%.6g,%llu,%d,%d,%d,%.6g,%.6g,%.6g,%.3e,%.3e,%.6g,%s,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%d,"
                 "%.4g,%.4g,%.4g,%d,\"%s\",%.6g\n",
                 c.engine.c_str(), c.mesh_name.c_str(), r.tets, c.material_name.c_str(), Gc, c.height, c.dt, static_cast<unsigned long long>(c.seed),
                 r.fractured ? 1 : 0, r.events, r.pieces, r.strain_energy, r.fracture_energy, r.fracture_ms, r.mass_rel_error, r.momentum_rel_error,
                 r.max_energy_ratio, r.hash.c_str(), r.ms_load, r.ms_solve, r.ms_points, r.ms_split, r.ms_pieces, r.ms_velocity, r.ms_world,
                 r.ms_shapes, r.prepare_ms, r.step_ms, r.collision_parts, r.impact_speed_change, r.max_piece_speed, r.dissipated_energy, run.point,
                 r.error.c_str(), r.max_principal_stress);
  }
  return std::fclose(f) == 0;
}

std::string summary_table(const SweepSpec& spec, const std::vector<DropRun>& runs) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %12s %8s %14s %18s %10s\n", "engine", spec.parameter.empty() ? "-" : spec.parameter.c_str(), "drops",
                "median pieces", "median fracture ms", "broke");
  out += line;
  const int points = spec.parameter.empty() ? 1 : spec.steps;
  for (int i = 0; i < points; ++i)
    for (const std::string& engine : spec.engines) {
      std::vector<double> pieces, ms;
      int broke = 0, n = 0;
      for (const DropRun& r : runs)
        if (r.point == i && r.config.engine == engine && r.result.error.empty()) {
          ++n;
          pieces.push_back(r.result.pieces);
          if (r.result.fractured) {
            ++broke;
            ms.push_back(r.result.fracture_ms);
          }
        }
      std::snprintf(line, sizeof line, "%-8s %12.4g %8d %14.1f %18.2f %7d/%d\n", engine.c_str(), spec.parameter.empty() ? 0.0 : sweep_value(spec, i),
                    n, median(pieces), median(ms), broke, n);
      out += line;
    }
  return out;
}

}  // namespace drop
