#pragma once
// Wavefront OBJ surfaces: read_obj (through tinyobjloader) and write_obj. Face tags travel as
// the groups `g surface` and `g crack`.

#include <tiny_obj_loader.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/tri_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

namespace detail {

inline constexpr const char* kObjSurfaceGroup = "surface";
inline constexpr const char* kObjCrackGroup = "crack";

/// Checks what tinyobjloader would hide or act on unchecked: coordinates it cannot parse (it
/// reads "nan" as 0), NaN/Inf values, and face indices outside the vertex list (it skips such
/// polygons silently or keeps out-of-range triangles). Gives line numbers.
///
/// `used` receives the only part tinyobjloader is given: the v (x y z), f (vertex indices) and
/// g/o lines, every other line blank so line numbers are kept. The rest (vt, vn, vw, l, p,
/// materials, ...) is ignored anyway, and tinyobjloader's parsers of those lines have undefined
/// behaviour on hostile input (fuzz_obj: `vw 0 1e40` converts an out-of-range double to int).
inline Status scan_obj(const std::string& path, const std::string& text, std::string* used = nullptr) {
  TextCursor cursor(text, '#');
  std::vector<std::string_view> tok;
  long long vertices = 0;
  int non_finite = 0, first_non_finite_line = 0;
  struct Reference {
    int line;
    long long index;
  };
  std::vector<Reference> forward;  // positive indices past the vertices seen so far (legal if defined later)
  int bad = 0;
  Reference first_bad{0, 0};
  auto note_bad = [&](const Reference& ref) {
    if (bad++ == 0 || ref.line < first_bad.line) first_bad = ref;
  };
  int lines_out = 0;
  auto keep = [&](std::string_view keyword, const std::vector<std::string_view>& parts) {
    if (!used) return;
    while (lines_out < cursor.line() - 1) used->push_back('\n'), ++lines_out;  // blank lines up to this one
    used->append(keyword);
    for (std::string_view p : parts) used->append(" ").append(p);
    used->push_back('\n');
    ++lines_out;
  };
  std::vector<std::string_view> parts;
  while (cursor.next_line(tok)) {
    if (tok[0] == "g" || tok[0] == "o") {
      keep(tok[0], std::vector<std::string_view>(tok.begin() + 1, tok.end()));
    } else if (tok[0] == "v") {
      if (tok.size() < 4) return parse_error(path, cursor.line(), "vertex with fewer than 3 coordinates");
      for (size_t k = 1; k < 4; ++k) {
        double x = 0;
        if (!parse_double(tok[k], x)) return parse_error(path, cursor.line(), "cannot parse vertex coordinate '" + std::string(tok[k]) + "'");
        if (!std::isfinite(x)) {
          if (non_finite == 0) first_non_finite_line = cursor.line();
          ++non_finite;
          break;
        }
      }
      keep("v", {tok[1], tok[2], tok[3]});
      ++vertices;
    } else if (tok[0] == "f") {
      if (tok.size() < 4) return parse_error(path, cursor.line(), "face with fewer than 3 vertices");
      parts.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        long long index = 0;
        const std::string_view v = tok[k].substr(0, tok[k].find('/'));
        parts.push_back(v);
        if (!parse_int(v, index)) return parse_error(path, cursor.line(), "cannot parse face vertex '" + std::string(tok[k]) + "'");
        if (index == 0) return parse_error(path, cursor.line(), "face vertex index 0 (OBJ indices start at 1)");
        if (index < 0 && vertices + index < 0) note_bad({cursor.line(), index});
        if (index > vertices) forward.push_back({cursor.line(), index});
      }
      keep("f", parts);
    }
  }
  for (const Reference& ref : forward)
    if (ref.index > vertices) note_bad(ref);
  if (non_finite > 0)
    return Error{ErrorCode::NonFiniteValue, "'" + path + "': " + std::to_string(non_finite) +
                                                " vertex(es) with NaN or Inf coordinates; first on line " + std::to_string(first_non_finite_line)};
  if (bad > 0)
    return Error{ErrorCode::IndexOutOfRange, "'" + path + "': " + std::to_string(bad) + " face vertex reference(s) outside the " +
                                                 std::to_string(vertices) + " vertices; first on line " + std::to_string(first_bad.line) +
                                                 " (index " + std::to_string(first_bad.index) + ")"};
  return {};
}

