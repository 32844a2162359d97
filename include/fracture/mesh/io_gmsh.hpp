#pragma once
// Gmsh meshes, ASCII MSH 2.2 and 4.1: the 4-node tetrahedra of $Nodes/$Elements.
// Format: https://gmsh.info/doc/texinfo/gmsh.html#MSH-file-format

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// Version of the MSH format write_gmsh writes.
enum class GmshVersion {
  V22,  ///< MSH 2.2: one node/element list, elements with tags
  V41,  ///< MSH 4.1: node and element blocks per geometric entity
};

namespace detail {

inline constexpr int kGmshTet = 4;  // 4-node tetrahedron

/// Gmsh volume element types other than the linear tet (which a tet mesh cannot hold), by name.
inline const char* gmsh_volume_type_name(long long type) {
  switch (type) {
    case 5: return "8-node hexahedron";
    case 6: return "6-node prism";
    case 7: return "5-node pyramid";
    case 11: return "10-node second-order tetrahedron";
    case 12: return "27-node second-order hexahedron";
    case 13: return "18-node second-order prism";
    case 14: return "14-node second-order pyramid";
    case 17: return "20-node second-order hexahedron";
    case 18: return "15-node second-order prism";
    case 19: return "13-node second-order pyramid";
    case 29: return "20-node third-order tetrahedron";
    case 30: return "35-node fourth-order tetrahedron";
    case 31: return "56-node fifth-order tetrahedron";
    case 92: return "64-node third-order hexahedron";
    case 93: return "125-node fourth-order hexahedron";
    default: return nullptr;
  }
}

class GmshReader {
 public:
  GmshReader(const std::string& path, const std::string& text) : path_(path), in_(text) {}

  Result<TetMesh<double>> read(TetMeshReport* report) {
    if (!in_.next_line(tok_)) return Error{ErrorCode::EmptyFile, "'" + path_ + "' is empty"};
    if (tok_[0] == "$NOD" || tok_[0] == "$NOE")
      return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "' is MSH 1.0; only ASCII MSH 2.2 and 4.1 are supported"};
    if (tok_[0] != "$MeshFormat") return parse_error(path_, in_.line(), "not a Gmsh file (expected $MeshFormat)");
    if (!in_.next_line(tok_)) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' ends inside $MeshFormat"};
    if (tok_.size() < 3) return parse_error(path_, in_.line(), "expected <version> <file-type> <data-size>");
    const std::string version(tok_[0]);
    if (tok_[1] != "0") return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "' is a binary MSH file; only ASCII MSH 2.2 and 4.1 are supported"};
    if (version == "2" || version == "2.0" || version == "2.1" || version == "2.2") {
      v4_ = false;
    } else if (version == "4.1") {
      v4_ = true;
    } else {
      return Error{ErrorCode::UnsupportedFormat,
                   "'" + path_ + "': MSH version " + version + " is not supported (ASCII MSH 2.2 and 4.1 are; re-save from Gmsh)"};
    }
    if (Status s = expect_end("$EndMeshFormat"); !s) return s.error();

    bool have_nodes = false, have_elements = false;
    while (in_.next_line(tok_)) {
      const std::string_view name = tok_[0];
      if (name == "$Nodes") {
        if (Status s = v4_ ? read_nodes_41() : read_nodes_22(); !s) return s.error();
        have_nodes = true;
      } else if (name == "$Elements") {
        if (Status s = v4_ ? read_elements_41() : read_elements_22(); !s) return s.error();
        have_elements = true;
      } else if (name.size() > 1 && name[0] == '$') {
        // Any other section ($Entities, $PhysicalNames, $NodeData, ...): skipped whole.
        const std::string end = "$End" + std::string(name.substr(1));
        const int start = in_.line();
        bool closed = false;
        while (!closed && in_.next_line(tok_)) closed = tok_[0] == end;
        if (!closed)
          return Error{ErrorCode::TruncatedFile,
                       "'" + path_ + "' is truncated: section " + std::string(name) + " opened on line " + std::to_string(start) + " is not closed"};
      } else {
        return parse_error(path_, in_.line(), "unexpected '" + std::string(name) + "' outside any section");
      }
    }
    if (!have_nodes) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' has no $Nodes section"};
    if (!have_elements) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' has no $Elements section"};

