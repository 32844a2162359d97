// drop_benchmark: a headless drop of one breakable body onto a static ground in a real engine.
// With no arguments it runs the embedded default scene (a 0.5 m glass spot from 4 m, Bullet,
// 60 Hz). The last stdout line is one JSON object (see docs/tools.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "../common/json_line.hpp"
#include "drop.hpp"
#include "embedded_mesh.hpp"
#include "engine_scene.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "sweep.hpp"
#ifdef DROP_HAS_RENDER
#include "render_frames.hpp"
#endif

namespace {

using fracture::tools::JsonLine;
constexpr int kOk = 0, kBadInput = 2;

int fail(const std::string& message) {
  std::fprintf(stderr, "drop_benchmark: %s\n", message.c_str());
  std::printf("%s\n", JsonLine().add("error", message).str().c_str());
  return kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  drop::DropConfig c;
  std::string mesh_file;
  CLI::App app{"Drop a breakable body onto the ground in a real physics engine and break it"};
  app.add_option("--engine", c.engine, "Physics engine: bullet, ode or both");
  app.add_option("--mesh", mesh_file, "Closed surface (.obj) to drop instead of the embedded spot");
  app.add_option("--size", c.size, "Largest extent of the body (m; the mesh is scaled to it)");
  app.add_option("--material", c.material_name, "Material preset: glass, porcelain, concrete, marble, ice, pmma");
  app.add_option("--Gc", c.toughness, "Fracture toughness (J/m^2) instead of the material's");
  double length = -1;
  app.add_option("--length", length,
                 "Material length l (m) instead of the material's: the smallest contact patch and the strength's averaging radius");
  app.add_option("--height", c.height, "Height of the body's lowest point above the ground (m)");
  app.add_option("--dt", c.dt, "Engine time step (s)");
  app.add_option("--seed", c.seed, "Seed of the fracture points");
  app.add_option("--seconds", c.seconds, "Simulated time (s)");
  app.add_option("--tets", c.tets, "Target number of tets of the body");
  app.add_option("--max-pieces", c.max_pieces, "Budget of fracture points (pieces) per event");
  std::string speeds = "local";
  app.add_option("--piece-speeds", speeds,
                 "How pieces share E_S - E_F: local (each the energy released in it, the default) or global (one tau, SPEC §7)")
      ->check(CLI::IsMember({"local", "global"}));
  std::string crack_energy = "above-strength";
  app.add_option("--crack-energy", crack_energy,
                 "Which strain energy pays for cracks: above-strength (only what exceeds sigma_t^2 / 2E, the default) or total (all of E_S, SPEC §4)")
      ->check(CLI::IsMember({"above-strength", "total"}));
  std::string share = "stiffness";
  app.add_option("--contact-share", share,
                 "How simultaneous contacts share the impact's force: stiffness (by the body's own stiffness, the default) or engine (as the engine "
                 "split the impulse)")
      ->check(CLI::IsMember({"stiffness", "engine"}));
  app.add_option("--threads", c.threads, "Worker threads of the fracture pipeline (-1: one per hardware thread; 0: none, synchronous)");
  bool no_pace = false;
  app.add_flag("--no-pace", no_pace, "Step as fast as possible instead of at the engine's rate (a single drop paces by default; sweeps never)");
  int delay = -1, max_inserts = -1;
  app.add_option("--delay", delay, "Steps from an impact's decision to its pieces' insertion (FractureSystemSettings::insert_delay_steps)");
  app.add_option("--max-inserts", max_inserts, "Bodies created per step at most (FractureSystemSettings::max_inserts_per_step; 0: no limit)");
  int max_depth = -1;
  app.add_option("--max-depth", max_depth, "Fracture generations: 1 = only the dropped body breaks (default 2: its pieces too)");
  drop::SweepSpec sweep;
  std::string engine = c.engine, csv;
  app.add_option("--sweep", sweep.parameter, "Sweep a parameter: height (linear) or toughness (log-spaced Gc)");
  app.add_option("--from", sweep.from, "Sweep start (m or J/m^2)");
  app.add_option("--to", sweep.to, "Sweep end (m or J/m^2)");
  app.add_option("--steps", sweep.steps, "Sweep points, ends included");
  app.add_option("--repeat", sweep.repeat, "Seeds per point (seed, seed + 1, ...)");
  app.add_option("--jobs", sweep.jobs, "Drops run at once");
  app.add_option("--csv", csv, "Write one row per drop to this CSV file");
  std::string speeds_csv;
  app.add_option("--piece-speeds-csv", speeds_csv, "Write every piece's mass and speed at insertion to this CSV file (one drop)");
  std::string render_dir;
  std::vector<int> render_size{1280, 720};
  app.add_option("--render", render_dir,
                 "Write pictures of the drop into this directory: before.png (just before the first fracture), after_050/200/500.png "
                 "(ms after it), exploded.png (its pieces pushed apart; crack faces orange), overview.png (2 x 2), each scene as .glb");
  app.add_option("--render-size", render_size, "Width and height of the pictures (pixels)")->expected(2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string("command line: ") + e.what());
  }

