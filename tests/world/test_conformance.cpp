// The conformance suite every engine adapter must pass: FractureSystem driving the real engine
// (no mocks) through fracture::World. Each case runs for every engine built in.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <thread>
#include <set>

#include "drop.hpp"
#include "embedded_mesh.hpp"
#include "engine_scene.hpp"
#include "world/small_spot.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/tetrahedralize.hpp"
#include "fracture/detail/statistics.hpp"

namespace {

// FRACTURE_WORKER_THREADS (CTest runs the suite with 0 as well): FractureSystem's worker threads,
// -1 (one per hardware thread, the default) when unset.
int worker_threads() {
  const char* v = std::getenv("FRACTURE_WORKER_THREADS");
  return v && *v ? std::atoi(v) : -1;
}

fracture::FractureSystemSettings system_settings() {
  fracture::FractureSystemSettings s;
  s.worker_threads = worker_threads();
  return s;
}

// When a body dropped from `height` (m) lands (s).
double landing_time(double height) { return std::sqrt(2 * height / 9.81); }

// Drop heights of the glass body below: just above the height where it breaks (5-6 m, the load
// shared by its four feet), higher, and high enough for pieces that break again. At 60 Hz ODE
// creates energy from about 8 m (the body sinks a fifth of its size into the ground in the step
// it lands, and the pieces are pushed out of it).
constexpr double kBreaks = 6.5, kHigher = 10.0, kHigh = 16.0;

// A 0.3 m glass spot of about 3000 tets: quick to mesh and prepare, breaks from about 5 m.
drop::DropConfig glass_drop(const std::string& engine, double height, std::uint64_t seed = 1) {
  static const fracture::TriMesh<double> spot = fracture::parse_obj(drop::kEmbeddedSpotObj).value();
  drop::DropConfig c;
  c.engine = engine;
  c.surface = spot;
  c.size = 0.3;
  c.material = fracture::materials::glass();
  c.height = height;
  c.seed = seed;
  c.tets = 3000;
  c.max_pieces = 48;
  c.seconds = landing_time(height) + 0.9;
  c.threads = worker_threads();
  return c;
}

using fracture::detail::median;

}  // namespace

TEST_CASE("Conformance: a glass body dropped from 6.5 m breaks - from 2 cm it does not", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  const drop::DropResult high = drop::run_drop(glass_drop(engine, kBreaks));
  REQUIRE(high.error.empty());
  CHECK(high.fractured);
  CHECK(high.pieces >= 2);
  const drop::DropResult low = drop::run_drop(glass_drop(engine, 0.02));
  REQUIRE(low.error.empty());
  CHECK_FALSE(low.fractured);
  CHECK(low.pieces == 1);
}

TEST_CASE("Conformance: a body resting on the ground for 10 s never breaks", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  drop::DropConfig c = glass_drop(engine, 0.0);
  c.seconds = 10;
  const drop::DropResult r = drop::run_drop(c);
  REQUIRE(r.error.empty());
  CHECK_FALSE(r.fractured);
  CHECK(r.unbroken == 0);  // not even an impact was considered
}

TEST_CASE("Conformance: mass and momentum across the swap and no energy from the engine after it", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    drop::DropConfig c = glass_drop(engine, kBreaks, seed);
    c.seconds = landing_time(kBreaks) + 2;  // 2 s after the impact
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.error.empty());
    INFO("seed " << seed << ": " << r.pieces << " pieces, mass error " << r.mass_rel_error << ", momentum error " << r.momentum_rel_error
                 << ", max energy ratio " << r.max_energy_ratio << ", swap energy excess " << r.max_swap_energy_excess);
    REQUIRE(r.fractured);
    CHECK(r.mass_rel_error < 1e-6);
    CHECK(r.momentum_rel_error < 1e-6);
    CHECK(r.max_energy_ratio <= 1.01);
    CHECK(r.max_swap_energy_excess <= 1e-5);  // float engine state (Bullet's btScalar): measured up to 4e-7
  }
}

