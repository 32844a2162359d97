// libFuzzer target: the Gmsh MSH 2.2 / 4.1 ASCII reader.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fracture/mesh/io_gmsh.hpp"
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fracture::TetMeshReport report;
  auto mesh = fracture::detail::GmshReader("fuzz.msh", text).read(&report);
  if (!mesh) {
    fracture_fuzz::check_error(mesh.error());
    return 0;
  }
  fracture_fuzz::check_tet_mesh(mesh.value());
  return 0;
}
