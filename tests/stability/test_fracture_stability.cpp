// The stability suite, fracture core (issue 8): the contact time, slivers from the split, tiny
// debris and the points budget, each with the naive method's failure and the library's behaviour.
// A 0.3 m glass spot of about 3000 tets lands on a rigid ground (the impact FractureSystem would
// build from an engine's contacts, without the engine).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fracture/mesh/tet_geometry.hpp"
#include "stability_bodies.hpp"

using namespace fracture;

namespace {

constexpr double kDropSpeed = 6.264;  // sqrt(2 g 2 m): a 2 m drop (m/s)

double max_piece_speed(const FractureResult<double>& r) {
  double v = 0;
  for (const auto& w : r.linear_velocity) v = std::max(v, w.norm());
  return v;
}

}  // namespace

TEST_CASE("Stability: an impulse divided by the engine's step depends on dt - the Hertz contact time does not", "[stability][contact_time]") {
  // The engine reports the impulse of the landing, J = m v, whatever its step. The naive force
  // J / dt gives a strain energy ~ 1 / dt^2: a 60 Hz engine sees a gentle touch, a 1 kHz one a
  // hammer blow, so whether (and into how many pieces) the body breaks depends on the step.
  // The Hertz contact time depends on the bodies and the approach speed only: the step is not an
  // input of the library's load, so its independence of dt is tested where dt exists, in the
  // engines (test_engine_stability.cpp: the same drop at 60 and 240 Hz); here, the one Hertz load
  // against the naive ones.
  const PreparedBody<double>& body = stability::glass_spot();
  FractureSettings fs;
  fs.max_points = 64;
  const double dts[] = {1.0 / 30, 1.0 / 60, 1.0 / 120, 1.0 / 240, 1.0 / 480, 1.0 / 1000, 1.0 / 4000, 1.0 / 16000};
  std::vector<double> naive_energy, naive_stress;
  std::vector<int> naive_pieces;
  for (const double dt : dts) {
    const BrokenBody naive = stability::land(body, stability::landing(body, kDropSpeed, dt), fs);
    const FractureResult<double>& rn = naive.result;
    naive_energy.push_back(naive.strain_energy_uncapped);
    naive_stress.push_back(rn.max_principal_stress);
    naive_pieces.push_back(rn.fractured ? static_cast<int>(rn.pieces.size()) : 1);
    std::printf("dt = 1/%-4.0f s: J/dt: E_S %.4e J, max stress %.3g MPa, %d pieces\n", 1 / dt, naive.strain_energy_uncapped,
                rn.max_principal_stress / 1e6, naive_pieces.back());
  }
  const BrokenBody hertz = stability::land(body, stability::landing(body, kDropSpeed), fs);
  const int hertz_pieces = hertz.result.fractured ? static_cast<int>(hertz.result.pieces.size()) : 1;
  std::printf("Hertz t_c %.3e s: E_S %.4e J, %d pieces\n", hertz.contact_time, hertz.strain_energy_uncapped, hertz_pieces);
  // The naive model: E_S ~ 1/dt^2 exactly (linear solve), and the outcome changes with dt.
  CHECK(naive_energy[3] / naive_energy[1] == Approx(16.0).epsilon(0.02));
  CHECK(naive_energy[5] / naive_energy[0] == Approx(std::pow(1000.0 / 30, 2)).epsilon(0.05));
  for (int k = 0; k <= 5; ++k) CHECK(naive_pieces[static_cast<size_t>(k)] == 1);  // 30 Hz to 1 kHz: never breaks
  CHECK(naive_pieces[6] >= 2);                                                    // a 4 kHz step breaks the same landing
  CHECK(naive_stress[1] < 0.05 * body.material.tensile_strength);                 // at 60 Hz the peak stress is a few percent of glass's strength
  // The library's load breaks it (as a 2 m drop of glass does), with a contact time far below any
  // engine step: J / dt underestimates the force 20-300x.
  CHECK(hertz_pieces >= 2);
  CHECK(hertz.contact_time > 1e-6);
  CHECK(hertz.contact_time < 1e-3);
  CHECK(hertz.strain_energy_uncapped > naive_energy[1]);
}

