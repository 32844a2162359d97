#include "render.hpp"

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace render {
namespace {

using Vec3f = Eigen::Vector3f;

float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

// Calls write(x, y, depth) for every pixel centre inside the screen triangle s (pixels), with
// the depth interpolated linearly in screen space.
template <class Write>
void raster_triangle(const Eigen::Vector2f (&s)[3], const float (&d)[3], int width, int height, Write&& write) {
  const float area = (s[1].x() - s[0].x()) * (s[2].y() - s[0].y()) - (s[1].y() - s[0].y()) * (s[2].x() - s[0].x());
  if (!(std::abs(area) > 1e-12f)) return;
  const float inv = 1.0f / area;
  const float min_x = std::min({s[0].x(), s[1].x(), s[2].x()}), max_x = std::max({s[0].x(), s[1].x(), s[2].x()});
  const float min_y = std::min({s[0].y(), s[1].y(), s[2].y()}), max_y = std::max({s[0].y(), s[1].y(), s[2].y()});
  const int x0 = std::max(0, static_cast<int>(std::floor(min_x - 0.5f))), x1 = std::min(width - 1, static_cast<int>(std::ceil(max_x - 0.5f)));
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y - 0.5f))), y1 = std::min(height - 1, static_cast<int>(std::ceil(max_y - 0.5f)));
  if (x0 > x1 || y0 > y1) return;
  // Barycentric weights w0 (of vertex 0) and w1 as affine functions of the pixel centre.
  auto edge = [&](int a, int b, float px, float py) {
    return ((s[b].x() - s[a].x()) * (py - s[a].y()) - (s[b].y() - s[a].y()) * (px - s[a].x())) * inv;
  };
  const float w0_dx = -(s[2].y() - s[1].y()) * inv, w1_dx = -(s[0].y() - s[2].y()) * inv;
  for (int y = y0; y <= y1; ++y) {
    const float py = static_cast<float>(y) + 0.5f, px = static_cast<float>(x0) + 0.5f;
    float w0 = edge(1, 2, px, py), w1 = edge(2, 0, px, py);
    for (int x = x0; x <= x1; ++x, w0 += w0_dx, w1 += w1_dx) {
      const float w2 = 1.0f - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      write(x, y, w0 * d[0] + w1 * d[1] + w2 * d[2]);
    }
  }
}

Vec3f hsv(float h, float s, float v) {
  h = h - std::floor(h);
  const float c = v * s, x = c * (1 - std::abs(std::fmod(h * 6, 2.0f) - 1)), m = v - c;
  Vec3f rgb;
  switch (static_cast<int>(h * 6) % 6) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  return (rgb + Vec3f::Constant(m)).array().pow(2.2f).matrix();  // to linear
}

// 12 points of a Poisson disk in the unit disk, and the centre.
constexpr float kDisk[13][2] = {{0, 0},
                                {-0.613f, 0.617f},
                                {0.170f, -0.040f},
                                {-0.299f, 0.791f},
                                {0.645f, 0.493f},
                                {-0.651f, 0.717f},
                                {0.421f, 0.027f},
                                {-0.817f, -0.271f},
                                {-0.705f, -0.668f},
                                {0.977f, -0.108f},
                                {0.063f, -0.616f},
                                {0.142f, 0.904f},
                                {-0.271f, -0.345f}};

}  // namespace

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

