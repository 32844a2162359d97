// libFuzzer target: the TetGen .node/.ele reader (parse_tetgen). The input is the .node text,
// a NUL byte, then the .ele text (no NUL: the .ele text is empty).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fracture/mesh/io_tetgen.hpp"
#include "fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const size_t split = all.find('\0');
  const std::string node = all.substr(0, split), ele = split == std::string::npos ? std::string() : all.substr(split + 1);
  fracture::TetMeshReport report;
  auto mesh = fracture::parse_tetgen(node, ele, &report, "fuzz");
  if (!mesh) {
    fracture_fuzz::check_error(mesh.error());
    return 0;
  }
  fracture_fuzz::check_tet_mesh(mesh.value());
  return 0;
}