TEST_CASE("Stability: slivers from the split - a quality histogram of the pieces' tets, bounded by the clamping", "[stability][slivers]") {
  // Bisector cuts put cut points where the owners' bisector planes cross the edges: anywhere,
  // including a hair's breadth from a node, which makes needle and sliver sub-tets. The library
  // clamps cut points 10% away from the nodes (SplitSettings::clamp; 0.001 is the smallest it
  // accepts, the naive split).
  const PreparedBody<double>& body = stability::glass_spot();
  const double mean_tet = body.mass.volume / body.mesh.num_tets();
  const double bins[] = {0.1, 1, 2, 5, 10, 20, 180};
  struct Quality {
    std::vector<int> counts;
    double min_deg = 180, min_volume = 1e30;
    int tets = 0;
    size_t pieces = 0;
  };
  auto measure = [&](CutPlacement cut, double clamp) {
    FractureSettings fs;
    fs.cut = cut;
    fs.cut_clamp = clamp;
    fs.max_points = 64;
    fs.tensile_strength = 0;
    fs.seed = 5;
    fs.min_piece_volume_fraction = 0;  // keep every piece: the quality of the split alone
    const FractureResult<double> r = stability::land(body, stability::landing(body, 12.0), fs, false).result;
    REQUIRE(r.fractured);
    Quality q;
    q.counts.assign(std::size(bins), 0);
    q.pieces = r.pieces.size();
    for (const auto& p : r.pieces)
      for (int t = 0; t < p.mesh.num_tets(); ++t) {
        Eigen::Vector3d x[4];
        for (int k = 0; k < 4; ++k) x[k] = p.mesh.nodes.row(p.mesh.tets(t, k)).transpose();
        const double deg = tet_dihedral_angles<double>(x[0], x[1], x[2], x[3]).minCoeff() * 180 / 3.14159265358979323846;
        q.min_deg = std::min(q.min_deg, std::isfinite(deg) ? deg : 0.0);
        q.min_volume = std::min(q.min_volume, tet_signed_volume(x[0], x[1], x[2], x[3]) / mean_tet);
        ++q.tets;
        for (size_t b = 0; b < std::size(bins); ++b)
          if (deg < bins[b]) {
            ++q.counts[b];
            break;
          }
      }
    return q;
  };
  const Quality naive = measure(CutPlacement::Bisector, 1e-3), clamped = measure(CutPlacement::Bisector, 0.1),
                midpoint = measure(CutPlacement::Midpoint, 0.1);
  std::printf(
      "smallest dihedral angle of the pieces' tets (histogram, degrees: <0.1 <1 <2 <5 <10 <20 rest); smallest tet volume / mean "
      "tet volume of the body\n");
  for (const auto& [name, q] : {std::make_pair("Bisector, clamp 0.001", &naive), std::make_pair("Bisector, clamp 0.1  ", &clamped),
                                std::make_pair("Midpoint             ", &midpoint)}) {
    std::printf("  %s (%zu pieces, %5d tets): min %.4f deg, min volume %.2e |", name, q->pieces, q->tets, q->min_deg, q->min_volume);
    for (const int c : q->counts) std::printf(" %d", c);
    std::printf("\n");
  }
  const int naive_below_1 = naive.counts[0] + naive.counts[1], clamped_below_1 = clamped.counts[0] + clamped.counts[1];
  // The naive split: slivers (angles below 1 degree) by the thousand, near-zero volumes.
  CHECK(naive_below_1 > 0.05 * naive.tets);
  // The clamped split: the cut points stay 10% from the nodes, so every sub-tet keeps a volume of
  // the order of clamp^3 of its parent; slivers (< 1 degree) become at least 20x rarer.
  CHECK(clamped.min_volume > 100 * naive.min_volume);
  CHECK(clamped_below_1 * 20 < naive_below_1);
  CHECK(midpoint.min_deg > 1.0);  // the default placement: edge midpoints and centroids, never near a node
  // Not bounded: the clamp bounds the cut points, not the sub-tets' angles (a cone from the
  // interior point over a face triangle can still be flat along one edge). Reported, not asserted.
  if (clamped.min_deg < 1.0)
    WARN("known gap: with the clamp at 0.1 the smallest dihedral angle of the pieces' tets is " << clamped.min_deg << " deg (" << clamped_below_1
                                                                                                << " of " << clamped.tets << " tets below 1 deg)");
}