TEST_CASE("Conformance: the piece count does not depend on the engine's time step", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  const double height = GENERATE(kBreaks, kHigher);
  INFO(engine << ", drop from " << height << " m");
  auto median_pieces = [&](double dt) {
    std::vector<double> pieces;
    for (std::uint64_t seed = 1; seed <= (height == kBreaks ? 10u : 5u); ++seed) {
      drop::DropConfig c = glass_drop(engine, height, seed);
      c.dt = dt;
      c.seconds = landing_time(height) + 0.15;                                // the first impact and its events
      c.tune = [](fracture::FractureSystemSettings& s) { s.max_depth = 1; };  // the first fracture only
      const drop::DropResult r = drop::run_drop(c);
      REQUIRE(r.error.empty());
      pieces.push_back(r.pieces);
    }
    return median(pieces);
  };
  const double coarse = median_pieces(1.0 / 60), fine = median_pieces(1.0 / 240);
  INFO("median pieces at 60 Hz: " << coarse << ", at 240 Hz: " << fine);
  CHECK(coarse > 1);
  CHECK(std::abs(coarse - fine) <= 0.15 * std::max(coarse, fine));
}

TEST_CASE("Conformance: the same drop breaks alike in every engine", "[conformance]") {
  // The force of a landing on four feet shared by the body's stiffness, not by each engine's
  // split of the impulse: the engines' strain energies and counts agree (medians of 3 seeds).
  const std::vector<std::string> engines = drop::available_engines();
  if (engines.size() < 2) return;  // nothing to compare: CI builds both engines (FRACTURE_REQUIRE_ALL_BACKENDS)
  const double height = GENERATE(kBreaks, kHigher);
  std::vector<double> energy, pieces;
  for (const std::string& engine : engines) {
    std::vector<double> e, p;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      drop::DropConfig c = glass_drop(engine, height, seed);
      c.seconds = landing_time(height) + 0.15;
      c.tune = [](fracture::FractureSystemSettings& s) { s.max_depth = 1; };
      const drop::DropResult r = drop::run_drop(c);
      REQUIRE(r.error.empty());
      REQUIRE(r.fractured);
      e.push_back(r.strain_energy);
      p.push_back(r.pieces);
    }
    energy.push_back(median(e));
    pieces.push_back(median(p));
    INFO(engine << " from " << height << " m: median E_S " << energy.back() << " J, " << pieces.back() << " pieces");
  }
  for (std::size_t k = 1; k < engines.size(); ++k) {
    INFO(engines[k] << " against " << engines[0] << " from " << height << " m: E_S " << energy[k] << " / " << energy[0] << " J, pieces " << pieces[k]
                    << " / " << pieces[0]);
    CHECK(energy[k] / energy[0] == Approx(1).margin(0.1));
    CHECK(pieces[k] / pieces[0] == Approx(1).margin(0.15));
  }
}

TEST_CASE("Conformance: the same drop and seed give the same pieces - another seed other pieces", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  const drop::DropResult a = drop::run_drop(glass_drop(engine, kBreaks, 7)), b = drop::run_drop(glass_drop(engine, kBreaks, 7));
  const drop::DropResult other = drop::run_drop(glass_drop(engine, kBreaks, 8));
  REQUIRE(a.fractured);
  CHECK(a.hash == b.hash);
  CHECK(a.pieces == b.pieces);
  CHECK(a.hash != other.hash);
}

