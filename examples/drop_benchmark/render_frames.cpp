#include "render_frames.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#ifdef DROP_HAS_GLTF
#include "render_gltf.hpp"
#endif

namespace render {
namespace {

Eigen::Isometry3d pose(const fracture::BodyState& s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = s.orientation.normalized().toRotationMatrix();
  t.translation() = s.position;
  return t;
}

// The body's colour before it breaks: porcelain white.
const Eigen::Vector3f kBodyColor(0.80f, 0.83f, 0.88f);

// A camera from (azimuth, elevation) that sees every point, centred on them, as close as it can
// be with a margin.
Camera fit_camera(const std::vector<Eigen::Vector3d>& points, double azimuth_deg, double elevation_deg, const Settings& settings,
                  double fov_deg = 30) {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (!points.empty()) {
    lo = hi = points.front();
    for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  Camera c = frame_sphere(0.5 * (lo + hi), 1.0, azimuth_deg, elevation_deg, settings, fov_deg);
  const Eigen::Vector3d fwd = (c.target - c.eye).normalized();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized(), up = right.cross(fwd);
  const double pi = 3.14159265358979323846, margin = 0.80;
  const double tan_v = std::tan(fov_deg * pi / 360) * margin, tan_h = tan_v * settings.width / settings.height;
  double distance = 0.1;
  for (int iteration = 0; iteration < 4; ++iteration) {
    distance = 0.1;
    for (const auto& p : points) {
      const Eigen::Vector3d q = p - c.target;
      distance = std::max({distance, std::abs(q.dot(right)) / tan_h - q.dot(fwd), std::abs(q.dot(up)) / tan_v - q.dot(fwd)});
    }
    // Centre the picture on the points: shift the target by the middle of their projections.
    double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
    for (const auto& p : points) {
      const Eigen::Vector3d q = p - c.target;
      const double z = distance + q.dot(fwd);
      x0 = std::min(x0, q.dot(right) / z), x1 = std::max(x1, q.dot(right) / z);
      y0 = std::min(y0, q.dot(up) / z), y1 = std::max(y1, q.dot(up) / z);
    }
    if (points.empty()) break;
    c.target += distance * (0.5 * (x0 + x1) * right + 0.5 * (y0 + y1) * up);
  }
  c.eye = c.target - distance * fwd;
  return c;
}

// Every vertex of the instances, in the world.
void add_points(const Instance& i, std::vector<Eigen::Vector3d>& points) {
  for (const Eigen::Vector3f& p : i.mesh->positions) points.push_back(i.world_from_mesh * p.cast<double>());
}

}  // namespace

bool DropRecorder::gltf_available() {
#ifdef DROP_HAS_GLTF
  return true;
#else
  return false;
#endif
}

std::vector<Instance> DropRecorder::snapshot(const fracture::World& world) const {
  std::vector<Instance> scene;
  scene.reserve(tracked_.size());
  for (const auto& [id, t] : tracked_) {
    const std::optional<fracture::BodyState> s = world.body_state(id);
    if (!s) continue;
    Instance i;
    i.mesh = t.mesh;
    i.world_from_mesh = pose(*s) * t.body_from_mesh;
    i.outer_color = t.color;
    scene.push_back(std::move(i));
  }
  return scene;
}

void DropRecorder::observe(const drop::DropStep& step) {
  if (!step.world) return;
  const fracture::World& world = *step.world;
  if (step.step < 0) {
    const std::optional<fracture::BodyState> s = world.body_state(step.body);
    if (!s || !step.surface) return;
    Tracked t;
    t.mesh = make_mesh(*step.surface);
    t.body_from_mesh = pose(*s).inverse() * step.world_from_rest;
    t.color = kBodyColor;
    tracked_[step.body] = t;
    const Eigen::RowVector3d extent = step.surface->vertices.colwise().maxCoeff() - step.surface->vertices.colwise().minCoeff();
    body_size_ = extent.maxCoeff();
    previous_ = snapshot(world);
    return;
  }
  last_time_ = step.time;
  if (step.report)
    for (const fracture::FractureEvent& e : step.report->events) {
      if (!tracked_.count(e.parent) || !e.result) continue;
      const fracture::FractureResult<double>& r = *e.result;
      const int base = pieces_seen_;
      pieces_seen_ += static_cast<int>(r.pieces.size());
      if (fracture_time_ < 0) {
        fracture_time_ = step.time;
        frames_.push_back({"before", previous_});
        // Exploded: every piece at the body's pose at the release, pushed out from its centre.
        double mass = 0;
        Eigen::Vector3d center = Eigen::Vector3d::Zero();
        for (const auto& m : r.mass) mass += m.mass, center += m.mass * m.center;
        if (mass > 0) center /= mass;
        exploded_.name = "exploded";
        for (size_t j = 0; j < r.pieces.size(); ++j) {
          Instance i;
          i.mesh = make_mesh(r.pieces[j].surface);
          i.world_from_mesh =
              Eigen::Translation3d(step.world_from_rest.linear() * (settings_.explode * (r.mass[j].center - center))) * step.world_from_rest;
          i.outer_color = piece_color(base + static_cast<int>(j));
          exploded_.scene.push_back(std::move(i));
        }
        double low = std::numeric_limits<double>::max();
        for (const Instance& i : exploded_.scene)
          for (const Eigen::Vector3f& p : i.mesh->positions) low = std::min(low, (i.world_from_mesh * p.cast<double>()).z());
        for (Instance& i : exploded_.scene) i.world_from_mesh.pretranslate(Eigen::Vector3d(0, 0, 0.06 * body_size_ - low));
      }
      tracked_.erase(e.parent);
      for (const fracture::PieceBody& p : e.pieces) {
        // Which piece of the result this body is: its centre of mass (the body frame's origin).
        const Eigen::Vector3d c = p.body_from_rest.inverse().translation();
        size_t best = 0;
        for (size_t j = 1; j < r.pieces.size(); ++j)
          if ((r.mass[j].center - c).squaredNorm() < (r.mass[best].center - c).squaredNorm()) best = j;
        if (r.pieces.empty()) continue;
        Tracked t;
        t.mesh = make_mesh(r.pieces[best].surface);
        t.body_from_mesh = p.body_from_rest;
        t.color = piece_color(base + static_cast<int>(best));
        tracked_[p.id] = t;
      }
    }
  if (fracture_time_ < 0) {
    previous_ = snapshot(world);
    return;
  }
  while (next_after_ < settings_.after.size() && step.time >= fracture_time_ + settings_.after[next_after_] - 1e-9) {
    char name[32];
    std::snprintf(name, sizeof name, "after_%03d", static_cast<int>(std::lround(settings_.after[next_after_] * 1000)));
    frames_.push_back({name, snapshot(world)});
    ++next_after_;
  }
}

WrittenFrames DropRecorder::write(const std::string& dir) const {
  WrittenFrames out;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    out.error = "cannot create '" + dir + "': " + ec.message();
    return out;
  }
  std::vector<Frame> frames = frames_;
  if (fracture_time_ < 0) {
    frames.push_back({"before", previous_});
    out.note = "the body did not break: only before.png";
  } else if (next_after_ < settings_.after.size()) {
    out.note = "the drop ended " + std::to_string(last_time_ - fracture_time_) + " s after the fracture: later frames left out";
  }