inline Result<TriMesh<double>> parse_obj_impl(const std::string& path, const std::string& text) {
  std::string used;
  if (Status s = scan_obj(path, text, &used); !s) return s.error();

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream in(used);
  // No material reader: mtllib lines are ignored. Polygons are triangulated.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, true, false)) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
    return Error{ErrorCode::ParseError, "'" + path + "': " + (err.empty() ? std::string("cannot parse") : err)};
  }

  const size_t nv = attrib.vertices.size() / 3;
  size_t nf = 0;
  bool tagged = false;
  for (const auto& shape : shapes) {
    nf += shape.mesh.indices.size() / 3;
    tagged = tagged || shape.name == kObjSurfaceGroup || shape.name == kObjCrackGroup;
  }
  if (nf == 0) return Error{ErrorCode::EmptyFile, "'" + path + "' contains no faces"};

  TriMesh<double> mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(nv), 3);
  int non_finite = 0, first = -1;
  for (size_t i = 0; i < nv; ++i) {
    for (size_t k = 0; k < 3; ++k) mesh.vertices(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = attrib.vertices[3 * i + k];
    if (!mesh.vertices.row(static_cast<Eigen::Index>(i)).allFinite() && non_finite++ == 0) first = static_cast<int>(i);
  }
  if (non_finite > 0)  // finite in the text but beyond float range
    return Error{ErrorCode::NonFiniteValue,
                 "'" + path + "': " + std::to_string(non_finite) + " vertex(es) overflow float precision; first: vertex " + std::to_string(first)};
  mesh.faces.resize(static_cast<Eigen::Index>(nf), 3);
  if (tagged) mesh.tags.resize(static_cast<Eigen::Index>(nf));
  Eigen::Index f = 0;
  for (const auto& shape : shapes) {
    const int tag = shape.name == kObjCrackGroup ? TriMesh<double>::kCrackTag : TriMesh<double>::kSurfaceTag;
    for (size_t t = 0; t + 2 < shape.mesh.indices.size(); t += 3, ++f) {
      for (size_t k = 0; k < 3; ++k) {
        const int v = shape.mesh.indices[t + k].vertex_index;
        if (v < 0 || static_cast<size_t>(v) >= nv)  // scan_obj makes this unreachable; never trust it blindly
          return Error{ErrorCode::IndexOutOfRange,
                       "'" + path + "': face " + std::to_string(f) + " references vertex " + std::to_string(v + 1) + " of " + std::to_string(nv)};
        mesh.faces(f, static_cast<Eigen::Index>(k)) = v;
      }
      if (tagged) mesh.tags(f) = tag;
    }
  }
  return mesh;
}

inline Result<TriMesh<double>> read_obj_impl(const std::string& path) {
  std::string text;
  if (Status s = read_text_file(path, text); !s) return s.error();
  return parse_obj_impl(path, text);
}

}  // namespace detail

/// Reads a triangle surface from a Wavefront OBJ file with tinyobjloader (float build:
/// coordinates have float precision). Polygons are triangulated; texture coordinates, normals,
/// materials, lines and points are ignored. When faces are grouped as `g surface` / `g crack`
/// (as write_obj writes them), `tags` is restored from the group names (other groups count as
/// surface); otherwise `tags` is empty.
///
/// Errors (the message names the file): FileNotFound, EmptyFile (no data or no faces),
/// ParseError (with the line), NonFiniteValue (NaN/Inf coordinates), IndexOutOfRange.
///
/// @return #V by 3 vertices (m), #F by 3 faces (0-based), #F tags or empty
inline Result<TriMesh<double>> read_obj(const std::string& path) {
  try {
    return detail::read_obj_impl(path);
  } catch (...) {
    return detail::error_from_exception("reading '" + path + "'");
  }
}

/// As read_obj, from OBJ text held in memory (e.g. a mesh embedded in a program); `name` stands
/// for the file name in error messages.
inline Result<TriMesh<double>> parse_obj(const std::string& text, const std::string& name = "OBJ text") {
  try {
    return detail::parse_obj_impl(name, text);
  } catch (...) {
    return detail::error_from_exception("parsing " + name);
  }
}

/// Writes a triangle surface as Wavefront OBJ, coordinates in the shortest form that reads back
/// to the same double (17 significant digits at most). When `mesh.tags` is non-empty, faces
/// are written in groups `g surface` and `g crack` (a new group line wherever the tag changes,
/// so the face order is kept).
///
/// Errors: InvalidArgument (an index outside the vertices, tags not one per face or not
/// kSurfaceTag/kCrackTag), FileNotFound (cannot create the file), TruncatedFile (write failed).
///
/// @param mesh  #V by 3 vertices (m), #F by 3 faces, #F tags or empty
template <class Scalar>
Status write_obj(const std::string& path, const TriMesh<Scalar>& mesh) {
  try {
    const int nv = mesh.num_vertices(), nf = mesh.num_faces();
    const bool tagged = mesh.tags.size() != 0;
    if (tagged && mesh.tags.size() != nf)
      return Status(ErrorCode::InvalidArgument,
                    "write_obj '" + path + "': " + std::to_string(mesh.tags.size()) + " tags for " + std::to_string(nf) + " faces");
    for (int f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k)
        if (mesh.faces(f, k) < 0 || mesh.faces(f, k) >= nv)
          return Status(ErrorCode::InvalidArgument, "write_obj '" + path + "': face " + std::to_string(f) + " references vertex " +
                                                        std::to_string(mesh.faces(f, k)) + " of " + std::to_string(nv));
      if (tagged && mesh.tags(f) != TriMesh<Scalar>::kSurfaceTag && mesh.tags(f) != TriMesh<Scalar>::kCrackTag)
        return Status(ErrorCode::InvalidArgument, "write_obj '" + path + "': face " + std::to_string(f) + " has tag " + std::to_string(mesh.tags(f)) +
                                                      ", neither kSurfaceTag nor kCrackTag");
    }
    std::string out;
    out.reserve(static_cast<size_t>(nv) * 60 + static_cast<size_t>(nf) * 24 + 64);
    out += "# fracture: " + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces\n";
    for (int i = 0; i < nv; ++i) {
      out += 'v';
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        detail::append_number(out, static_cast<double>(mesh.vertices(i, k)));
      }
      out += '\n';
    }
    int group = -1;
    for (int f = 0; f < nf; ++f) {
      if (tagged && mesh.tags(f) != group) {
        group = mesh.tags(f);
        out += "g ";
        out += group == TriMesh<Scalar>::kCrackTag ? detail::kObjCrackGroup : detail::kObjSurfaceGroup;
        out += '\n';
      }
      out += 'f';
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        detail::append_number(out, mesh.faces(f, k) + 1);
      }
      out += '\n';
    }
    return detail::write_text_file(path, out);
  } catch (...) {
    return detail::error_from_exception("writing '" + path + "'");
  }
}

}  // namespace fracture