TEST_CASE("Conformance: the same drop gives the same pieces with 0, 1, 2 and 4 worker threads", "[conformance][threads]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  // Few, large pieces that break again: the later events depend on the world after the first swap.
  auto drop_with = [&](std::uint64_t seed, int threads, bool warm_up = true) {
    drop::DropConfig c = glass_drop(engine, kHigh, seed);
    c.threads = threads;
    c.seconds = landing_time(kHigh) + 1.4;
    c.max_pieces = 8;
    c.tune = [warm_up](fracture::FractureSystemSettings& s) {
      s.max_depth = 3;
      s.min_breakable_size = 0.05;
      s.warm_up = warm_up;
    };
    drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.error.empty());
    REQUIRE(r.fractured);
    CHECK(r.insert_latency_steps == fracture::FractureSystemSettings{}.insert_delay_steps);
    return r;
  };
  std::uint64_t seed = 1;
  drop::DropResult synchronous = drop_with(seed, 0);
  while (synchronous.events < 2 && seed < 6) synchronous = drop_with(++seed, 0);
  INFO("seed " << seed << ": " << synchronous.events << " events, " << synchronous.pieces << " pieces, hash " << synchronous.hash);
  REQUIRE(synchronous.events >= 2);
  for (int threads : {1, 2, 4}) {
    const drop::DropResult r = drop_with(seed, threads);
    INFO(threads << " threads: " << r.events << " events, " << r.pieces << " pieces, hash " << r.hash);
    CHECK(r.hash == synchronous.hash);
    CHECK(r.events == synchronous.events);
    CHECK(r.pieces == synchronous.pieces);
  }
  // The warm-up run on the workers (FractureSystemSettings::warm_up) changes nothing either.
  const drop::DropResult cold = drop_with(seed, 2, false);
  CHECK(cold.hash == synchronous.hash);
  // An engine's own job system in place of the system's pool: here one that runs each task on a
  // thread of its own (std::thread, detached, joined through a counter), in no particular order.
  struct ThreadPerTask final : fracture::Executor {
    std::mutex mutex;
    std::condition_variable idle;
    int running = 0;
    ~ThreadPerTask() override {
      std::unique_lock<std::mutex> lock(mutex);
      idle.wait(lock, [this] { return running == 0; });
    }
    void submit(std::function<void()> task) override {
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++running;
      }
      std::thread([this, task = std::move(task)] {
        task();
        std::lock_guard<std::mutex> lock(mutex);
        if (--running == 0) idle.notify_all();
      }).detach();
    }
    int concurrency() const override { return 3; }
  } jobs;
  drop::DropConfig c = glass_drop(engine, kHigh, seed);
  c.executor = &jobs;
  c.seconds = landing_time(kHigh) + 1.4;
  c.max_pieces = 8;
  c.tune = [](fracture::FractureSystemSettings& s) {
    s.max_depth = 3;
    s.min_breakable_size = 0.05;
  };
  const drop::DropResult own = drop::run_drop(c);
  REQUIRE(own.error.empty());
  INFO("the engine's executor: " << own.events << " events, hash " << own.hash);
  CHECK(own.hash == synchronous.hash);
}

TEST_CASE("Conformance: a large piece breaks again when it hits hard", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  int deeper = 0;
  for (std::uint64_t seed = 1; seed <= 6 && deeper == 0; ++seed) {
    drop::DropConfig c = glass_drop(engine, kHigh, seed);
    c.seconds = landing_time(kHigh) + 1.4;
    c.max_pieces = 8;  // few, large pieces
    c.tune = [](fracture::FractureSystemSettings& s) {
      s.max_depth = 3;
      s.min_breakable_size = 0.05;
    };
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.error.empty());
    deeper += static_cast<int>(std::count_if(r.event_depths.begin(), r.event_depths.end(), [](int d) { return d > 0; }));
  }
  CHECK(deeper > 0);
}