    TetMesh<double>::Nodes nodes(static_cast<Eigen::Index>(coords_.size() / 3), 3);
    for (size_t i = 0; i < coords_.size(); ++i) nodes(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = coords_[i];
    TetMesh<double>::Tets tets(static_cast<Eigen::Index>(tet_nodes_.size() / 4), 4);
    int missing = 0;
    size_t first_missing = 0;
    for (size_t i = 0; i < tet_nodes_.size(); ++i) {
      const auto it = index_of_.find(tet_nodes_[i]);
      if (it == index_of_.end()) {
        if (missing++ == 0) first_missing = i;
        continue;
      }
      tets(static_cast<Eigen::Index>(i / 4), static_cast<Eigen::Index>(i % 4)) = it->second;
    }
    if (missing > 0)
      return Error{ErrorCode::IndexOutOfRange, "'" + path_ + "' line " + std::to_string(tet_lines_[first_missing / 4]) +
                                                   ": tetrahedron references node " + std::to_string(tet_nodes_[first_missing]) +
                                                   ", which is not in $Nodes (" + std::to_string(missing) + " such reference(s))"};
    return make_tet_mesh<double>(std::move(nodes), std::move(tets), report, path_);
  }

 private:
  // The next line of a section; a section end or the end of the file before `count` records.
  Status record(const char* section, long long count, long long done, const char* what) {
    if (!in_.next_line(tok_)) return truncated_error(path_, count, what, done);
    if (tok_[0].size() > 0 && tok_[0][0] == '$')
      return Error{ErrorCode::TruncatedFile, "'" + path_ + "' line " + std::to_string(in_.line()) + ": " + section + " announces " +
                                                 std::to_string(count) + " " + what + " but " + std::string(tok_[0]) + " comes after " +
                                                 std::to_string(done)};
    return {};
  }

  Status expect_end(const char* end) {
    if (!in_.next_line(tok_)) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' is truncated: " + std::string(end) + " is missing"};
    if (tok_[0] != end)
      return parse_error(path_, in_.line(), "expected " + std::string(end) + ", found '" + std::string(tok_[0]) + "' (more records than announced?)");
    return {};
  }

  Status integers(size_t n, long long* out, const char* what) {
    if (tok_.size() < n) return parse_error(path_, in_.line(), std::string("expected ") + what);
    for (size_t i = 0; i < n; ++i)
      if (!parse_int(tok_[i], out[i])) return parse_error(path_, in_.line(), "cannot parse '" + std::string(tok_[i]) + "' in " + what);
    return {};
  }

  Status add_node(long long tag, const std::string_view* xyz) {
    double p[3];
    for (int k = 0; k < 3; ++k)
      if (!parse_double(xyz[k], p[k])) return parse_error(path_, in_.line(), "cannot parse coordinate '" + std::string(xyz[k]) + "'");
    if (!index_of_.emplace(tag, static_cast<int>(coords_.size() / 3)).second)
      return parse_error(path_, in_.line(), "node tag " + std::to_string(tag) + " appears twice");
    coords_.insert(coords_.end(), p, p + 3);
    return {};
  }

  Status add_tet(const std::string_view* nodes) {
    for (int k = 0; k < 4; ++k) {
      long long tag = 0;
      if (!parse_int(nodes[k], tag)) return parse_error(path_, in_.line(), "cannot parse node tag '" + std::string(nodes[k]) + "'");
      tet_nodes_.push_back(tag);
    }
    tet_lines_.push_back(in_.line());
    return {};
  }

