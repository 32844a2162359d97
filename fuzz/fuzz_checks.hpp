#pragma once
// Invariants the fuzz targets check on whatever a reader accepts: a reader may refuse any input
// (with a message), but what it returns must be a valid mesh, never silent garbage. A violated
// invariant aborts (libFuzzer records the input as a crash).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fracture/mesh/tet_geometry.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture_fuzz {

[[noreturn]] inline void fail(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz invariant violated: %s %s\n", what, detail.c_str());
  std::abort();
}

#define FRACTURE_FUZZ_CHECK(cond, ...)                        \
  do {                                                        \
    if (!(cond)) ::fracture_fuzz::fail(#cond, ##__VA_ARGS__); \
  } while (0)

/// A refusal must say what is wrong.
inline void check_error(const fracture::Error& e) {
  FRACTURE_FUZZ_CHECK(!e.message.empty());
  FRACTURE_FUZZ_CHECK(e.code != fracture::ErrorCode::InternalError, e.message);
}

/// What make_tet_mesh promises: finite nodes, every node used, tets in range and positively
/// oriented with nonzero volume, neighbours symmetric, at least one tet.
inline void check_tet_mesh(const fracture::TetMesh<double>& m) {
  const int N = m.num_nodes(), T = m.num_tets();
  FRACTURE_FUZZ_CHECK(T > 0 && N >= 4);
  FRACTURE_FUZZ_CHECK(m.nodes.allFinite());
  std::vector<char> used(static_cast<size_t>(N), 0);
  for (int t = 0; t < T; ++t) {
    for (int k = 0; k < 4; ++k) {
      const int n = m.tets(t, k);
      FRACTURE_FUZZ_CHECK(n >= 0 && n < N);
      used[static_cast<size_t>(n)] = 1;
    }
    const double v = fracture::tet_signed_volume<double>(m.nodes.row(m.tets(t, 0)), m.nodes.row(m.tets(t, 1)), m.nodes.row(m.tets(t, 2)),
                                                         m.nodes.row(m.tets(t, 3)));
    FRACTURE_FUZZ_CHECK(v > 0 && std::isfinite(v), "tet " + std::to_string(t));
  }
  for (int n = 0; n < N; ++n) FRACTURE_FUZZ_CHECK(used[static_cast<size_t>(n)], "node " + std::to_string(n));
  FRACTURE_FUZZ_CHECK(m.neighbors.rows() == T);
  for (int t = 0; t < T; ++t)
    for (int f = 0; f < 4; ++f) {
      const int o = m.neighbors(t, f);
      if (o < 0) continue;
      FRACTURE_FUZZ_CHECK(o < T && o != t);
      bool back = false;
      for (int g = 0; g < 4; ++g) back |= m.neighbors(o, g) == t;
      FRACTURE_FUZZ_CHECK(back);
    }
  for (int b = 0; b < m.boundary_faces.rows(); ++b)
    for (int k = 0; k < 3; ++k) FRACTURE_FUZZ_CHECK(m.boundary_faces(b, k) >= 0 && m.boundary_faces(b, k) < N);
}

/// What the OBJ reader promises: finite vertices, faces in range, at least one face.
inline void check_tri_mesh(const fracture::TriMesh<double>& m) {
  FRACTURE_FUZZ_CHECK(m.num_faces() > 0);
  FRACTURE_FUZZ_CHECK(m.vertices.allFinite());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) FRACTURE_FUZZ_CHECK(m.faces(f, k) >= 0 && m.faces(f, k) < m.num_vertices());
  FRACTURE_FUZZ_CHECK(m.tags.size() == 0 || m.tags.size() == m.num_faces());
}

}  // namespace fracture_fuzz