  Settings image = settings_.image;
  image.shadow_softness = 0.03 * body_size_;
  image.grid = std::pow(10.0, std::floor(std::log10(body_size_ / 2)));
  if (image.grid * 2.5 <= body_size_ / 2) image.grid *= 2.5;  // 1, 2.5, 10, 25, ... cm
  {
    const double pi = 3.14159265358979323846;
    const double a = (settings_.azimuth_deg + settings_.light_azimuth_deg) * pi / 180, e = settings_.light_elevation_deg * pi / 180;
    image.light_direction = Eigen::Vector3d(std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e));
  }

  // Cameras, all from the same direction, each framing its picture: the pieces nearest their
  // volume's centre, 97% of the volume (far-flung chips may leave the picture).
  auto camera_for = [&](const Frame& f) {
    double volume = 0;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Instance& i : f.scene) {
      volume += i.mesh->volume;
      centre += i.mesh->volume * (i.world_from_mesh * i.mesh->center.cast<double>()).head<2>();
    }
    if (volume > 0) centre /= volume;
    std::vector<std::pair<double, const Instance*>> near;
    for (const Instance& i : f.scene) near.push_back({((i.world_from_mesh * i.mesh->center.cast<double>()).head<2>() - centre).norm(), &i});
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Eigen::Vector3d> points;
    double kept = 0;
    for (const auto& [d, i] : near) {
      if (volume > 0 && kept > 0.97 * volume) break;  // (open surfaces have no volume: all kept)
      kept += i->mesh->volume;
      add_points(*i, points);
    }
    return fit_camera(points, settings_.azimuth_deg, settings_.elevation_deg, image);
  };
  std::vector<std::pair<Frame, Camera>> jobs;
  for (const Frame& f : frames) jobs.push_back({f, camera_for(f)});
  if (!exploded_.scene.empty()) jobs.push_back({exploded_, camera_for(exploded_)});

  double total_ms = 0, total_cpu_ms = 0;
  std::vector<Image> pictures;
  for (const auto& [frame, cam] : jobs) {
    Settings s = image;
    const double r = std::max((cam.eye - cam.target).norm(), body_size_);
    s.floor_fade_start = 1.2 * r;
    s.floor_fade_end = 3 * r;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    pictures.push_back(render(frame.scene, cam, s));
    total_cpu_ms += thread_cpu_ms() - c0;
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string png = (std::filesystem::path(dir) / (frame.name + ".png")).string();
    if (!write_png(png, pictures.back())) {
      out.error = "cannot write '" + png + "'";
      return out;
    }
    out.files.push_back(png);
    out.frames.push_back(frame.name);
#ifdef DROP_HAS_GLTF
    if (settings_.gltf) {
      const std::string glb = (std::filesystem::path(dir) / (frame.name + ".glb")).string();
      std::string error;
      if (!write_gltf(glb, frame.scene, 10 * body_size_, &error)) {
        out.error = error;
        return out;
      }
      out.files.push_back(glb);
    }
#endif
  }
  // overview.png: before, the first and the last after frame, exploded, in a 2 x 2 grid.
  if (pictures.size() >= 4) {
    const std::vector<const Image*> panels{&pictures.front(), &pictures[1], &pictures[pictures.size() - 2], &pictures.back()};
    Image sheet;
    sheet.width = image.width;
    sheet.height = image.height;
    sheet.rgb.assign(static_cast<size_t>(sheet.width) * static_cast<size_t>(sheet.height) * 3, 255);
    const int pw = sheet.width / 2, ph = sheet.height / 2, gap = std::max(1, sheet.width / 640);
    for (int k = 0; k < 4; ++k) {
      const Image& src = *panels[static_cast<size_t>(k)];
      const int ox = (k % 2) * pw, oy = (k / 2) * ph;
      for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x) {
          if (x < gap * (k % 2) || y < gap * (k / 2) || x >= pw - gap * (1 - k % 2) || y >= ph - gap * (1 - k / 2)) continue;
          for (int c = 0; c < 3; ++c) {
            int sum = 0;
            for (int j = 0; j < 2; ++j)
              for (int i = 0; i < 2; ++i) {
                const int sx = std::min(src.width - 1, 2 * x + i), sy = std::min(src.height - 1, 2 * y + j);
                sum += src.rgb[(static_cast<size_t>(sy) * static_cast<size_t>(src.width) + static_cast<size_t>(sx)) * 3 + static_cast<size_t>(c)];
              }
            sheet.rgb[(static_cast<size_t>(oy + y) * static_cast<size_t>(sheet.width) + static_cast<size_t>(ox + x)) * 3 + static_cast<size_t>(c)] =
                static_cast<unsigned char>((sum + 2) / 4);
          }
        }
    }
    const std::string png = (std::filesystem::path(dir) / "overview.png").string();
    if (!write_png(png, sheet)) {
      out.error = "cannot write '" + png + "'";
      return out;
    }
    out.files.push_back(png);
    out.frames.push_back("overview");
  }
  out.render_cpu_ms = jobs.empty() ? 0 : total_cpu_ms / static_cast<double>(jobs.size());
  out.render_ms = jobs.empty() ? 0 : total_ms / static_cast<double>(jobs.size());
  return out;
}

}  // namespace render
