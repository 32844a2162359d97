// bench_soak: many consecutive drops with recursive fracture in each engine (issue 8's soak).
//
// The drops are dealt to --lanes independent lanes (drop d goes to lane d mod lanes). A lane is
// one long-lived engine world and FractureSystem: it drops a glass spot, simulates it for
// --seconds (the spot breaks, its large pieces can break again up to --depth), removes every body
// the drop left and drops the next one, with seed --seed + d. --jobs threads run the lanes
// (--jobs 1: one after the other), and --worker prepares bodies on FractureSystem's worker thread
// (with wait_until_prepared() after each add_body, as a repeatable run must). The lanes, not the
// threads, define the work, so the final hash (of every fracture event's pieces, lane by lane)
// must not depend on --jobs or --worker.
//
// Checks and reports: NaN/Inf in any body state at any step, events and their depths, the final
// hash, and the process's resident memory (VmRSS at checkpoints, VmHWM = peak) from
// /proc/self/status. One JSON line per engine at the end.
//
// Usage: bench_soak [--engine bullet|ode|both] [--drops 1000] [--lanes 4] [--jobs 1] [--worker]
//                   [--tets 1500] [--height 6] [--seconds 2] [--depth 2] [--max-pieces 12] [--seed 1]
//                   [--csv FILE]
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "embedded_mesh.hpp"
#include "engine_scene.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/world/fracture_system.hpp"
#include "fracture/detail/fnv1a.hpp"

namespace {

struct Options {
  std::string engine = "both";
  int drops = 1000, lanes = 4, jobs = 1, tets = 1500, depth = 2, max_pieces = 12;
  bool worker = false;
  double height = 6, seconds = 2, dt = 1.0 / 60;
  std::uint64_t seed = 1;
  std::string csv;
};

// kB of a /proc/self/status field ("VmRSS", "VmHWM").
long status_kb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.compare(0, key.size(), key) == 0) return std::atol(line.c_str() + key.size());
  return -1;
}

std::uint64_t fnv(std::uint64_t h, std::uint64_t v) { return fracture::detail::fnv1a_u64(h, v); }

bool finite_state(const fracture::BodyState& s) {
  return s.position.allFinite() && s.orientation.coeffs().allFinite() && s.linear_velocity.allFinite() && s.angular_velocity.allFinite();
}

struct LaneResult {
  std::uint64_t hash = 1469598103934665603ULL;
  int drops = 0, events = 0, deep_events = 0, broken_drops = 0, pieces = 0, nan_states = 0, errors = 0, max_depth_seen = 0;
  long long steps = 0;
  std::string first_error;
};

struct Checkpoint {
  int drops_done;
  long rss_kb, hwm_kb;
  double seconds;
};

class Soak {
 public:
  Soak(const Options& o, std::string engine, const fracture::TetMesh<double>& mesh) : o_(o), engine_(std::move(engine)), mesh_(mesh) {}

