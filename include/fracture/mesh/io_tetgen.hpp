#pragma once
// TetGen meshes: a .node file (points) and a .ele file (tetrahedra) sharing a base name.
// Format: https://wias-berlin.de/software/tetgen/fformats.html

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

namespace detail {

/// "X" from "X.node", "X.ele" or "X".
inline std::string tetgen_base(const std::string& path) {
  for (const char* ext : {".node", ".ele"}) {
    const std::string e(ext);
    if (path.size() > e.size() && to_lower(path.substr(path.size() - e.size())) == e) return path.substr(0, path.size() - e.size());
  }
  return path;
}

// Parses the texts of X.node and X.ele (`base` = X names them in messages). The .ele text is
// asked for only once the .node text has parsed (`ele_text()` returns it, or the error reading it).
template <class EleText>
Result<TetMesh<double>> parse_tetgen_impl(const std::string& base, const std::string& node_text, EleText&& ele_text, TetMeshReport* report) {
  const std::string node_path = base + ".node", ele_path = base + ".ele";
  std::vector<std::string_view> tok;

  // .node: "<#points> <dim = 3> <#attributes> <#boundary markers (0 or 1)>", then
  // "<point #> <x> <y> <z> [attributes] [marker]". The first point number (0 or 1) sets the base.
  TextCursor nodes_in(node_text, '#');
  if (!nodes_in.next_line(tok)) return Error{ErrorCode::EmptyFile, "'" + node_path + "' holds no data"};
  long long count = 0, dim = 3, attributes = 0, markers = 0;
  if (!parse_int(tok[0], count)) return parse_error(node_path, nodes_in.line(), "expected the number of points");
  if ((tok.size() > 1 && !parse_int(tok[1], dim)) || (tok.size() > 2 && !parse_int(tok[2], attributes)) ||
      (tok.size() > 3 && !parse_int(tok[3], markers)) || attributes < 0 || attributes > 1000000 || markers < 0 || markers > 1)
    return parse_error(node_path, nodes_in.line(), "malformed header (expected <#points> <dimension> <#attributes> <#boundary markers>)");
  if (dim != 3)
    return Error{ErrorCode::UnsupportedFormat, "'" + node_path + "': dimension " + std::to_string(dim) + " (only 3D meshes are supported)"};
  if (count == 0) return Error{ErrorCode::EmptyFile, "'" + node_path + "' announces 0 points"};
  if (Status s = check_count(node_path, nodes_in.line(), count, "points", nodes_in.remaining(), 8); !s) return s.error();
  const size_t fields = static_cast<size_t>(4 + attributes + markers);
  TetMesh<double>::Nodes nodes(count, 3);
  long long first_number = 0;
  for (long long i = 0; i < count; ++i) {
    if (!nodes_in.next_line(tok)) return truncated_error(node_path, count, "points", i);
    if (tok.size() < fields)
      return parse_error(node_path, nodes_in.line(), "expected " + std::to_string(fields) + " values, found " + std::to_string(tok.size()));
    long long number = 0;
    if (!parse_int(tok[0], number)) return parse_error(node_path, nodes_in.line(), "expected a point number");
    if (i == 0) {
      if (number != 0 && number != 1)
        return parse_error(node_path, nodes_in.line(), "points must be numbered from 0 or 1, not " + std::to_string(number));
      first_number = number;
    } else if (number != first_number + i) {
      return parse_error(node_path, nodes_in.line(),
                         "point number " + std::to_string(number) + " where " + std::to_string(first_number + i) +
                             " was expected (points must be numbered consecutively)");
    }
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[static_cast<size_t>(k + 1)], nodes(i, k)))
        return parse_error(node_path, nodes_in.line(), "cannot parse coordinate '" + std::string(tok[static_cast<size_t>(k + 1)]) + "'");
  }

  // .ele: "<#tets> <nodes per tet (4)> <#region attributes (0 or 1)>", then
  // "<tet #> <n1> <n2> <n3> <n4> [attribute]".
  Result<std::string> ele = ele_text();
  if (!ele) return ele.error();
  TextCursor tets_in(ele.value(), '#');
  if (!tets_in.next_line(tok)) return Error{ErrorCode::EmptyFile, "'" + ele_path + "' holds no data"};
  long long tet_count = 0, per_tet = 4, regions = 0;
  if (!parse_int(tok[0], tet_count) || (tok.size() > 1 && !parse_int(tok[1], per_tet)) || (tok.size() > 2 && !parse_int(tok[2], regions)) ||
      regions < 0 || regions > 1000000)
    return parse_error(ele_path, tets_in.line(), "malformed header (expected <#tets> <nodes per tet> <#attributes>)");
  if (per_tet != 4)
    return Error{ErrorCode::UnsupportedFormat, "'" + ele_path + "': " + std::to_string(per_tet) + "-node tetrahedra" +
                                                   (per_tet == 10 ? std::string(" (second order)") : std::string()) +
                                                   "; only linear 4-node tetrahedra are supported"};
  if (tet_count == 0) return Error{ErrorCode::EmptyFile, "'" + ele_path + "' announces 0 tetrahedra"};
  if (Status s = check_count(ele_path, tets_in.line(), tet_count, "tetrahedra", tets_in.remaining(), 10); !s) return s.error();
  TetMesh<double>::Tets tets(tet_count, 4);
  for (long long t = 0; t < tet_count; ++t) {
    if (!tets_in.next_line(tok)) return truncated_error(ele_path, tet_count, "tetrahedra", t);
    if (tok.size() < static_cast<size_t>(5 + regions))
      return parse_error(ele_path, tets_in.line(), "expected " + std::to_string(5 + regions) + " values, found " + std::to_string(tok.size()));
    long long number = 0;
    if (!parse_int(tok[0], number)) return parse_error(ele_path, tets_in.line(), "expected a tetrahedron number");
    for (int k = 0; k < 4; ++k) {
      long long n = 0;
      if (!parse_int(tok[static_cast<size_t>(k + 1)], n))
        return parse_error(ele_path, tets_in.line(), "cannot parse node index '" + std::string(tok[static_cast<size_t>(k + 1)]) + "'");
      n -= first_number;
      // Out of int range becomes -1, which make_tet_mesh reports as out of range.
      tets(t, k) = n >= 0 && n <= std::numeric_limits<int>::max() ? static_cast<int>(n) : -1;
    }
  }
  return make_tet_mesh<double>(std::move(nodes), std::move(tets), report, base + ".node/.ele");
}

