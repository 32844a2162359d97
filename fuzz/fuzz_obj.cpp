// libFuzzer target: the OBJ reader (parse_obj, tinyobjloader underneath) and, on what it accepts,
// the surface checks the mesher runs first (check_surface, prepare_closed_surface).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto mesh = fracture::parse_obj(text, "fuzz.obj");
  if (!mesh) {
    fracture_fuzz::check_error(mesh.error());
    return 0;
  }
  fracture_fuzz::check_tri_mesh(mesh.value());
  const fracture::SurfaceReport report = fracture::check_surface(mesh.value());
  FRACTURE_FUZZ_CHECK(report.faces == mesh->num_faces());
  FRACTURE_FUZZ_CHECK(report.boundary_edges >= 0 && report.non_manifold_edges >= 0 && report.components >= 0);
  auto closed = fracture::prepare_closed_surface(mesh.value(), "fuzz.obj");
  if (!closed) {
    fracture_fuzz::check_error(closed.error());
    return 0;
  }
  // Accepted: closed, manifold, consistently oriented, outward, finite.
  fracture_fuzz::check_tri_mesh(closed.value());
  const fracture::SurfaceReport after = fracture::check_surface(closed.value());
  FRACTURE_FUZZ_CHECK(after.closed() && after.manifold() && after.consistently_oriented());
  FRACTURE_FUZZ_CHECK(after.volume > 0 && std::isfinite(after.volume), std::to_string(after.volume));
  FRACTURE_FUZZ_CHECK(after.unreferenced_vertices == 0 && after.duplicate_vertices == 0);
  return 0;
}