  LaneResult run_lane(int lane) {
    LaneResult r;
    auto scene = drop::make_scene(engine_, 0.5, 0.0);
    fracture::FractureSystemSettings settings;
    settings.max_depth = o_.depth;
    settings.min_breakable_size = 0.05;
    settings.max_pieces_per_event = o_.max_pieces;
    settings.prepare_on_worker = o_.worker;
    fracture::FractureSystem system(scene->world(), settings);
    fracture::World& world = scene->world();
    const double lowest = mesh_.nodes.col(2).minCoeff();
    const int steps = static_cast<int>(std::ceil(o_.seconds / o_.dt - 1e-9));
    for (int d = lane; d < o_.drops; d += o_.lanes) {
      fracture::BreakableDesc desc;
      desc.mesh = mesh_;
      desc.material = fracture::materials::glass();
      desc.position = Eigen::Vector3d(0, 0, o_.height - lowest);
      desc.fracture.seed = o_.seed + static_cast<std::uint64_t>(d);
      desc.fracture.max_points = o_.max_pieces;
      // A little spin that depends on the drop, so the drops land differently.
      desc.angular_velocity = Eigen::Vector3d(0.3 * std::sin(d), 0.3 * std::cos(1.7 * d), 0);
      fracture::Result<fracture::BodyId> id = system.add_body(desc);
      if (!id) {
        ++r.errors;
        if (r.first_error.empty()) r.first_error = id.error().message;
        continue;
      }
      system.wait_until_prepared();
      std::set<fracture::BodyId> family{id.value()};
      bool broke = false;
      for (int k = 0; k < steps; ++k) {
        scene->step(o_.dt);
        const fracture::StepReport& report = system.update();
        ++r.steps;
        for (const auto& e : report.errors) {
          ++r.errors;
          if (r.first_error.empty()) r.first_error = e.message;
        }
        for (const auto& e : report.events) {
          if (!family.count(e.parent)) continue;
          family.erase(e.parent);
          for (const auto& p : e.pieces) family.insert(p.id);
          r.hash = fnv(fnv(r.hash, e.hash), static_cast<std::uint64_t>(e.depth));
          ++r.events;
          broke = true;
          if (e.depth > 0) ++r.deep_events;
          r.max_depth_seen = std::max(r.max_depth_seen, e.depth);
        }
        for (const fracture::BodyId b : family)
          if (auto s = world.body_state(b); !s || !finite_state(*s)) ++r.nan_states;
      }
      r.hash = fnv(r.hash, family.size());
      r.pieces += static_cast<int>(family.size());
      r.broken_drops += broke ? 1 : 0;
      ++r.drops;
      for (const fracture::BodyId b : family) world.destroy_body(b);
      system.update();  // forgets the removed bodies
      checkpoint();
    }
    return r;
  }

  void checkpoint() {
    const int done = ++done_;
    if (done % std::max(1, o_.drops / 10) == 0 || done == o_.drops) {
      std::lock_guard<std::mutex> lock(mutex_);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
      checkpoints_.push_back({done, status_kb("VmRSS"), status_kb("VmHWM"), s});
      std::fprintf(stderr, "%s: %d/%d drops, RSS %.1f MB, peak %.1f MB, %.0f s\n", engine_.c_str(), done, o_.drops, status_kb("VmRSS") / 1024.0,
                   status_kb("VmHWM") / 1024.0, s);
    }
  }

  std::vector<LaneResult> run() {
    t0_ = std::chrono::steady_clock::now();
    std::vector<LaneResult> results(static_cast<size_t>(o_.lanes));
    std::atomic<int> next{0};
    auto work = [&] {
      for (int lane; (lane = next++) < o_.lanes;) results[static_cast<size_t>(lane)] = run_lane(lane);
    };
    std::vector<std::thread> threads;
    for (int j = 1; j < std::min(o_.jobs, o_.lanes); ++j) threads.emplace_back(work);
    work();
    for (auto& t : threads) t.join();
    return results;
  }