inline Result<TetMesh<double>> read_tetgen_impl(const std::string& path, TetMeshReport* report) {
  const std::string base = tetgen_base(path);
  std::string node_text;
  if (Status s = read_text_file(base + ".node", node_text); !s) return s.error();
  return parse_tetgen_impl(
      base, node_text,
      [&]() -> Result<std::string> {
        std::string text;
        if (Status s = read_text_file(base + ".ele", text); !s) return s.error();
        return text;
      },
      report);
}

}  // namespace detail

/// Reads a TetGen mesh: `path` is X.node, X.ele or the base name X; both X.node and X.ele are
/// read. Comments (#), point attributes, boundary markers and region attributes are accepted
/// and ignored; indices are 0- or 1-based as the first point number says. Only 4-node tets.
/// The mesh goes through make_tet_mesh (validation, re-orientation, unreferenced nodes removed).
///
/// Errors (naming the file): FileNotFound, EmptyFile, TruncatedFile (fewer points or tets than
/// announced), ParseError (with the line), UnsupportedFormat (not 3D, 10-node tets), and those
/// of make_tet_mesh.
///
/// @param report  optional; what make_tet_mesh repaired
/// @return #N by 3 nodes (m), #T by 4 tets
inline Result<TetMesh<double>> read_tetgen(const std::string& path, TetMeshReport* report = nullptr) {
  try {
    return detail::read_tetgen_impl(path, report);
  } catch (...) {
    return detail::error_from_exception("reading '" + path + "'");
  }
}

/// Parses a TetGen mesh held in memory (the texts of X.node and X.ele); `base` names it in
/// messages. Same format, checks and errors as read_tetgen (for fuzzing and embedded meshes).
inline Result<TetMesh<double>> parse_tetgen(const std::string& node_text, const std::string& ele_text, TetMeshReport* report = nullptr,
                                            const std::string& base = "TetGen text") {
  try {
    return detail::parse_tetgen_impl(
        base, node_text, [&]() -> Result<std::string> { return ele_text; }, report);
  } catch (...) {
    return detail::error_from_exception("parsing '" + base + "'");
  }
}

/// Writes `mesh` as `base`.node and `base`.ele (a trailing .node or .ele on `base` is dropped),
/// numbered from 1 as TetGen does by default, coordinates in the shortest exact form.
///
/// Errors: InvalidArgument (a tet index outside the nodes), FileNotFound, TruncatedFile.
template <class Scalar>
Status write_tetgen(const std::string& base, const TetMesh<Scalar>& mesh) {
  try {
    const std::string b = detail::tetgen_base(base);
    const int n = mesh.num_nodes(), t = mesh.num_tets();
    for (int e = 0; e < t; ++e)
      for (int k = 0; k < 4; ++k)
        if (mesh.tets(e, k) < 0 || mesh.tets(e, k) >= n)
          return Status(ErrorCode::InvalidArgument, "write_tetgen '" + b + "': tet " + std::to_string(e) + " references node " +
                                                        std::to_string(mesh.tets(e, k)) + " of " + std::to_string(n));
    std::string out;
    out.reserve(static_cast<size_t>(n) * 64 + 64);
    out += "# fracture tet mesh: <#points> <dimension> <#attributes> <#boundary markers>\n";
    out += std::to_string(n) + " 3 0 0\n";
    for (int i = 0; i < n; ++i) {
      detail::append_number(out, i + 1);
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        detail::append_number(out, static_cast<double>(mesh.nodes(i, k)));
      }
      out += '\n';
    }
    if (Status s = detail::write_text_file(b + ".node", out); !s) return s;
    out.clear();
    out += "# fracture tet mesh: <#tets> <nodes per tet> <#attributes>\n";
    out += std::to_string(t) + " 4 0\n";
    for (int e = 0; e < t; ++e) {
      detail::append_number(out, e + 1);
      for (int k = 0; k < 4; ++k) {
        out += ' ';
        detail::append_number(out, mesh.tets(e, k) + 1);
      }
      out += '\n';
    }
    return detail::write_text_file(b + ".ele", out);
  } catch (...) {
    return detail::error_from_exception("writing '" + base + "'");
  }
}

}  // namespace fracture