  Status volume_type_error(long long type) {
    const char* name = gmsh_volume_type_name(type);
    return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "' line " + std::to_string(in_.line()) + ": element type " + std::to_string(type) +
                                                   " (" + name + "); only linear 4-node tetrahedra (type 4) are supported"};
  }

  // MSH 2.2: "<#nodes>", then "<tag> <x> <y> <z>".
  Status read_nodes_22() {
    long long count = 0;
    if (!in_.next_line(tok_)) return truncated_error(path_, 1, "header lines in $Nodes", 0);
    if (Status s = integers(1, &count, "the number of nodes"); !s) return s;
    if (Status s = check_count(path_, in_.line(), count, "nodes", in_.remaining(), 8); !s) return s;
    coords_.reserve(coords_.size() + static_cast<size_t>(count) * 3);
    for (long long i = 0; i < count; ++i) {
      if (Status s = record("$Nodes", count, i, "nodes"); !s) return s;
      long long tag = 0;
      if (tok_.size() < 4) return parse_error(path_, in_.line(), "expected <tag> <x> <y> <z>");
      if (Status s = integers(1, &tag, "a node tag"); !s) return s;
      if (Status s = add_node(tag, &tok_[1]); !s) return s;
    }
    return expect_end("$EndNodes");
  }

  // MSH 2.2: "<#elements>", then "<tag> <type> <#tags> <tag>... <node>...".
  Status read_elements_22() {
    long long count = 0;
    if (!in_.next_line(tok_)) return truncated_error(path_, 1, "header lines in $Elements", 0);
    if (Status s = integers(1, &count, "the number of elements"); !s) return s;
    if (Status s = check_count(path_, in_.line(), count, "elements", in_.remaining(), 8); !s) return s;
    for (long long i = 0; i < count; ++i) {
      if (Status s = record("$Elements", count, i, "elements"); !s) return s;
      long long head[3];
      if (Status s = integers(3, head, "<tag> <type> <#tags>"); !s) return s;
      const long long type = head[1], ntags = head[2];
      if (type == kGmshTet) {
        if (ntags < 0 || ntags > 1000 || tok_.size() != static_cast<size_t>(3 + ntags + 4))
          return parse_error(path_, in_.line(), "a 4-node tetrahedron needs 3 + #tags + 4 values, found " + std::to_string(tok_.size()));
        if (Status s = add_tet(&tok_[static_cast<size_t>(3 + ntags)]); !s) return s;
      } else if (gmsh_volume_type_name(type)) {
        return volume_type_error(type);
      }  // points, lines, triangles, quads...: not part of a tet mesh
    }
    return expect_end("$EndElements");
  }

  // MSH 4.1: "<#blocks> <#nodes> <min tag> <max tag>", then per block
  // "<dim> <entity> <parametric> <#nodes in block>", its tags, then its coordinates.
  Status read_nodes_41() {
    long long head[4];
    if (!in_.next_line(tok_)) return truncated_error(path_, 1, "header lines in $Nodes", 0);
    if (Status s = integers(4, head, "<#blocks> <#nodes> <min tag> <max tag>"); !s) return s;
    const long long blocks = head[0], count = head[1];
    if (Status s = check_count(path_, in_.line(), blocks, "node blocks", in_.remaining(), 8); !s) return s;
    if (Status s = check_count(path_, in_.line(), count, "nodes", in_.remaining(), 8); !s) return s;
    coords_.reserve(coords_.size() + static_cast<size_t>(count) * 3);
    std::vector<long long> tags;
    long long done = 0;
    for (long long b = 0; b < blocks; ++b) {
      if (Status s = record("$Nodes", count, done, "nodes"); !s) return s;
      long long block[4];
      if (Status s = integers(4, block, "<dim> <entity> <parametric> <#nodes in block>"); !s) return s;
      const long long dim = block[0], parametric = block[2], n = block[3];
      if (Status s = check_count(path_, in_.line(), n, "nodes", in_.remaining(), 8); !s) return s;
      if (n > count - done) return parse_error(path_, in_.line(), "node blocks hold more than the " + std::to_string(count) + " nodes announced");
      tags.assign(static_cast<size_t>(n), 0);
      for (long long i = 0; i < n; ++i) {
        if (Status s = record("$Nodes", count, done + i, "node tags"); !s) return s;
        if (tok_.size() != 1) return parse_error(path_, in_.line(), "expected one node tag");
        if (Status s = integers(1, &tags[static_cast<size_t>(i)], "a node tag"); !s) return s;
      }
      const size_t values = 3 + (parametric != 0 ? static_cast<size_t>(std::max(0LL, std::min(dim, 3LL))) : 0);
      for (long long i = 0; i < n; ++i) {
        if (Status s = record("$Nodes", count, done + i, "node coordinates"); !s) return s;
        if (tok_.size() != values)
          return parse_error(path_, in_.line(), "expected " + std::to_string(values) + " coordinates, found " + std::to_string(tok_.size()));
        if (Status s = add_node(tags[static_cast<size_t>(i)], &tok_[0]); !s) return s;
      }
      done += n;
    }
    if (done != count) return truncated_error(path_, count, "nodes", done);
    return expect_end("$EndNodes");
  }

  // MSH 4.1: "<#blocks> <#elements> <min tag> <max tag>", then per block
  // "<dim> <entity> <type> <#elements in block>" and one "<tag> <node>..." line per element.
  Status read_elements_41() {
    long long head[4];
    if (!in_.next_line(tok_)) return truncated_error(path_, 1, "header lines in $Elements", 0);
    if (Status s = integers(4, head, "<#blocks> <#elements> <min tag> <max tag>"); !s) return s;
    const long long blocks = head[0], count = head[1];
    if (Status s = check_count(path_, in_.line(), blocks, "element blocks", in_.remaining(), 8); !s) return s;
    if (Status s = check_count(path_, in_.line(), count, "elements", in_.remaining(), 4); !s) return s;
    long long done = 0;
    for (long long b = 0; b < blocks; ++b) {
      if (Status s = record("$Elements", count, done, "elements"); !s) return s;
      long long block[4];
      if (Status s = integers(4, block, "<dim> <entity> <type> <#elements in block>"); !s) return s;
      const long long dim = block[0], type = block[2], n = block[3];
      if (Status s = check_count(path_, in_.line(), n, "elements", in_.remaining(), 4); !s) return s;
      if (n > count - done)
        return parse_error(path_, in_.line(), "element blocks hold more than the " + std::to_string(count) + " elements announced");
      if (type != kGmshTet && (dim == 3 || gmsh_volume_type_name(type)) && n > 0) {
        if (!gmsh_volume_type_name(type))
          return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "' line " + std::to_string(in_.line()) + ": volume element type " +
                                                         std::to_string(type) + "; only linear 4-node tetrahedra (type 4) are supported"};
        return volume_type_error(type);
      }
      for (long long i = 0; i < n; ++i) {
        if (Status s = record("$Elements", count, done + i, "elements"); !s) return s;
        if (type != kGmshTet) continue;  // points, lines, triangles...: not part of a tet mesh
        if (tok_.size() != 5) return parse_error(path_, in_.line(), "expected <tag> and 4 node tags");
        if (Status s = add_tet(&tok_[1]); !s) return s;
      }
      done += n;
    }
    if (done != count) return truncated_error(path_, count, "elements", done);
    return expect_end("$EndElements");
  }

  std::string path_;
  TextCursor in_;
  std::vector<std::string_view> tok_;
  bool v4_ = false;
  std::vector<double> coords_;                   // 3 per node, in file order
  std::unordered_map<long long, int> index_of_;  // node tag -> row (tags may be sparse)
  std::vector<long long> tet_nodes_;             // 4 node tags per tet
  std::vector<int> tet_lines_;                   // line of each tet, for messages
};

}  // namespace detail