  const std::vector<Checkpoint>& checkpoints() const { return checkpoints_; }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }

 private:
  const Options& o_;
  std::string engine_;
  const fracture::TetMesh<double>& mesh_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
  std::vector<Checkpoint> checkpoints_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"bench_soak: consecutive drops with recursive fracture; memory, NaN, hash independent of threads"};
  app.add_option("--engine", o.engine, "bullet, ode or both");
  app.add_option("--drops", o.drops, "drops per engine")->check(CLI::PositiveNumber);
  app.add_option("--lanes", o.lanes, "independent worlds the drops are dealt to (defines the work)")->check(CLI::PositiveNumber);
  app.add_option("--jobs", o.jobs, "threads running the lanes")->check(CLI::PositiveNumber);
  app.add_flag("--worker", o.worker, "prepare bodies on FractureSystem's worker thread");
  app.add_option("--tets", o.tets, "tets of the dropped body")->check(CLI::PositiveNumber);
  app.add_option("--height", o.height, "drop height of the lowest point (m)");
  app.add_option("--seconds", o.seconds, "simulated time per drop (s)");
  app.add_option("--dt", o.dt, "engine step (s)");
  app.add_option("--depth", o.depth, "FractureSystemSettings::max_depth (>= 2: pieces break again)");
  app.add_option("--max-pieces", o.max_pieces, "pieces per event");
  app.add_option("--seed", o.seed, "seed of drop 0 (drop d uses seed + d)");
  app.add_option("--csv", o.csv, "append one row per engine");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> engines;
  for (const std::string& e : drop::available_engines())
    if (o.engine == "both" || o.engine == e) engines.push_back(e);
  if (engines.empty()) {
    std::printf("{\"error\": \"engine '%s' is not built in\"}\n", o.engine.c_str());
    return 2;
  }
  // A 0.3 m glass spot, z up, meshed once.
  fracture::TriMesh<double> s = fracture::parse_obj(drop::kEmbeddedSpotObj).value();
  const Eigen::RowVector3d lo = s.vertices.colwise().minCoeff(), hi = s.vertices.colwise().maxCoeff();
  s.vertices = (s.vertices.rowwise() - 0.5 * (lo + hi)) * (0.3 / (hi - lo).maxCoeff());
  Eigen::Matrix3d y_up_to_z_up;
  y_up_to_z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  s.vertices = s.vertices * y_up_to_z_up.transpose();
  fracture::TetrahedralizeSettings t;
  t.target_tets = o.tets;
  t.measure = false;
  auto mesh = fracture::tetrahedralize(s, t);
  if (!mesh) {
    std::printf("{\"error\": \"%s\"}\n", mesh.error().message.c_str());
    return 2;
  }
  int status = 0;
  for (const std::string& engine : engines) {
    Soak soak(o, engine, mesh.value());
    const std::vector<LaneResult> lanes = soak.run();
    LaneResult total;
    std::uint64_t hash = 1469598103934665603ULL;
    for (const LaneResult& l : lanes) {
      hash = fnv(hash, l.hash);
      total.drops += l.drops;
      total.events += l.events;
      total.deep_events += l.deep_events;
      total.broken_drops += l.broken_drops;
      total.pieces += l.pieces;
      total.nan_states += l.nan_states;
      total.errors += l.errors;
      total.steps += l.steps;
      total.max_depth_seen = std::max(total.max_depth_seen, l.max_depth_seen);
      if (total.first_error.empty()) total.first_error = l.first_error;
    }
    const double seconds = soak.seconds();
    std::string rss = "[";
    for (const Checkpoint& c : soak.checkpoints()) rss += (rss.size() > 1 ? ", " : "") + std::to_string(c.rss_kb / 1024);
    rss += "]";
    char h[32];
    std::snprintf(h, sizeof h, "%016llx", static_cast<unsigned long long>(hash));
    std::printf(
        "{\"engine\": \"%s\", \"drops\": %d, \"lanes\": %d, \"jobs\": %d, \"worker\": %s, \"tets\": %d, \"height\": %g, \"seconds\": %g, "
        "\"depth\": %d, \"broken_drops\": %d, \"events\": %d, \"deep_events\": %d, \"max_depth_seen\": %d, \"pieces\": %d, \"steps\": %lld, "
        "\"nan_states\": %d, \"errors\": %d, \"first_error\": \"%s\", \"rss_mb_checkpoints\": %s, \"peak_rss_mb\": %.1f, \"wall_s\": %.1f, "
        "\"hash\": \"%s\"}\n",
        engine.c_str(), total.drops, o.lanes, o.jobs, o.worker ? "true" : "false", mesh->num_tets(), o.height, o.seconds, o.depth, total.broken_drops,
        total.events, total.deep_events, total.max_depth_seen, total.pieces, total.steps, total.nan_states, total.errors, total.first_error.c_str(),
        rss.c_str(), status_kb("VmHWM") / 1024.0, seconds, h);
    std::fflush(stdout);
    if (!o.csv.empty()) {
      std::ofstream csv(o.csv, std::ios::app);
      csv << engine << ',' << total.drops << ',' << o.lanes << ',' << o.jobs << ',' << (o.worker ? 1 : 0) << ',' << total.broken_drops << ','
          << total.events << ',' << total.deep_events << ',' << total.nan_states << ',' << total.errors << ',' << status_kb("VmHWM") / 1024.0 << ','
          << seconds << ',' << h << '\n';
    }
    if (total.nan_states != 0 || total.errors != 0) status = 1;
  }
  return status;
}
