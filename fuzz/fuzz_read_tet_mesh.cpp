// libFuzzer target: read_tet_mesh, through real files (the extension dispatch, whole-file reading,
// byte order marks, empty files) in a private temporary directory. The first byte picks the
// format: 0 TetGen (the rest is .node text, a NUL, .ele text, as in fuzz_tetgen), 1 Gmsh, 2 VTK,
// 3 an unknown extension.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fracture/mesh/read_tet_mesh.hpp"
#include "fuzz_checks.hpp"

namespace {

const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string d = std::string(tmp && *tmp ? tmp : "/tmp") + "/fracture_fuzz_" + std::to_string(getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int format = data[0] % 4;
  const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string base = scratch_dir() + "/mesh";
  std::string path;
  switch (format) {
    case 0: {
      const size_t split = body.find('\0');
      write(base + ".node", body.substr(0, split));
      std::filesystem::remove(base + ".ele");
      if (split != std::string::npos) write(base + ".ele", body.substr(split + 1));
      path = base + ".node";
      break;
    }
    case 1: path = base + ".msh"; break;
    case 2: path = base + ".vtk"; break;
    default: path = base + ".Dat"; break;
  }
  if (format != 0) write(path, body);
  fracture::TetMeshReport report;
  auto mesh = fracture::read_tet_mesh(path, &report);
  if (format == 3) FRACTURE_FUZZ_CHECK(!mesh && mesh.error().code == fracture::ErrorCode::UnsupportedFormat);
  if (!mesh) {
    fracture_fuzz::check_error(mesh.error());
    FRACTURE_FUZZ_CHECK(mesh.error().message.find(base) != std::string::npos, mesh.error().message);  // names the file
    return 0;
  }
  fracture_fuzz::check_tet_mesh(mesh.value());
  return 0;
}