  fracture::Result<fracture::Material> material = fracture::material_by_name(c.material_name);
  if (!material) return fail(material.error().message);
  c.material = material.value();
  if (c.toughness != 0 && !(c.toughness > 0 && std::isfinite(c.toughness))) return fail("--Gc must be a positive number of J/m^2");
  if (length != -1 && !(length >= 0 && length < 10)) return fail("--length must be in [0, 10) m");
  if (length != -1) c.material.length = length;
  if (!(c.height >= 0 && c.height < 1e4)) return fail("--height must be in [0, 1e4) m");
  if (!(c.dt > 0 && c.dt <= 0.1)) return fail("--dt must be in (0, 0.1] s");
  if (!(c.seconds > 0 && c.seconds <= 600)) return fail("--seconds must be in (0, 600]");
  if (!(c.size > 1e-3 && c.size < 1e3)) return fail("--size must be in (1e-3, 1e3) m");
  if (c.tets < 100 || c.tets > 2000000) return fail("--tets must be in [100, 2e6]");
  if (c.max_pieces < 2) return fail("--max-pieces must be at least 2");
  c.speeds = speeds == "global" ? fracture::PieceSpeeds::GlobalShare : fracture::PieceSpeeds::LocalEnergy;
  c.crack_energy = crack_energy == "total" ? fracture::CrackEnergy::Total : fracture::CrackEnergy::AboveStrength;
  c.contact_share = share == "engine" ? fracture::ContactShare::Engine : fracture::ContactShare::Stiffness;
  if (c.threads < -1 || c.threads > 256) return fail("--threads must be in [-1, 256]");
  if (max_depth != -1 && (max_depth < 1 || max_depth > 8)) return fail("--max-depth must be in [1, 8]");
  if (delay < -1 || delay > 100) return fail("--delay must be in [0, 100] steps");
  if (max_inserts < -1) return fail("--max-inserts must be >= 0");
  c.tune = [max_depth, delay, max_inserts](fracture::FractureSystemSettings& s) {
    if (max_depth != -1) s.max_depth = max_depth;
    if (delay != -1) s.insert_delay_steps = delay;
    if (max_inserts != -1) s.max_inserts_per_step = max_inserts;
  };
  if (!sweep.parameter.empty() && sweep.parameter != "height" && sweep.parameter != "toughness") return fail("--sweep must be height or toughness");
  if (!sweep.parameter.empty() && (!(sweep.steps >= 1 && sweep.steps <= 1000) || !std::isfinite(sweep.from) || !std::isfinite(sweep.to)))
    return fail("--sweep needs --from, --to and --steps in [1, 1000]");
  if (sweep.parameter == "toughness" && !(sweep.from > 0 && sweep.to > 0)) return fail("--sweep toughness needs --from and --to > 0 J/m^2");
  if (sweep.parameter == "height" && !(sweep.from >= 0 && sweep.to >= 0 && sweep.to < 1e4))
    return fail("--sweep height needs --from and --to in [0, 1e4) m");
  if (sweep.repeat < 1 || sweep.repeat > 10000) return fail("--repeat must be in [1, 10000]");
  if (sweep.jobs < 1 || sweep.jobs > 256) return fail("--jobs must be in [1, 256]");
  if (!render_dir.empty() && (!sweep.parameter.empty() || sweep.repeat > 1 || c.engine == "both" || !csv.empty()))
    return fail("--render pictures one drop: not with --sweep, --repeat, --engine both or --csv");
  if (!speeds_csv.empty() && (!sweep.parameter.empty() || sweep.repeat > 1 || c.engine == "both" || !csv.empty()))
    return fail("--piece-speeds-csv records one drop: not with --sweep, --repeat, --engine both or --csv");
  if (render_size.size() != 2 || render_size[0] < 16 || render_size[1] < 16 || render_size[0] > 8192 || render_size[1] > 8192)
    return fail("--render-size needs a width and a height in [16, 8192] pixels");
#ifndef DROP_HAS_RENDER
  if (!render_dir.empty()) return fail("--render: this drop_benchmark was built without stb_image_write and zlib (libstb-dev, zlib1g-dev)");
#else
  render::FrameSettings frame_settings;
  frame_settings.image.width = render_size[0];
  frame_settings.image.height = render_size[1];
  render::DropRecorder recorder(frame_settings);
  if (!render_dir.empty()) c.on_step = [&recorder](const drop::DropStep& step) { recorder.observe(step); };
#endif
  sweep.engines = c.engine == "both" ? std::vector<std::string>{"bullet", "ode"} : std::vector<std::string>{c.engine};
  fracture::Result<fracture::TriMesh<double>> surface =
      mesh_file.empty() ? fracture::parse_obj(drop::kEmbeddedSpotObj, "embedded spot.obj") : fracture::read_obj(mesh_file);
  if (!surface) return fail(surface.error().message);
  c.surface = std::move(surface.value());
  if (!mesh_file.empty()) c.mesh_name = mesh_file;