std::shared_ptr<const Mesh> make_mesh(const fracture::TriMesh<double>& surface) {
  auto m = std::make_shared<Mesh>();
  const int nv = surface.num_vertices(), nf = surface.num_faces();
  m->positions.resize(static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i) m->positions[static_cast<size_t>(i)] = surface.vertices.row(i).transpose().cast<float>();
  m->outer_normals.assign(static_cast<size_t>(nv), Vec3f::Zero());
  m->faces.resize(static_cast<size_t>(nf));
  m->crack.assign(static_cast<size_t>(nf), 0);
  const bool tagged = surface.tags.size() == nf;
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3i t = surface.faces.row(f).transpose();
    m->faces[static_cast<size_t>(f)] = t;
    const bool crack = tagged && surface.tags[f] == fracture::TriMesh<double>::kCrackTag;
    m->crack[static_cast<size_t>(f)] = crack ? 1 : 0;
    m->crack_faces += crack ? 1 : 0;
    if (crack) continue;
    const Vec3f& a = m->positions[static_cast<size_t>(t[0])];
    const Vec3f n = (m->positions[static_cast<size_t>(t[1])] - a).cross(m->positions[static_cast<size_t>(t[2])] - a);  // area weighted
    for (int k = 0; k < 3; ++k) m->outer_normals[static_cast<size_t>(t[k])] += n;
  }
  for (Vec3f& n : m->outer_normals) n = n.norm() > 0 ? Vec3f(n.normalized()) : Vec3f::UnitZ();
  for (const Vec3f& p : m->positions) m->center += p;
  if (nv > 0) m->center /= static_cast<float>(nv);
  for (const Vec3f& p : m->positions) m->radius = std::max(m->radius, (p - m->center).norm());
  double volume = 0;
  for (const Eigen::Vector3i& t : m->faces)
    volume += m->positions[static_cast<size_t>(t[0])].cast<double>().dot(
                  m->positions[static_cast<size_t>(t[1])].cast<double>().cross(m->positions[static_cast<size_t>(t[2])].cast<double>())) /
              6;
  m->volume = static_cast<float>(std::max(0.0, volume));
  return m;
}

Eigen::Vector3f piece_color(int i) {
  // Hues between green-cyan and violet (never near the cracks' orange), spread by the golden ratio.
  const float t = std::fmod(0.5f + 0.618034f * static_cast<float>(i), 1.0f);
  return hsv(0.42f + 0.40f * t, 0.16f + 0.06f * std::fmod(0.37f * static_cast<float>(i), 1.0f), 0.94f);
}

Camera frame_sphere(const Eigen::Vector3d& target, double radius, double azimuth_deg, double elevation_deg, const Settings& settings,
                    double vertical_fov_deg) {
  const double pi = 3.14159265358979323846;
  const double aspect = static_cast<double>(settings.width) / settings.height;
  const double v = vertical_fov_deg * pi / 180, h = 2 * std::atan(std::tan(v / 2) * aspect);
  const double distance = radius / std::sin(std::min(v, h) / 2);
  const double az = azimuth_deg * pi / 180, el = elevation_deg * pi / 180;
  Camera c;
  c.target = target;
  c.eye = target + distance * Eigen::Vector3d(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el));
  c.vertical_fov_deg = vertical_fov_deg;
  return c;
}

