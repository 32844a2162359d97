// drop_benchmark --render: the pictures the fixture drop:render wrote (DROP_RENDER_DIR) exist, are
// not blank, show the body, and show orange crack faces exactly where there are cracks.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb/stb_image.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct Stats {
  int width = 0, height = 0;
  double luminance_sd = 0;     // over the image (0..255)
  double crack_fraction = 0;   // pixels of the cracks' orange
  double object_fraction = 0;  // pixels much darker or brighter than the floor and the sky (the body, its shadow)
};

Stats stats_of(const std::string& path) {
  Stats s;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &s.width, &s.height, &channels, 3);
  REQUIRE(data != nullptr);
  const long n = static_cast<long>(s.width) * s.height;
  double sum = 0, sum2 = 0;
  long crack = 0, dark = 0;
  for (long i = 0; i < n; ++i) {
    const double r = data[3 * i], g = data[3 * i + 1], b = data[3 * i + 2];
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    sum += y;
    sum2 += y * y;
    if (r > 120 && r - b > 90 && r - g > 40) ++crack;
    if (y < 170 || y > 225) ++dark;
  }
  stbi_image_free(data);
  const double mean = sum / static_cast<double>(n);
  s.luminance_sd = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
  s.crack_fraction = static_cast<double>(crack) / static_cast<double>(n);
  s.object_fraction = static_cast<double>(dark) / static_cast<double>(n);
  return s;
}

std::string file(const char* name) { return std::string(DROP_RENDER_DIR) + "/" + name; }

bool is_glb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in && std::string(magic, 4) == "glTF";
}

}  // namespace

TEST_CASE("drop_benchmark --render: the body before the fracture, whole (no crack colour)") {
  const Stats s = stats_of(file("before.png"));
  CHECK(s.width == 640);
  CHECK(s.height == 360);
  CHECK(s.luminance_sd > 8);
  CHECK(s.object_fraction > 0.03);
  CHECK(s.crack_fraction < 0.0005);
}

TEST_CASE("drop_benchmark --render: pieces after the fracture and the exploded view show orange crack faces") {
  for (const char* name : {"after_050.png", "after_200.png", "exploded.png"}) {
    INFO(name);
    const Stats s = stats_of(file(name));
    CHECK(s.width == 640);
    CHECK(s.luminance_sd > 8);
    CHECK(s.object_fraction > 0.03);
    CHECK(s.crack_fraction > 0.01);
  }
}

#ifdef DROP_RENDER_GLTF
TEST_CASE("drop_benchmark --render: each picture's scene as binary glTF") {
  for (const char* name : {"before.glb", "after_050.glb", "after_200.glb", "exploded.glb"}) {
    INFO(name);
    CHECK(is_glb(file(name)));
  }
}
#endif
