// libFuzzer target: the legacy VTK reader, with its CELL_DATA / POINT_DATA arrays.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fracture/mesh/io_vtk.hpp"
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fracture::VtkData fields;
  fracture::TetMeshReport report;
  auto mesh = fracture::detail::VtkReader("fuzz.vtk", text).read(&fields, &report);
  if (!mesh) {
    fracture_fuzz::check_error(mesh.error());
    return 0;
  }
  fracture_fuzz::check_tet_mesh(mesh.value());
  // One item per tet / per node of the result, as the reader documents.
  for (const auto& f : fields.cell_data) FRACTURE_FUZZ_CHECK(f.num_items() == mesh->num_tets(), f.name);
  for (const auto& f : fields.point_data) FRACTURE_FUZZ_CHECK(f.num_items() == mesh->num_nodes(), f.name);
  return 0;
}