TEST_CASE("Conformance: budgets are honoured and reported", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  auto reached = [](const drop::DropResult& r, fracture::Budget budget) {
    return std::any_of(r.budgets.begin(), r.budgets.end(), [&](const fracture::BudgetReached& b) { return b.budget == budget; });
  };
  SECTION("pieces per event") {
    drop::DropConfig c = glass_drop(engine, kHigher);
    c.tune = [](fracture::FractureSystemSettings& s) {
      s.max_pieces_per_event = 4;
      s.max_depth = 1;
    };
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.fractured);
    CHECK(r.pieces <= 4);
    CHECK(reached(r, fracture::Budget::PiecesPerEvent));
  }
  SECTION("live debris") {
    drop::DropConfig c = glass_drop(engine, kHigh);
    c.seconds = landing_time(kHigh) + 1.4;
    c.max_pieces = 6;  // few, large pieces that break again
    c.tune = [](fracture::FractureSystemSettings& s) {
      s.max_debris = 6;
      s.min_breakable_size = 0.05;
      s.max_depth = 4;
    };
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.fractured);
    INFO("pieces " << r.pieces << " in " << r.events << " events, bodies at the end " << r.bodies);
    CHECK(r.pieces > 6);   // pieces keep coming ...
    CHECK(r.bodies <= 6);  // ... the oldest make room
    CHECK(reached(r, fracture::Budget::Debris));
  }
  SECTION("recursion depth") {
    drop::DropConfig c = glass_drop(engine, kHigh);
    c.tune = [](fracture::FractureSystemSettings& s) {
      s.max_depth = 1;
      s.min_breakable_size = 0.0;
    };
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.fractured);
    CHECK(r.events == 1);
  }
  SECTION("scene tet budget") {
    drop::DropConfig c = glass_drop(engine, kBreaks);
    c.tune = [](fracture::FractureSystemSettings& s) { s.tet_budget = 500; };
    const drop::DropResult r = drop::run_drop(c);
    REQUIRE(r.error.empty());
    CHECK_FALSE(r.fractured);
    CHECK(reached(r, fracture::Budget::Tets));
  }
}

namespace {

const fracture::TetMesh<double>& small_spot() { return test::small_spot(test::SpotUp::Y); }

fracture::BreakableDesc glass_body(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  fracture::BreakableDesc d;
  d.mesh = small_spot();
  d.material = fracture::materials::glass();
  d.position = position;
  d.linear_velocity = velocity;
  d.fracture.max_points = 32;
  return d;
}

}  // namespace

TEST_CASE("Conformance: two breakable bodies hitting each other both break", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  auto scene = drop::make_scene(engine, 0.5, 0.0);
  fracture::FractureSystem system(scene->world(), system_settings());
  // 240 Hz: at 16 m/s closing speed a 60 Hz step moves them a body length through each other,
  // and not every engine has continuous collision detection for convex hulls.
  const auto a = system.add_body(glass_body({-0.2, 0, 1.5}, {8, 0, 0}));
  const auto b = system.add_body(glass_body({0.2, 0, 1.5}, {-8, 0, 0}));
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  std::set<fracture::BodyId> broken;
  for (int k = 0; k < 80; ++k) {  // a third of a second: they meet before they fall far
    scene->step(1.0 / 240);
    for (const auto& e : system.update().events) broken.insert(e.parent);
  }
  CHECK(broken.count(a.value()) == 1);
  CHECK(broken.count(b.value()) == 1);
}

TEST_CASE("Conformance: a body prepared on the worker thread is unbreakable until ready", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  auto scene = drop::make_scene(engine, 0.5, 0.0);
  fracture::FractureSystemSettings settings = system_settings();
  if (settings.worker_threads == 0) settings.worker_threads = 1;  // this case is about the workers
  settings.prepare_on_worker = true;
  fracture::FractureSystem system(scene->world(), settings);
  fracture::BreakableDesc body = glass_body({0, 0, 2}, {0, 0, 0});
  body.fracture.tensile_strength = 0;  // the energy decides: this case is about the worker, not the threshold
  const auto id = system.add_body(body);
  REQUIRE(id.ok());
  CHECK(system.is_breakable(id.value()));
  CHECK_FALSE(system.is_prepared(id.value()));                 // add_body returned before the factorization
  REQUIRE(scene->world().body_state(id.value()).has_value());  // but the rigid body exists and falls
  system.wait_until_prepared();
  const fracture::StepReport& report = system.update();
  REQUIRE(report.prepared.size() == 1);
  CHECK(report.prepared[0] == id.value());
  CHECK(system.is_prepared(id.value()));
  CHECK(system.prepared_tets() == small_spot().num_tets());
  bool broke = false;
  for (int k = 0; k < 90 && !broke; ++k) {
    scene->step(1.0 / 60);
    broke = !system.update().events.empty();
  }
  CHECK(broke);
}