/// Reads the linear tetrahedra (element type 4) of an ASCII Gmsh MSH 2.2 or 4.1 file. Node tags
/// may be sparse and in any order; points, lines, triangles and quads are ignored (with the
/// nodes only they use); other volume elements (second-order type 11, hexahedra, ...) are an
/// error. Unknown sections are skipped. Records are read one per line, as Gmsh writes them
/// (in 4.1 each node tag and each coordinate triple on its own line). Files with CRLF line
/// ends read too. The mesh goes through make_tet_mesh.
///
/// Errors (naming the file): FileNotFound, EmptyFile, TruncatedFile (fewer records than
/// announced, a missing section), ParseError (with the line), UnsupportedFormat (binary, MSH 1
/// or 4.0, non-tet volume elements), IndexOutOfRange (a node tag not in $Nodes), and those of
/// make_tet_mesh.
///
/// @param report  optional; what make_tet_mesh repaired
/// @return #N by 3 nodes (m), #T by 4 tets
inline Result<TetMesh<double>> read_gmsh(const std::string& path, TetMeshReport* report = nullptr) {
  try {
    std::string text;
    if (Status s = detail::read_text_file(path, text); !s) return s.error();
    return detail::GmshReader(path, text).read(report);
  } catch (...) {
    return detail::error_from_exception("reading '" + path + "'");
  }
}

