#pragma once
// Sweeps of drop_benchmark: many drops over a parameter, seeds and engines, run in parallel,
// written as CSV and summarized per sweep point.

#include <functional>
#include <string>
#include <vector>

#include "drop.hpp"

namespace drop {

struct SweepSpec {
  std::string parameter;             ///< "height" (linear steps) or "toughness" (log-spaced); empty: no sweep
  double from = 0, to = 0;           ///< range of the parameter (m or J/m^2)
  int steps = 1;                     ///< sweep points, ends included
  int repeat = 1;                    ///< seeds per point: seed, seed + 1, ...
  std::vector<std::string> engines;  ///< each point runs on every engine listed
  int jobs = 1;                      ///< drops run at once (threads)
};

struct DropRun {
  DropConfig config;
  DropResult result;
  int point = 0;  ///< index of the sweep point
};

/// The parameter value of sweep point i.
double sweep_value(const SweepSpec& spec, int i);

/// Runs every drop of the sweep; `progress(done, total)` is called after each (from one thread at a time).
std::vector<DropRun> run_sweep(const DropConfig& base, const SweepSpec& spec, const std::function<void(int, int)>& progress);

/// One row per drop: the JSON line's fields, then the phase times, the sweep point and the seed's impact.
bool write_csv(const std::string& path, const std::vector<DropRun>& runs);

/// Median pieces and median fracture time per sweep point and engine, as a text table.
std::string summary_table(const SweepSpec& spec, const std::vector<DropRun>& runs);

}  // namespace drop
