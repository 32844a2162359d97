#pragma once
// break_body: the whole pipeline of one impact on a prepared body (SPEC §0), as one pure
// function: contact load -> quasi-static solve -> strain energy -> energy cap -> the material
// length's average -> fracture points,
// split and pieces -> tau velocities -> collision shapes. FractureSystem runs it on its workers;
// fracture_tool, the benchmarks and the tests run it directly, so they all run the same chain.

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "fracture/detail/timing.hpp"
#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/nonlocal_average.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/executor.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fracture_body.hpp"
#include "fracture/pieces/piece_shape.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Everything break_body may be told.
struct BreakSettings {
  ImpactLoadSettings load;
  /// Linear by default; no equilibrium residual (nothing reads it: a force pass per impact).
  SolveSettings solve = [] {
    SolveSettings s;
    s.compute_residual = false;
    return s;
  }();
  bool cap_energy = true;  ///< SPEC §3: E_S never exceeds BreakInput::kinetic_energy_removed
  FractureSettings fracture;
  /// > 0: at most this many pieces. A concave body can give more pieces than fracture points (a
  /// region that falls apart), so a result over it is redone with proportionally fewer points
  /// (three times at most); still over it, the body does not break.
  int max_pieces = 0;
  bool collision_shapes = true;  ///< compute each piece's PieceShape (for an engine)
  PieceShapeSettings shapes;
};

/// One impact on the body, in its rest frame.
struct BreakInput {
  ImpactInput impact;
  /// The body's rigid motion the pieces start from (rest frame; its centre is the body's centre
  /// of mass): usually the motion just after the impact.
  RigidMotion<double> motion;
  /// (J) the kinetic energy the collision removed from this body, the cap on E_S; +infinity:
  /// computed from the impact's velocities and impulses (body_kinetic_energy_loss).
  double kinetic_energy_removed = std::numeric_limits<double>::infinity();
};

/// Wall-clock time of each phase (ms).
struct BreakTimings {
  double load = 0, solve = 0;                              ///< contact load; quasi-static solve and strain energy
  double average = 0;                                      ///< the material length's average (nonlocal_average)
  double points = 0, split = 0, pieces = 0, velocity = 0;  ///< fracture_body's phases
  double shapes = 0;                                       ///< collision shapes (their work summed over threads when run in parallel is not shown)
  double total = 0;
};

/// The outcome of break_body. `broken` false: the body holds; `reason` says why.
struct BrokenBody {
  bool broken = false;
  HoldReason hold = HoldReason::None;  ///< why it held
  std::string reason;                  ///< the same, with its numbers
  FractureResult<double> result;       ///< the pieces (rest frame), their mass properties and velocities
  std::vector<PieceShape> shapes;      ///< per piece (empty unless BreakSettings::collision_shapes)
  std::vector<ContactPatch> patches;   ///< how each contact reached the mesh
  NonlocalAverage averaged;            ///< the material length's average (averaged.applied false: none)
  double strain_energy_uncapped = 0;   ///< E_S of the solve (J)
  double kinetic_energy_removed = 0;   ///< the cap (J)
  double strain_energy = 0;            ///< E_S after the cap (J)
  double contact_time = 0;             ///< t_c of the longest contact (s)
  int fracture_attempts = 0;           ///< fracture_body runs (more than one: redone for max_pieces)
  std::string budget;                  ///< non-empty when max_pieces changed or stopped the result
  BreakTimings ms;
  std::uint64_t hash = 0;  ///< hash_pieces(result) when broken
};

/// The temporaries of break_body, kept between calls (one per thread).
struct BreakScratch {
  FractureScratch<double> fracture;
};