TEST_CASE("Stability: tiny debris gets huge speeds from a global energy share - merging or local energy bounds them", "[stability][debris]") {
  // The tau solve gives every piece the crack impulses of its faces: with one tau for all
  // (PieceSpeeds::GlobalShare) a crumb with some crack area and almost no mass can take a large
  // share of the released energy and fly off at an absurd speed. Two things bound it:
  //  - merging pieces under the minimum volume (1e-4 of the body, with the cut clamp): a piece of
  //    mass m takes at most all of E_S - E_F, so none is faster than sqrt(2 (E_S - E_F) / (1e-4 M));
  //  - PieceSpeeds::LocalEnergy (the default): a piece only gets the energy released in it, so
  //    even unmerged crumbs stay under the elastic bound v_e = sqrt(2 psi_max / rho) plus the
  //    common momentum correction (velocity/local_energy_limit.hpp).
  const PreparedBody<double>& body = stability::glass_spot();
  const double speed = 12.0;
  auto run = [&](double fraction, std::uint64_t seed, PieceSpeeds speeds) {
    FractureSettings fs;
    fs.cut = CutPlacement::Bisector;
    fs.max_points = 128;
    fs.seed = seed;
    fs.speeds = speeds;
    fs.crack_energy = CrackEnergy::Total;  // all of E_S pays for cracks: many pieces, many crumbs
    fs.min_piece_volume_fraction = fraction;
    if (fraction == 0) fs.cut_clamp = 1e-3;  // the naive split: no clamp (the smallest accepted) and no merging
    FractureResult<double> r = stability::land(body, stability::landing(body, speed), fs).result;
    REQUIRE(r.fractured);
    return r;
  };
  double naive_speed = 0, merged_speed = 0, local_speed = 0, naive_min_volume = 1e30, merged_min_volume = 1e30, cap = 1e30;
  int merged_count = 0, over_bound = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const FractureResult<double> naive = run(0, seed, PieceSpeeds::GlobalShare), merged = run(1e-4, seed, PieceSpeeds::GlobalShare);
    const FractureResult<double> local = run(0, seed, PieceSpeeds::LocalEnergy);
    for (const auto& p : naive.pieces) naive_min_volume = std::min(naive_min_volume, p.volume);
    for (const auto& p : merged.pieces) merged_min_volume = std::min(merged_min_volume, p.volume);
    naive_speed = std::max(naive_speed, max_piece_speed(naive));
    merged_speed = std::max(merged_speed, max_piece_speed(merged));
    local_speed = std::max(local_speed, max_piece_speed(local));
    over_bound += local.max_relative_speed > local.elastic_speed_bound + local.correction_speed + 1e-9;
    merged_count += merged.merged_pieces;
    cap = std::min(cap, std::sqrt(2 * (merged.strain_energy - merged.fracture_energy) / (1e-4 * body.mass.mass)));
    std::printf(
        "seed %llu: unmerged %zu pieces, fastest %.1f m/s | merged %zu pieces (%d merged), fastest %.1f m/s | unmerged, local "
        "energy: fastest %.1f m/s (v_e %.1f m/s, correction %.2f m/s), %.0f%% of E_S - E_F dissipated\n",
        static_cast<unsigned long long>(seed), naive.pieces.size(), max_piece_speed(naive), merged.pieces.size(), merged.merged_pieces,
        max_piece_speed(merged), max_piece_speed(local), local.elastic_speed_bound, local.correction_speed,
        100 * local.dissipated_energy / (local.strain_energy - local.fracture_energy));
  }
  const double V = body.mass.volume;
  std::printf(
      "12 m/s landing: smallest piece: unmerged %.2e of the body, merged %.2e; fastest: unmerged %.1f m/s, merged %.1f m/s (cap %.0f "
      "m/s), unmerged with local energy %.1f m/s\n",
      naive_min_volume / V, merged_min_volume / V, naive_speed, merged_speed, cap, local_speed);
  CHECK(naive_min_volume < 1e-4 * V);
  // Unmerged crumbs with a global share fly faster than any merged piece. (Before cut points were
  // clamped correctly, Bisector crumbs at the nodes flew faster than the cap itself, 366 m/s.)
  CHECK(naive_speed > 1.5 * merged_speed);
  CHECK(merged_count > 0);
  CHECK(merged_min_volume >= 1e-4 * V);
  CHECK(merged_speed <= cap);
  // The same unmerged crumbs held to their own energy: under the elastic bound, and slower.
  CHECK(over_bound == 0);
  CHECK(local_speed < naive_speed / 2);
}

TEST_CASE("Stability: an impact far above the budget - the naive loop's work grows without bound, the budget caps it", "[stability][budget]") {
  // A 60 m/s landing with a low toughness: the energy criterion alone would keep adding points
  // (and cut tets) far past what a scene needs. The points budget stops it and says so.
  const PreparedBody<double>& body = stability::glass_spot();
  auto run = [&](int max_points) {
    FractureSettings fs;
    fs.toughness = 0.5;  // weak glass (J/m^2)
    fs.max_points = max_points;
    FractureResult<double> r = stability::land(body, stability::landing(body, 60.0), fs).result;
    REQUIRE(r.fractured);
    return r;
  };
  const FractureResult<double> unbounded = run(100000), budget = run(64);
  std::printf(
      "60 m/s landing, Gc 0.5 J/m^2: no budget: %d points, %zu pieces, %d cut tets, %.0f ms | budget 64: %d points (reached: %s), %zu "
      "pieces, %d cut tets, %.0f ms\n",
      unbounded.points, unbounded.pieces.size(), unbounded.split_tets,
      unbounded.ms_points + unbounded.ms_split + unbounded.ms_pieces + unbounded.ms_velocity, budget.points,
      budget.points_budget_reached ? "yes" : "no", budget.pieces.size(), budget.split_tets,
      budget.ms_points + budget.ms_split + budget.ms_pieces + budget.ms_velocity);
  CHECK(unbounded.points > 10 * 64);  // the naive loop: an order of magnitude past any scene's need
  CHECK_FALSE(unbounded.points_budget_reached);
  CHECK(budget.points <= 64);
  CHECK(budget.points_budget_reached);  // reported
  CHECK(budget.pieces.size() <= 64);
  CHECK(unbounded.pieces.size() > 5 * budget.pieces.size());
}