namespace {

// A real engine whose contact events, and the broken body's state, come from a recording: the
// pieces are still created in the engine, but everything FractureSystem reads is the same for
// every engine.
class ReplayWorld final : public fracture::World {
 public:
  explicit ReplayWorld(fracture::World& engine) : engine_(engine) {}
  fracture::BodyId create_body(const fracture::RigidBodyDesc& d) override { return engine_.create_body(d); }
  void destroy_body(fracture::BodyId id) override { engine_.destroy_body(id); }
  std::optional<fracture::BodyState> body_state(fracture::BodyId id) const override {
    if (id == recorded_body) return recorded_state;
    return engine_.body_state(id);
  }
  fracture::ContactEvents contact_events() const override { return {events.data(), events.size()}; }
  void clear_contact_events() override { events.clear(); }
  double collision_margin() const override { return engine_.collision_margin(); }
  Eigen::Vector3d gravity() const override { return {0, 0, -9.81}; }
  double step_size() const override { return 1.0 / 60; }

  std::vector<fracture::ContactEvent> events;
  fracture::BodyId recorded_body;
  fracture::BodyState recorded_state;

 private:
  fracture::World& engine_;
};

}  // namespace

TEST_CASE("Conformance: the same recorded impact gives the same pieces in every engine", "[conformance]") {
  std::vector<std::string> hashes;
  for (const std::string& engine : drop::available_engines()) {
    auto scene = drop::make_scene(engine, 0.5, 0.0);
    ReplayWorld replay(scene->world());
    fracture::FractureSystem system(replay, system_settings());
    const auto id = system.add_body(glass_body({0, 0, 1}, {0, 0, 0}));
    REQUIRE(id.ok());
    const fracture::PreparedBody<double>& body = *system.prepared_body(id.value());
    // The recording: the body just after landing flat from 12 m, one contact under its lowest node.
    fracture::BodyState s;
    s.position = Eigen::Vector3d(0, 0, 1) + body.mass.center;
    const fracture::PrincipalFrame<double> frame = fracture::principal_frame<double>(body.mass.inertia);
    s.orientation = Eigen::Quaterniond(frame.axes).normalized();
    s.mass = body.mass.mass;
    s.principal_inertia = frame.moments;
    replay.recorded_body = id.value();
    replay.recorded_state = s;
    int lowest = 0;
    body.mesh.nodes.col(2).minCoeff(&lowest);
    fracture::ContactEvent e;
    e.a = id.value();
    e.inverse_mass_a = 1 / s.mass;
    e.point = Eigen::Vector3d(0, 0, 1) + body.mesh.nodes.row(lowest).transpose();
    e.normal = Eigen::Vector3d::UnitZ();
    e.impulse = Eigen::Vector3d(0, 0, s.mass * std::sqrt(2 * 9.81 * kHigher));
    replay.events = {e};
    // The impact is decided at the first step without a hit; its pieces enter insert_delay_steps later.
    for (int k = 0; k <= system.settings().insert_delay_steps; ++k) {
      system.update();
      replay.events.clear();
    }
    const fracture::StepReport& report = system.update();
    REQUIRE(report.events.size() == 1);
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(report.events[0].hash));
    INFO(engine << ": " << report.events[0].pieces.size() << " pieces, hash " << hash);
    CHECK(report.events[0].pieces.size() >= 2);
    hashes.push_back(hash);
  }
  REQUIRE(!hashes.empty());
  for (const std::string& h : hashes) CHECK(h == hashes.front());
}