/// Runs the pipeline of one impact (see the header comment). `executor` (optional) computes the
/// pieces' collision shapes in parallel; the result does not depend on it. Errors: the stages'
/// (bad impact, a solve that failed, NaN energies, bad fracture settings).
inline Result<BrokenBody> break_body(const PreparedBody<double>& body, const BreakInput& input, const BreakSettings& settings, BreakScratch& scratch,
                                     Executor* executor = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  auto tp = t0;
  BrokenBody out;
  // The material length: the smallest contact patch, and the radius of the strength's average.
  const double length = body.material.length;
  ImpactLoadSettings load_settings = settings.load;
  load_settings.min_patch_radius = std::max(load_settings.min_patch_radius, length);
  Result<ImpactLoad<double>> load = make_impact_load(body, input.impact, load_settings);
  if (!load) return Error{load.error().code, "impact load: " + load.error().message};
  out.ms.load = detail::lap_ms(tp);
  Result<ImpactSolution<double>> solution = solve_impact(body, load->load, settings.solve);
  if (!solution) return Error{solution.error().code, "solve: " + solution.error().message};
  Result<StrainEnergy<double>> energy = strain_energy(body, solution.value());
  if (!energy) return Error{energy.error().code, "strain energy: " + energy.error().message};
  out.ms.solve = detail::lap_ms(tp);
  out.patches = std::move(load->patches);
  for (const ContactPatch& p : out.patches) out.contact_time = std::max(out.contact_time, p.contact_time);

  out.strain_energy_uncapped = energy->total;
  out.kinetic_energy_removed = std::isinf(input.kinetic_energy_removed) ? body_kinetic_energy_loss(body, input.impact) : input.kinetic_energy_removed;
  if (settings.cap_energy) apply_energy_cap(cap_strain_energy(energy->total, out.kinetic_energy_removed), energy.value());
  out.strain_energy = energy->total;
  Result<NonlocalAverage> averaged = nonlocal_average(body.mesh, body.elements, length, energy.value());
  if (!averaged) return averaged.error();
  out.averaged = averaged.value();
  out.ms.average = detail::lap_ms(tp);

  FractureSettings fs = settings.fracture;
  const int limit = settings.max_pieces > 0 ? settings.max_pieces : std::numeric_limits<int>::max();
  if (limit < fs.max_points) fs.max_points = std::max(2, limit);
  Result<FractureResult<double>> fractured = Error{ErrorCode::InternalError, "not run"};
  for (int attempt = 0; attempt < 4; ++attempt) {
    ++out.fracture_attempts;
    fractured = fracture_body(body.mesh, energy.value(), body.material, input.motion, fs, scratch.fracture);
    if (!fractured || !fractured->fractured || static_cast<int>(fractured->pieces.size()) <= limit) break;
    fs.max_points = std::max(2, fs.max_points * limit / static_cast<int>(fractured->pieces.size()) - 1);
  }
  if (!fractured) return Error{fractured.error().code, "fracture: " + fractured.error().message};
  FractureResult<double>& r = fractured.value();
  out.ms.points = r.ms_points;
  out.ms.split = r.ms_split;
  out.ms.pieces = r.ms_pieces;
  out.ms.velocity = r.ms_velocity;
  tp = std::chrono::steady_clock::now();
  if (r.fractured && static_cast<int>(r.pieces.size()) > limit) {
    out.budget = "pieces: " + std::to_string(r.pieces.size()) + " pieces over the limit of " + std::to_string(limit) + "; the body stays whole";
    out.hold = HoldReason::PieceBudget;
    out.reason = "piece budget";
  } else if (out.fracture_attempts > 1 && r.fractured) {
    out.budget = "pieces per event: " + std::to_string(limit) + " (fracture points reduced to " + std::to_string(fs.max_points) + ")";
  }
  if (!r.fractured || !out.reason.empty()) {
    if (out.reason.empty()) {
      out.hold = r.hold;
      out.reason = r.reason;
    }
    out.result = std::move(r);
    out.ms.total = detail::elapsed_ms(t0);
    return out;
  }
  out.broken = true;
  out.hash = hash_pieces(r);
  if (settings.collision_shapes) {
    out.shapes.resize(r.pieces.size());
    parallel_for(executor, static_cast<int>(r.pieces.size()), [&](int i) {
      const size_t k = static_cast<size_t>(i);
      out.shapes[k] = piece_shape(r.pieces[k].mesh, r.mass[k], r.principal[k], settings.shapes);
    });
  }
  out.ms.shapes = detail::lap_ms(tp);
  out.result = std::move(r);
  out.ms.total = detail::elapsed_ms(t0);
  return out;
}

}  // namespace fracture