  if (!sweep.parameter.empty() || sweep.repeat > 1 || sweep.engines.size() > 1 || !csv.empty()) {
    const bool terminal = isatty(2);
    auto progress = [&](int done, int total) {
      if (terminal) {
        const int width = 40, filled = width * done / total;
        std::fprintf(stderr, "\r[%s%s] %d/%d drops", std::string(static_cast<size_t>(filled), '#').c_str(),
                     std::string(static_cast<size_t>(width - filled), ' ').c_str(), done, total);
        if (done == total) std::fprintf(stderr, "\n");
      } else {
        std::fprintf(stderr, "drop %d/%d done\n", done, total);
      }
    };
    const std::vector<drop::DropRun> runs = drop::run_sweep(c, sweep, progress);
    for (const drop::DropRun& run : runs)
      if (!run.result.error.empty()) return fail(run.result.error);
    if (!csv.empty() && !drop::write_csv(csv, runs)) return fail("cannot write '" + csv + "'");
    std::printf("%s", drop::summary_table(sweep, runs).c_str());
    int broke = 0;
    for (const drop::DropRun& run : runs) broke += run.result.fractured ? 1 : 0;
    JsonLine json;
    json.add("drops", static_cast<int>(runs.size())).add("fractured", broke).add("sweep", sweep.parameter.empty() ? "none" : sweep.parameter);
    if (!csv.empty()) json.add("csv", csv);
    std::printf("%s\n", json.str().c_str());
    return kOk;
  }
  c.pace = !no_pace;
  const drop::DropResult r = drop::run_drop(c);
  if (!r.error.empty()) return fail(r.error);
  const double Gc = c.toughness > 0 ? c.toughness : c.material.toughness;
  std::printf("drop: %s, %.3g m of %s (Gc %.3g J/m^2), %d tets, from %.3g m, %s at dt %.4g s, seed %llu\n", c.mesh_name.c_str(), c.size,
              c.material_name.c_str(), Gc, r.tets, c.height, c.engine.c_str(), c.dt, static_cast<unsigned long long>(c.seed));
  if (r.fractured)
    std::printf(
        "  broke into %d pieces in %d event(s); first impact: speed change %.3g m/s, strain energy %.4g J, crack energy %.4g J\n"
        "  fracture %.2f ms: on the workers load %.2f, solve %.2f, points %.2f, split %.2f, pieces %.2f, velocity %.2f, shapes %.2f; "
        "on the simulation thread %.2f (%.1f us per body, %d bodies); preparation %.1f ms\n"
        "  steps (engine + update): mean engine %.3f ms, p99 %.2f ms, max %.2f ms; longest update() %.2f ms; pieces entered %d "
        "steps after their impact\n"
        "  mass error %.2e, momentum error %.2e, swap energy excess %.1e, max energy ratio %.4f; %d convex parts\n"
        "  fastest piece %.2f m/s (%.2f times the impact's speed change); dissipated %.3g J of E_S - E_F\n",
        r.pieces, r.events, r.impact_speed_change, r.strain_energy, r.fracture_energy, r.fracture_ms, r.ms_load, r.ms_solve, r.ms_points, r.ms_split,
        r.ms_pieces, r.ms_velocity, r.ms_shapes, r.ms_world, r.world_us_per_piece, r.bodies_created, r.prepare_ms, r.step_ms, r.p99_step_ms,
        r.max_step_ms, r.max_update_ms, r.insert_latency_steps, r.mass_rel_error, r.momentum_rel_error, r.max_swap_energy_excess, r.max_energy_ratio,
        r.collision_parts, r.max_piece_speed, r.max_piece_speed / std::max(r.impact_speed_change, 1e-30), r.dissipated_energy);
  for (size_t i = 0; i < r.event_ms.size(); ++i) {
    const fracture::FractureTimings& t = r.event_ms[i];
    std::printf(
        "  event %zu: %d pieces; workers %.1f ms (solve %.1f, split %.1f, pieces %.1f, shapes %.1f); simulation thread: swap %.2f ms, "
        "waited %.1f ms\n",
        i + 1, r.event_pieces[i], t.pipeline, t.load + t.solve, t.points + t.split, t.pieces + t.velocity, t.shapes, t.world, t.wait);
  }
  if (!r.fractured)
    std::printf("  did not break%s%s (preparation %.1f ms, mean step %.3f ms)\n", r.unbroken ? ": " : "", r.first_unbroken_reason.c_str(),
                r.prepare_ms, r.step_ms);

#ifdef DROP_HAS_RENDER
  if (!render_dir.empty()) {
    const render::WrittenFrames written = recorder.write(render_dir);
    if (!written.error.empty()) return fail("--render: " + written.error);
    std::string names;
    for (const std::string& f : written.frames) names += (names.empty() ? "" : ", ") + f;
    std::printf("  pictures in %s: %s (%.0f ms per %dx%d frame, %.0f ms CPU)%s%s\n", render_dir.c_str(), names.c_str(), written.render_ms,
                render_size[0], render_size[1], written.render_cpu_ms, render::DropRecorder::gltf_available() ? ", and each as .glb" : "",
                written.note.empty() ? "" : ("; " + written.note).c_str());
  }
#endif

