#pragma once
// read_tet_mesh: reads a supplied tet mesh in whichever format its extension names.

#include <filesystem>
#include <string>

#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/io_gmsh.hpp"
#include "fracture/mesh/io_tetgen.hpp"
#include "fracture/mesh/io_vtk.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Reads a tet mesh, choosing the reader by extension (case-insensitive): .node or .ele ->
/// read_tetgen, .msh -> read_gmsh, .vtk -> read_vtk. Every reader validates through
/// make_tet_mesh. UnsupportedFormat for any other extension.
///
/// @param report  optional; what make_tet_mesh repaired
/// @return #N by 3 nodes (m), #T by 4 tets
inline Result<TetMesh<double>> read_tet_mesh(const std::string& path, TetMeshReport* report = nullptr) {
  std::string ext;
  try {
    ext = detail::to_lower(std::filesystem::path(path).extension().string());
  } catch (...) {
    return detail::error_from_exception("reading '" + path + "'");
  }
  if (ext == ".node" || ext == ".ele") return read_tetgen(path, report);
  if (ext == ".msh") return read_gmsh(path, report);
  if (ext == ".vtk") return read_vtk(path, nullptr, report);
  return Error{ErrorCode::UnsupportedFormat,
               "'" + path + "': unknown tet mesh extension '" + ext + "' (supported: .node/.ele (TetGen), .msh (Gmsh), .vtk (legacy VTK))"};
}

}  // namespace fracture