Image render(const std::vector<Instance>& scene, const Camera& camera, const Settings& settings) {
  // DROP_RENDER_PROFILE=1 prints the time of each pass on stderr.
  static const bool profile = std::getenv("DROP_RENDER_PROFILE") != nullptr;
  double t_last = thread_cpu_ms();
  auto lap = [&](const char* what) {
    if (!profile) return;
    const double now = thread_cpu_ms();
    std::fprintf(stderr, "render: %s %.1f ms (CPU)\n", what, now - t_last);
    t_last = now;
  };
  const int S = std::max(1, settings.supersample);
  const int W = settings.width * S, H = settings.height * S;
  const size_t pixels = static_cast<size_t>(W) * static_cast<size_t>(H);

  // Camera basis.
  const Vec3f eye = camera.eye.cast<float>();
  const Vec3f fwd = (camera.target - camera.eye).normalized().cast<float>();
  Vec3f right = fwd.cross(Vec3f::UnitZ());
  right = right.norm() > 1e-6f ? Vec3f(right.normalized()) : Vec3f::UnitX();
  const Vec3f up = right.cross(fwd);
  const float focal = 0.5f * static_cast<float>(H) / static_cast<float>(std::tan(camera.vertical_fov_deg * 3.14159265358979 / 360));
  const float cx = 0.5f * static_cast<float>(W), cy = 0.5f * static_cast<float>(H);

  // The scene in world coordinates.
  struct Placed {
    std::vector<Vec3f> p, n;
    const Mesh* mesh;
    Vec3f outer, crack;
  };
  std::vector<Placed> placed;
  placed.reserve(scene.size());
  for (const Instance& inst : scene) {
    if (!inst.mesh) continue;
    Placed q;
    q.mesh = inst.mesh.get();
    q.outer = inst.outer_color;
    q.crack = inst.crack_color;
    const Eigen::Matrix3f R = inst.world_from_mesh.linear().cast<float>();
    const Vec3f t = inst.world_from_mesh.translation().cast<float>();
    q.p.reserve(q.mesh->positions.size());
    q.n.reserve(q.mesh->positions.size());
    for (size_t i = 0; i < q.mesh->positions.size(); ++i) {
      q.p.push_back(R * q.mesh->positions[i] + t);
      q.n.push_back(R * q.mesh->outer_normals[i]);
    }
    placed.push_back(std::move(q));
  }
  struct TriRef {
    int inst, face;
  };
  std::vector<TriRef> tris;
  for (size_t i = 0; i < placed.size(); ++i)
    for (size_t f = 0; f < placed[i].mesh->faces.size(); ++f) tris.push_back({static_cast<int>(i), static_cast<int>(f)});

  lap("setup");
  // Camera pass: 1/z and the triangle of every pixel.
  std::vector<float> inv_z(pixels, 0.0f);
  std::vector<int> tri_of(pixels, -1);
  const float near_z = 0.02f;
  for (size_t k = 0; k < tris.size(); ++k) {
    const Placed& q = placed[static_cast<size_t>(tris[k].inst)];
    const Eigen::Vector3i& f = q.mesh->faces[static_cast<size_t>(tris[k].face)];
    Eigen::Vector2f s[3];
    float d[3];
    bool ok = true;
    for (int j = 0; j < 3; ++j) {
      const Vec3f v = q.p[static_cast<size_t>(f[j])] - eye;
      const float z = v.dot(fwd);
      if (z < near_z) ok = false;
      s[j] = {cx + focal * v.dot(right) / z, cy - focal * v.dot(up) / z};
      d[j] = 1.0f / z;
    }
    if (!ok) continue;
    const int id = static_cast<int>(k);
    raster_triangle(s, d, W, H, [&](int x, int y, float depth) {
      const size_t p = static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
      if (depth > inv_z[p]) {
        inv_z[p] = depth;
        tri_of[p] = id;
      }
    });
  }

  lap("camera pass");
  // Shadow map: orthographic along the key light; stores the largest height towards the light.
  const Vec3f L = settings.light_direction.normalized().cast<float>();
  Vec3f lx = L.cross(Vec3f::UnitY());
  if (lx.norm() < 1e-3f) lx = L.cross(Vec3f::UnitX());
  lx.normalize();
  const Vec3f ly = L.cross(lx);
  float min_u = std::numeric_limits<float>::max(), max_u = -min_u, min_v = min_u, max_v = -min_u;
  for (const Placed& q : placed)
    for (const Vec3f& p : q.p) {
      min_u = std::min(min_u, p.dot(lx)), max_u = std::max(max_u, p.dot(lx));
      min_v = std::min(min_v, p.dot(ly)), max_v = std::max(max_v, p.dot(ly));
    }
  const int SM = std::max(64, settings.shadow_map);
  const float pad = static_cast<float>(settings.shadow_softness) * 2 + 0.01f;
  min_u -= pad, max_u += pad, min_v -= pad, max_v += pad;
  const float texel = std::max(max_u - min_u, max_v - min_v) / static_cast<float>(SM);
  std::vector<float> shadow(static_cast<size_t>(SM) * static_cast<size_t>(SM), -std::numeric_limits<float>::max());
  if (!placed.empty() && texel > 0) {
    for (const TriRef& t : tris) {
      const Placed& q = placed[static_cast<size_t>(t.inst)];
      const Eigen::Vector3i& f = q.mesh->faces[static_cast<size_t>(t.face)];
      Eigen::Vector2f s[3];
      float d[3];
      for (int j = 0; j < 3; ++j) {
        const Vec3f& p = q.p[static_cast<size_t>(f[j])];
        s[j] = {(p.dot(lx) - min_u) / texel, (p.dot(ly) - min_v) / texel};
        d[j] = p.dot(L);
      }
      raster_triangle(s, d, SM, SM, [&](int x, int y, float depth) {
        float& h = shadow[static_cast<size_t>(y) * static_cast<size_t>(SM) + static_cast<size_t>(x)];
        h = std::max(h, depth);
      });
    }
  }
  const float soft = static_cast<float>(settings.shadow_softness);
  const float radius = texel > 0 ? soft / texel : 0;  // of the filter (texels)
  // Tiles of the shadow map with the largest and smallest height in them and their neighbours:
  // where a whole filter lies in one tile's neighbourhood and the point is above every height
  // (lit) or below every one (in shadow), one look-up does.
  const int tile = std::max(8, static_cast<int>(std::ceil(radius)) + 2);
  const int tiles = (SM + tile - 1) / tile;
  const size_t tile_count = static_cast<size_t>(tiles) * static_cast<size_t>(tiles);
  std::vector<float> tile_max(tile_count, -std::numeric_limits<float>::max()), tile_min(tile_count, std::numeric_limits<float>::max());
  for (int y = 0; y < SM; ++y)
    for (int x = 0; x < SM; ++x) {
      const size_t t = static_cast<size_t>(y / tile) * static_cast<size_t>(tiles) + static_cast<size_t>(x / tile);
      const float h = shadow[static_cast<size_t>(y) * static_cast<size_t>(SM) + static_cast<size_t>(x)];
      tile_max[t] = std::max(tile_max[t], h);
      tile_min[t] = std::min(tile_min[t], h);
    }
  {
    std::vector<float> grown_max = tile_max, grown_min = tile_min;
    for (int y = 0; y < tiles; ++y)
      for (int x = 0; x < tiles; ++x)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            const size_t t = static_cast<size_t>(y) * static_cast<size_t>(tiles) + static_cast<size_t>(x);
            if (xx < 0 || yy < 0 || xx >= tiles || yy >= tiles) {
              grown_min[t] = -std::numeric_limits<float>::max();  // beyond the map: lit
              continue;
            }
            const size_t o = static_cast<size_t>(yy) * static_cast<size_t>(tiles) + static_cast<size_t>(xx);
            grown_max[t] = std::max(grown_max[t], tile_max[o]);
            grown_min[t] = std::min(grown_min[t], tile_min[o]);
          }
    tile_max.swap(grown_max);
    tile_min.swap(grown_min);
  }
  // 1 where the map's height at texel (x, y) is at most h (lit there).
  auto open = [&](int x, int y, float h) {
    if (x < 0 || y < 0 || x >= SM || y >= SM) return 1.0f;
    return shadow[static_cast<size_t>(y) * static_cast<size_t>(SM) + static_cast<size_t>(x)] <= h ? 1.0f : 0.0f;
  };
  // Fraction of the key light that reaches p (1: lit): 13 bilinear comparisons over the disk.
  auto lit = [&](const Vec3f& p, float bias) {
    if (placed.empty() || !(texel > 0)) return 1.0f;
    const float u = (p.dot(lx) - min_u) / texel, v = (p.dot(ly) - min_v) / texel, h = p.dot(L) + bias;
    if (u < 0 || v < 0 || u >= static_cast<float>(SM) || v >= static_cast<float>(SM)) return 1.0f;
    const size_t t = static_cast<size_t>(static_cast<int>(v) / tile) * static_cast<size_t>(tiles) + static_cast<size_t>(static_cast<int>(u) / tile);
    if (tile_max[t] <= h) return 1.0f;
    if (tile_min[t] > h) return 0.0f;
    float seen = 0;
    for (const auto& o : kDisk) {
      const float su = u + o[0] * radius - 0.5f, sv = v + o[1] * radius - 0.5f;
      const int x = static_cast<int>(std::floor(su)), y = static_cast<int>(std::floor(sv));
      const float fx = su - static_cast<float>(x), fy = sv - static_cast<float>(y);
      seen += (1 - fy) * ((1 - fx) * open(x, y, h) + fx * open(x + 1, y, h)) + fy * ((1 - fx) * open(x, y + 1, h) + fx * open(x + 1, y + 1, h));
    }
    return seen / 13.0f;
  };

  lap("shadow map");
  // Lights (linear RGB).
  const Vec3f key_color(1.0f, 0.96f, 0.90f), sky(0.36f, 0.39f, 0.44f), ground(0.20f, 0.19f, 0.18f);
  const float key = 0.80f;
  const Vec3f F = Vec3f(0.55f, 0.75f, 0.35f).normalized();  // fill light, from the other side
  const float fill = 0.22f;
  const Vec3f floor_albedo(0.50f, 0.49f, 0.47f);
  // The background continues the far floor (lit, unshadowed) and darkens a little upwards.
  const Vec3f horizon = floor_albedo.cwiseProduct(sky * 1.25f + key_color * (key * std::max(0.0f, L.z())) + Vec3f::Constant(fill * F.z()));
  const Vec3f zenith = horizon.cwiseProduct(Vec3f(0.78f, 0.83f, 0.92f));
  const Eigen::Vector2f target_xy = camera.target.head<2>().cast<float>();

  std::vector<Vec3f> color(pixels);
  std::vector<int> inst_of(pixels, -1);
  for (size_t p = 0; p < pixels; ++p)
    if (tri_of[p] >= 0) inst_of[p] = tris[static_cast<size_t>(tri_of[p])].inst;

  // The colour seen through the point (fx, fy) of the image (pixels), on triangle `tri` at 1/z
  // `iz` (tri < 0: the floor or the sky), for a sample `spread` pixels wide.
  auto shade = [&](float fx, float fy, int tri, float iz, float spread) -> Vec3f {
    {
      const float xn = (fx - cx) / focal, yn = (cy - fy) / focal;
      const Vec3f dir = fwd + right * xn + up * yn;  // unit depth along fwd
      const Vec3f view = dir.normalized();
      const Vec3f background = horizon + (zenith - horizon) * smoothstep(0.0f, 0.6f, view.z());
      if (tri >= 0) {
        const TriRef& t = tris[static_cast<size_t>(tri)];
        const Placed& q = placed[static_cast<size_t>(t.inst)];
        const Eigen::Vector3i& f = q.mesh->faces[static_cast<size_t>(t.face)];
        const Vec3f P = eye + dir / iz;
        const Vec3f &a = q.p[static_cast<size_t>(f[0])], &b = q.p[static_cast<size_t>(f[1])], &c = q.p[static_cast<size_t>(f[2])];
        const Vec3f fn = (b - a).cross(c - a);
        const bool crack = q.mesh->crack[static_cast<size_t>(t.face)] != 0;
        Vec3f N;
        if (crack) {
          N = fn.normalized();
        } else {
          const float area = fn.squaredNorm();
          const float w0 = area > 0 ? (c - b).cross(P - b).dot(fn) / area : 1.0f / 3;
          const float w1 = area > 0 ? (a - c).cross(P - c).dot(fn) / area : 1.0f / 3;
          N = w0 * q.n[static_cast<size_t>(f[0])] + w1 * q.n[static_cast<size_t>(f[1])] + (1 - w0 - w1) * q.n[static_cast<size_t>(f[2])];
          N = N.norm() > 0 ? Vec3f(N.normalized()) : Vec3f(fn.normalized());
        }
        const Vec3f V = -view;
        if (N.dot(V) < 0 && crack) N = -N;
        const float nv = std::max(0.0f, N.dot(V));
        const Vec3f albedo = crack ? q.crack : q.outer;
        const float sh = lit(P + N * (2.5f * texel), 1.5f * texel);
        const float nl = std::max(0.0f, N.dot(L)), nf = std::max(0.0f, N.dot(F));
        const Vec3f ambient = ground + (sky - ground) * (0.5f + 0.5f * N.z());
        Vec3f c_out = albedo.cwiseProduct(ambient * 1.25f + key_color * (key * nl * sh) + Vec3f::Constant(fill * nf));
        const Vec3f Hk = (L + V).normalized();
        if (crack) {
          c_out += key_color * (0.06f * std::pow(std::max(0.0f, N.dot(Hk)), 16.0f) * sh);
        } else {
          c_out += key_color * (0.45f * std::pow(std::max(0.0f, N.dot(Hk)), 90.0f) * sh);  // glaze
          c_out += (sky * 0.9f) * (0.25f * std::pow(1.0f - nv, 4.0f));                     // rim
        }
        return c_out;
      } else if (dir.z() < 0) {
        const float s = -eye.z() / dir.z();
        const Vec3f P = eye + dir * s;
        Vec3f albedo = floor_albedo;
        if (settings.grid > 0) {
          // Thin lines, their width a constant fraction of a pixel's footprint so they stay smooth.
          const float g = static_cast<float>(settings.grid);
          const float footprint = spread * s / focal / std::max(0.05f, -view.z());
          const float width = std::max(0.004f, 0.7f * footprint);
          const float gx = std::abs(P.x() / g - std::round(P.x() / g)) * g, gy = std::abs(P.y() / g - std::round(P.y() / g)) * g;
          const float line = 1.0f - smoothstep(0.0f, width, std::min(gx, gy));
          albedo *= 1.0f - 0.07f * line * std::min(1.0f, 0.004f / width);
        }
        const float sh = lit(P, 0.5f * texel);
        Vec3f c_floor = albedo.cwiseProduct(sky * 1.25f + key_color * (key * L.z() * sh) + Vec3f::Constant(fill * F.z()));
        const float fade =
            smoothstep(static_cast<float>(settings.floor_fade_start), static_cast<float>(settings.floor_fade_end), (P.head<2>() - target_xy).norm());
        return c_floor + (background - c_floor) * fade;
      }
      return background;
    }
  };
  // Blocks of S x S samples that see one triangle (or only the floor) are shaded once, at their
  // centre (1/z is affine in the image, so the mean of the samples is the centre's).
  for (int Y = 0; Y < settings.height; ++Y)
    for (int X = 0; X < settings.width; ++X) {
      const size_t first = static_cast<size_t>(Y * S) * static_cast<size_t>(W) + static_cast<size_t>(X * S);
      bool uniform = true;
      float iz = 0;
      for (int j = 0; j < S && uniform; ++j)
        for (int i = 0; i < S; ++i) {
          const size_t p = first + static_cast<size_t>(j) * static_cast<size_t>(W) + static_cast<size_t>(i);
          if (tri_of[p] != tri_of[first]) {
            uniform = false;
            break;
          }
          iz += inv_z[p];
        }
      if (uniform) {
        const Vec3f c = shade(static_cast<float>(X * S) + 0.5f * static_cast<float>(S), static_cast<float>(Y * S) + 0.5f * static_cast<float>(S),
                              tri_of[first], iz / static_cast<float>(S * S), static_cast<float>(S));
        for (int j = 0; j < S; ++j)
          for (int i = 0; i < S; ++i) color[first + static_cast<size_t>(j) * static_cast<size_t>(W) + static_cast<size_t>(i)] = c;
        continue;
      }
      for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i) {
          const size_t p = first + static_cast<size_t>(j) * static_cast<size_t>(W) + static_cast<size_t>(i);
          color[p] = shade(static_cast<float>(X * S + i) + 0.5f, static_cast<float>(Y * S + j) + 0.5f, tri_of[p], inv_z[p], 1.0f);
        }
    }

  lap("shading");
  // Outlines: object pixels within two pixels of another piece, or of the floor.
  if (settings.outlines) {
    std::vector<float> darken(pixels, 1.0f);
    const int reach = S;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t p = static_cast<size_t>(y) * static_cast<size_t>(W) + static_cast<size_t>(x);
        const int me = inst_of[p];
        if (me < 0) continue;
        float dark = 1.0f;
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) {
            if (std::abs(dx) + std::abs(dy) > reach) continue;
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
            const size_t o = static_cast<size_t>(yy) * static_cast<size_t>(W) + static_cast<size_t>(xx);
            const int other = inst_of[o];
            if (other == me) continue;
            if (other < 0) {
              dark = std::min(dark, 0.55f);
            } else if (2 * (std::abs(dx) + std::abs(dy)) <= reach) {  // both sides darken: half as far
              dark = std::min(dark, 0.45f);
            }
          }
        darken[p] = dark;
      }
    for (size_t p = 0; p < pixels; ++p) color[p] *= darken[p];
  }

  lap("outlines");
  // Box filter, then sRGB-like encoding.
  Image out;
  out.width = settings.width;
  out.height = settings.height;
  out.rgb.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 3);
  const float norm = 1.0f / static_cast<float>(S * S);
  constexpr int kLut = 4096;
  static const std::vector<unsigned char> encode = [] {
    std::vector<unsigned char> t(kLut + 1);
    for (int i = 0; i <= kLut; ++i)
      t[static_cast<size_t>(i)] = static_cast<unsigned char>(std::lround(255.0 * std::pow(static_cast<double>(i) / kLut, 1 / 2.2)));
    return t;
  }();
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      Vec3f sum = Vec3f::Zero();
      for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i) sum += color[static_cast<size_t>(y * S + j) * static_cast<size_t>(W) + static_cast<size_t>(x * S + i)];
      sum *= norm;
      for (int k = 0; k < 3; ++k) {
        const int i = static_cast<int>(std::clamp(sum[k], 0.0f, 1.0f) * kLut + 0.5f);
        out.rgb[(static_cast<size_t>(y) * static_cast<size_t>(out.width) + static_cast<size_t>(x)) * 3 + static_cast<size_t>(k)] =
            encode[static_cast<size_t>(i)];
      }
    }
  lap("downsample");
  return out;
}

}  // namespace render