  if (!speeds_csv.empty()) {
    std::FILE* f = std::fopen(speeds_csv.c_str(), "w");
    if (!f) return fail("cannot write " + speeds_csv);
    std::fprintf(f, "engine,speeds,event,mass_kg,speed_m_s,speed_change_m_s\n");
    for (const auto& [event, mass, speed] : r.piece_speeds)
      std::fprintf(f, "%s,%s,%d,%.9g,%.9g,%.9g\n", c.engine.c_str(), speeds.c_str(), static_cast<int>(event), mass, speed, r.impact_speed_change);
    std::fclose(f);
  }
  JsonLine json;
  json.add("engine", c.engine).add("mesh", c.mesh_name).add("tets", r.tets).add("material", c.material_name).add("Gc", Gc);
  json.add("height", c.height).add("dt", c.dt).add("seed", static_cast<long long>(c.seed)).add("fractured", r.fractured);
  json.add("events", r.events).add("pieces", r.pieces).add("strain_energy", r.strain_energy).add("fracture_energy", r.fracture_energy);
  json.add("max_principal_stress", r.max_principal_stress);
  json.add("fracture_ms", r.fracture_ms).add("mass_rel_error", r.mass_rel_error).add("momentum_rel_error", r.momentum_rel_error);
  json.add("max_swap_energy_excess", r.max_swap_energy_excess).add("max_energy_ratio", r.max_energy_ratio).add("hash", r.hash);
  json.add("threads", c.threads).add("paced", c.pace).add("max_update_ms", r.max_update_ms).add("p99_step_ms", r.p99_step_ms);
  json.add("max_step_ms", r.max_step_ms).add("insert_latency_steps", r.insert_latency_steps).add("world_us_per_piece", r.world_us_per_piece);
  json.add("speed_change", r.impact_speed_change).add("max_piece_speed", r.max_piece_speed).add("dissipated_energy", r.dissipated_energy);
  std::printf("%s\n", json.str().c_str());
  return kOk;
}
