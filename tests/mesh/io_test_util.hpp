#pragma once
// Helpers for the reader/writer and validation tests: a scratch directory, and small meshes
// with coordinates that need all 17 digits (so round trips test exactness).

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"

namespace fracture_test {

/// Same shape and same coefficients. (Eigen's == on matrices of different sizes is only an
/// assertion, compiled out in Release builds, so the shape must be compared first.)
template <class A, class B>
bool same(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

/// A fresh directory under the system temp directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() / ("fracture_test_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }

  /// Writes `text` to `name` in the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary);
    out << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// The text of a file, for cutting it short.
inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// n^3 unit cubes, each cut into 6 positive Kuhn tets around its (0,0,0)-(1,1,1) diagonal (a
/// conforming mesh), nodes moved by a deterministic jitter of at most `jitter` per axis.
inline fracture::TetMesh<double> kuhn_grid(int n, double jitter = 0.03) {
  fracture::TetMesh<double> m;
  const int s = n + 1;
  auto id = [s](int i, int j, int k) { return i + s * (j + s * k); };
  m.nodes.resize(s * s * s, 3);
  for (int k = 0; k < s; ++k)
    for (int j = 0; j < s; ++j)
      for (int i = 0; i < s; ++i) {
        const int v = id(i, j, k);
        m.nodes.row(v) << i + jitter * std::sin(1.7 * v + 0.3), j + jitter * std::sin(2.3 * v + 1.1), k + jitter * std::sin(3.1 * v + 2.9);
      }
  const int paths[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  m.tets.resize(6 * n * n * n, 4);
  int t = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : paths) {
          auto corner = [&](int bits) { return id(i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1)); };
          const int a = p[0], b = a | p[1];
          m.tets.row(t) << corner(0), corner(a), corner(b), corner(7);
          const Eigen::Vector3d p0 = m.nodes.row(m.tets(t, 0)), p1 = m.nodes.row(m.tets(t, 1)), p2 = m.nodes.row(m.tets(t, 2)),
                                p3 = m.nodes.row(m.tets(t, 3));
          if (fracture::tet_signed_volume(p0, p1, p2, p3) < 0) std::swap(m.tets(t, 1), m.tets(t, 2));
          ++t;
        }
  return m;
}

/// An axis-aligned box [0,sx] x [0,sy] x [0,sz] as 8 vertices and 12 outward triangles.
inline fracture::TriMesh<double> box_surface(double sx = 2, double sy = 3, double sz = 4) {
  fracture::TriMesh<double> m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.vertices.row(i) << sx * (i & 1), sy * ((i >> 1) & 1), sz * ((i >> 2) & 1);
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 1, 2, 3,  // z = 0, normal -z
      4, 5, 6, 5, 7, 6,         // z = sz, +z
      0, 1, 4, 1, 5, 4,         // y = 0, -y
      2, 6, 3, 3, 6, 7,         // y = sy, +y
      0, 4, 2, 2, 4, 6,         // x = 0, -x
      1, 3, 5, 3, 7, 5;         // x = sx, +x
  return m;
}

}  // namespace fracture_test