/// Writes `mesh` as an ASCII Gmsh file, MSH 2.2 or 4.1, nodes and tets numbered from 1, all in
/// one volume entity (tag 1), coordinates in the shortest exact form.
///
/// Errors: InvalidArgument (a tet index outside the nodes), FileNotFound, TruncatedFile.
template <class Scalar>
Status write_gmsh(const std::string& path, const TetMesh<Scalar>& mesh, GmshVersion version = GmshVersion::V41) {
  try {
    const int n = mesh.num_nodes(), t = mesh.num_tets();
    for (int e = 0; e < t; ++e)
      for (int k = 0; k < 4; ++k)
        if (mesh.tets(e, k) < 0 || mesh.tets(e, k) >= n)
          return Status(ErrorCode::InvalidArgument, "write_gmsh '" + path + "': tet " + std::to_string(e) + " references node " +
                                                        std::to_string(mesh.tets(e, k)) + " of " + std::to_string(n));
    const bool v4 = version == GmshVersion::V41;
    const std::string sn = std::to_string(n), st = std::to_string(t);
    std::string out;
    out.reserve(static_cast<size_t>(n) * 64 + static_cast<size_t>(t) * 40 + 128);
    out += v4 ? "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" : "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
    out += "$Nodes\n";
    if (v4) {
      out += n > 0 ? "1 " + sn + " 1 " + sn + "\n3 1 0 " + sn + "\n" : std::string("0 0 0 0\n");
      for (int i = 0; i < n; ++i) {
        detail::append_number(out, i + 1);
        out += '\n';
      }
    } else {
      out += sn + "\n";
    }
    for (int i = 0; i < n; ++i) {
      if (!v4) {
        detail::append_number(out, i + 1);
        out += ' ';
      }
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        detail::append_number(out, static_cast<double>(mesh.nodes(i, k)));
      }
      out += '\n';
    }
    out += "$EndNodes\n$Elements\n";
    if (v4)
      out += t > 0 ? "1 " + st + " 1 " + st + "\n3 1 4 " + st + "\n" : std::string("0 0 0 0\n");
    else
      out += st + "\n";
    for (int e = 0; e < t; ++e) {
      detail::append_number(out, e + 1);
      out += v4 ? "" : " 4 2 0 1";  // type 4, tags: physical 0, elementary entity 1
      for (int k = 0; k < 4; ++k) {
        out += ' ';
        detail::append_number(out, mesh.tets(e, k) + 1);
      }
      out += '\n';
    }
    out += "$EndElements\n";
    return detail::write_text_file(path, out);
  } catch (...) {
    return detail::error_from_exception("writing '" + path + "'");
  }
}

}  // namespace fracture