namespace {

// A 20 cm, 1 kg box standing on the ground (z = 0) at x.
fracture::RigidBodyDesc contract_box(double x) {
  fracture::RigidBodyDesc d;
  d.parts.resize(1);
  for (int i = 0; i < 8; ++i) d.parts[0].emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  d.mass = 1;
  d.principal_inertia = Eigen::Vector3d::Constant(1.0 / 6 * 0.04);
  d.position = {x, 0, 0.1};
  return d;
}

}  // namespace

// docs/engine_contract.md on the World alone (no FractureSystem): refusals, resting impulses and
// their conventions, step numbering, batches and stale ids, sleeping.
TEST_CASE("Conformance: the World contract on a resting box", "[conformance]") {
  const std::string engine = GENERATE(from_range(drop::available_engines()));
  INFO(engine);
  auto scene = drop::make_scene(engine, 0.5, 0.0);
  fracture::World& world = scene->world();
  const double dt = 1.0 / 60, g = world.gravity().norm();
  CHECK(world.collision_margin() >= 0);

  fracture::RigidBodyDesc bad = contract_box(0);
  bad.name = "contract box";
  bad.mass = 0;
  CHECK_FALSE(world.create_body(bad).valid());
  CHECK_THAT(world.last_error(), Catch::Contains("create_body('contract box')") && Catch::Contains("mass 0 kg"));

  const fracture::BodyId box = world.create_body(contract_box(0));
  REQUIRE(box.valid());
  for (int k = 0; k < 60; ++k) scene->step(dt);
  world.clear_contact_events();
  scene->step(dt);
  Eigen::Vector3d received = Eigen::Vector3d::Zero();
  REQUIRE(world.contact_events().size > 0);
  for (const fracture::ContactEvent& e : world.contact_events()) {
    CHECK(e.a == box);  // the tracked dynamic body is a
    CHECK(e.b != box);
    CHECK(e.inverse_mass_a == Approx(1.0));
    CHECK(e.inverse_mass_b == 0);                   // the static ground
    CHECK(e.normal.z() == Approx(1).margin(1e-6));  // from b (the ground) towards a
    CHECK(e.point.z() == Approx(0).margin(2e-3));   // on a's bottom face
    CHECK(e.step == 0);
    received += e.impulse;
  }
  CHECK(received.z() == Approx(g * dt).epsilon(1e-3));  // m g dt: the impulse a resting body receives

  world.clear_contact_events();
  for (int k = 0; k < 3; ++k) scene->step(dt);
  int last = 0;
  for (const fracture::ContactEvent& e : world.contact_events()) {
    CHECK(e.step >= last);
    last = e.step;
  }
  CHECK(last == 2);

  // A batch replacing the box: one refused (its id invalid, the message naming its index).
  std::vector<fracture::RigidBodyDesc> descs = {contract_box(1), contract_box(2)};
  descs[1].principal_inertia.x() = -1;
  std::vector<fracture::BodyId> out(2);
  world.create_bodies(descs.data(), descs.size(), box, out.data());
  CHECK_FALSE(world.body_state(box).has_value());
  REQUIRE(out[0].valid());
  CHECK(out[0] != box);  // a stale id never comes back
  CHECK_FALSE(out[1].valid());
  CHECK_THAT(world.last_error(), Catch::StartsWith("create_bodies[1]") && Catch::Contains("principal inertia"));
  world.destroy_body(box);  // stale: ignored
  REQUIRE(world.body_state(out[0]).has_value());

  for (int k = 0; k < 5 * 60; ++k) {  // at rest: asleep within a few seconds
    scene->step(dt);
    world.clear_contact_events();
  }
  CHECK(world.body_state(out[0])->asleep);
  CHECK(world.body_state(out[0])->position.z() == Approx(0.1).margin(2e-3));
}
