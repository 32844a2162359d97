#pragma once
// Legacy VTK ASCII unstructured grids of tetrahedra (cell type 10), with per-cell and per-point
// arrays, so meshes, pieces and fields can be inspected in ParaView.
// Format: https://vtk.org/wp-content/uploads/2015/04/file-formats.pdf ("Simple Legacy Formats")

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fracture/mesh/detail/text_io.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// A named array over the cells or the points of a VTK file: #items by #components values,
/// either real (`scalars`) or integer (`ints`); the other matrix stays empty (0 columns).
/// A vector field is #items by 3. Example: `VtkField{"piece", {}, piece_of_tet}` with a VectorXi.
struct VtkField {
  std::string name;         ///< array name, no whitespace
  Eigen::MatrixXd scalars;  ///< #items by #components real values
  Eigen::MatrixXi ints;     ///< #items by #components integer values

  bool is_int() const { return ints.cols() > 0; }
  int num_items() const { return static_cast<int>(is_int() ? ints.rows() : scalars.rows()); }
  int num_components() const { return static_cast<int>(is_int() ? ints.cols() : scalars.cols()); }
};

/// The arrays found in a VTK file, in file order.
struct VtkData {
  std::vector<VtkField> cell_data;   ///< one item per tet
  std::vector<VtkField> point_data;  ///< one item per node (of the returned mesh)

  /// The cell / point array called `name`, or nullptr.
  const VtkField* cell(const std::string& name) const { return find(cell_data, name); }
  const VtkField* point(const std::string& name) const { return find(point_data, name); }

 private:
  static const VtkField* find(const std::vector<VtkField>& fields, const std::string& name) {
    for (const VtkField& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
};

namespace detail {

inline constexpr int kVtkTetra = 10;

inline bool vtk_is_real_type(std::string_view type) {
  const std::string t = to_lower(type);
  return t == "float" || t == "double" || t == "vtktypefloat32" || t == "vtktypefloat64";
}

class VtkReader {
 public:
  VtkReader(const std::string& path, const std::string& text) : path_(path), in_(text) {}

  Result<TetMesh<double>> read(VtkData* fields, TetMeshReport* report) {
    std::string_view line;
    if (!in_.next_raw_line(line)) return Error{ErrorCode::EmptyFile, "'" + path_ + "' is empty"};
    const std::string header = to_lower(line);
    const std::string magic = "# vtk datafile version";
    if (header.compare(0, magic.size(), magic) != 0) return parse_error(path_, 1, "not a legacy VTK file (expected '# vtk DataFile Version x.x')");
    double version = 0;
    {
      std::string_view v = std::string_view(header).substr(magic.size());
      while (!v.empty() && is_blank(v.front())) v.remove_prefix(1);
      while (!v.empty() && is_blank(v.back())) v.remove_suffix(1);
      if (!parse_double(v, version)) return parse_error(path_, 1, "cannot parse the version '" + std::string(v) + "'");
    }
    if (!(version >= 1.0 && version < 6.0))
      return Error{ErrorCode::UnsupportedFormat,
                   "'" + path_ + "': legacy VTK version " + std::to_string(version) + " is not supported (1.0 to 5.1 are)"};
    new_cells_ = version >= 5.0;  // 5.x stores cells as OFFSETS and CONNECTIVITY arrays
    if (!in_.next_raw_line(line)) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' ends after its header"};
    if (!in_.next_line(tok_)) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' ends after its title"};
    const std::string encoding = to_lower(tok_[0]);
    if (encoding == "binary") return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "' is a binary VTK file; only ASCII is supported"};
    if (encoding != "ascii") return parse_error(path_, in_.line(), "expected ASCII or BINARY");
    if (!in_.next_line(tok_)) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' ends before DATASET"};
    if (to_lower(tok_[0]) != "dataset" || tok_.size() < 2) return parse_error(path_, in_.line(), "expected DATASET");
    if (to_lower(tok_[1]) != "unstructured_grid")
      return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "': DATASET " + std::string(tok_[1]) + "; only UNSTRUCTURED_GRID is supported"};

    while (in_.next_line(tok_))
      if (Status s = keyword(); !s) return s.error();
    return finish(fields, report);
  }

 private:
  enum class Section { Dataset, Cells, Points };

  Status keyword() {
    const std::string key = to_lower(tok_[0]);
    const int line = in_.line();
    if (key == "points") {
      long long n = 0;
      if (Status s = header_count(2, 1, n, "points"); !s) return s;
      Eigen::MatrixXd p;
      if (Status s = read_reals(n, 3, p, "point coordinates"); !s) return s;
      points_ = std::move(p);
      have_points_ = true;
      return {};
    }
    if (key == "cells") return read_cells();
    if (key == "cell_types") {
      long long n = 0;
      if (Status s = header_count(2, 1, n, "cell types"); !s) return s;
      if (Status s = read_ints(n, 1, cell_types_, "cell types"); !s) return s;
      have_types_ = true;
      return {};
    }
    if (key == "cell_data" || key == "point_data") {
      // Only a count to check the arrays against (they are capped as they are read): a
      // section with no arrays after it is legal.
      long long n = 0;
      if (tok_.size() < 2 || !parse_int(tok_[1], n) || n < 0 || n > std::numeric_limits<int>::max())
        return parse_error(path_, in_.line(), "expected " + std::string(tok_[0]) + " <count>");
      section_ = key == "cell_data" ? Section::Cells : Section::Points;
      (section_ == Section::Cells ? cell_items_ : point_items_) = n;
      return {};
    }
    if (key == "metadata") {  // 5.x: information about the previous array, up to a blank line
      std::string_view raw;
      while (in_.next_raw_line(raw))
        if (raw.find_first_not_of(" \t\r") == std::string_view::npos) break;
      return {};
    }
    if (key == "field") {  // FIELD <name> <#arrays>, then per array: <name> <#components> <#tuples> <type>
      long long arrays = 0;
      if (Status s = header_count(3, 2, arrays, "field arrays"); !s) return s;
      for (long long a = 0; a < arrays; ++a) {
        if (!in_.next_line(tok_)) return truncated_error(path_, arrays, "arrays in FIELD on line " + std::to_string(line), a);
        if (to_lower(tok_[0]) == "metadata") {  // belongs to the previous array
          --a;
          std::string_view raw;
          while (in_.next_raw_line(raw))
            if (raw.find_first_not_of(" \t\r") == std::string_view::npos) break;
          continue;
        }
        if (to_lower(tok_[0]) == "null_array") continue;
        long long components = 0, tuples = 0;
        if (tok_.size() < 4 || !parse_int(tok_[1], components) || !parse_int(tok_[2], tuples) || components < 1 || components > 1024)
          return parse_error(path_, in_.line(), "expected <name> <#components> <#tuples> <type>");
        if (Status s = check_count(path_, in_.line(), tuples, "array tuples", in_.remaining(), 2); !s) return s;
        if (Status s = read_field(std::string(tok_[0]), tuples, static_cast<int>(components), tok_[3]); !s) return s;
      }
      return {};
    }
    // Attributes of the current CELL_DATA / POINT_DATA section.
    int components = 0;
    size_t type_at = 2;
    bool lookup = false;
    if (key == "scalars") {
      components = 1;
      long long c = 1;
      if (tok_.size() > 3 && (!parse_int(tok_[3], c) || c < 1 || c > 4)) return parse_error(path_, line, "SCALARS takes 1 to 4 components");
      components = static_cast<int>(c);
      lookup = true;
    } else if (key == "vectors" || key == "normals") {
      components = 3;
    } else if (key == "tensors") {
      components = 9;
    } else if (key == "tensors6") {
      components = 6;
    } else if (key == "texture_coordinates") {
      long long c = 0;
      if (tok_.size() < 4 || !parse_int(tok_[2], c) || c < 1 || c > 3)
        return parse_error(path_, line, "expected TEXTURE_COORDINATES <name> <dimension> <type>");
      components = static_cast<int>(c);
      type_at = 3;
    } else if (key == "color_scalars") {
      long long c = 0;
      if (tok_.size() < 3 || !parse_int(tok_[2], c) || c < 1 || c > 4) return parse_error(path_, line, "expected COLOR_SCALARS <name> <#values>");
      components = static_cast<int>(c);
      type_at = 0;                       // always real in ASCII
    } else if (key == "lookup_table") {  // a colour table: <name> <size>, then size RGBA tuples
      long long n = 0;
      if (Status s = header_count(3, 2, n, "lookup table entries"); !s) return s;
      Eigen::MatrixXd skip;
      return read_reals(n, 4, skip, "lookup table entries");
    } else {
      return parse_error(path_, line, "unknown keyword '" + std::string(tok_[0]) + "'");
    }
    if (section_ == Section::Dataset) return parse_error(path_, line, std::string(tok_[0]) + " before CELL_DATA or POINT_DATA");
    if (tok_.size() < std::max<size_t>(type_at + 1, 2)) return parse_error(path_, line, "expected " + std::string(tok_[0]) + " <name> <type>");
    const std::string name(tok_[1]);
    const std::string type = type_at > 0 ? std::string(tok_[type_at]) : std::string("float");
    if (lookup) {  // "LOOKUP_TABLE <name>" follows SCALARS (optional in practice)
      TextCursor peek = in_;
      if (peek.next_line(tok_) && to_lower(tok_[0]) == "lookup_table") in_ = peek;
    }
    const long long items = section_ == Section::Cells ? cell_items_ : point_items_;
    return read_field(name, items, components, type);
  }

  Status header_count(size_t tokens, size_t at, long long& n, const char* what) {
    if (tok_.size() < tokens || !parse_int(tok_[at], n)) return parse_error(path_, in_.line(), "expected the number of " + std::string(what));
    return check_count(path_, in_.line(), n, what, in_.remaining(), 2);
  }

  Status read_field(std::string name, long long items, int components, std::string_view type) {
    VtkField field;
    field.name = std::move(name);
    if (vtk_is_real_type(type)) {
      if (Status s = read_reals(items, components, field.scalars, ("values of '" + field.name + "'").c_str()); !s) return s;
    } else {
      if (Status s = read_ints(items, components, field.ints, ("values of '" + field.name + "'").c_str()); !s) return s;
    }
    if (section_ == Section::Cells) cell_fields_.push_back(std::move(field));
    if (section_ == Section::Points) point_fields_.push_back(std::move(field));
    return {};  // dataset-level FIELD data (time, ...) is read and dropped
  }

  template <class Out>
  Status read_values(long long items, int components, Out& out, const char* what, bool real) {
    if (Status s = check_count(path_, in_.line(), items * components, what, in_.remaining(), 2); !s) return s;
    out.resize(static_cast<Eigen::Index>(items), components);
    std::string_view t;
    for (long long i = 0; i < items; ++i)
      for (int c = 0; c < components; ++c) {
        if (!in_.next_token(t)) return truncated_error(path_, items * components, what, i * components + c);
        bool ok = false;
        if (real) {
          double v = 0;
          ok = parse_double(t, v);
          out(static_cast<Eigen::Index>(i), c) = static_cast<typename Out::Scalar>(v);
        } else {
          long long v = 0;
          ok = parse_int(t, v) && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
          out(static_cast<Eigen::Index>(i), c) = static_cast<typename Out::Scalar>(v);
        }
        if (!ok) return parse_error(path_, in_.line(), "cannot parse '" + std::string(t) + "' in " + what);
      }
    return {};
  }
  Status read_reals(long long items, int components, Eigen::MatrixXd& out, const char* what) {
    return read_values(items, components, out, what, true);
  }
  Status read_ints(long long items, int components, Eigen::MatrixXi& out, const char* what) {
    return read_values(items, components, out, what, false);
  }

  Status read_cells() {
    long long a = 0, b = 0;
    if (tok_.size() < 3 || !parse_int(tok_[1], a) || !parse_int(tok_[2], b)) return parse_error(path_, in_.line(), "expected CELLS <n> <size>");
    if (Status s = check_count(path_, in_.line(), b, "cell values", in_.remaining(), 2); !s) return s;
    if (Status s = check_count(path_, in_.line(), a, "cells", in_.remaining(), 2); !s) return s;
    Eigen::MatrixXi offsets, connectivity;
    if (new_cells_) {  // CELLS <#offsets> <#connectivity>, OFFSETS <type> ..., CONNECTIVITY <type> ...
      if (!in_.next_line(tok_) || to_lower(tok_[0]) != "offsets") return parse_error(path_, in_.line(), "expected OFFSETS after CELLS (VTK 5)");
      if (Status s = read_ints(a, 1, offsets, "cell offsets"); !s) return s;
      if (!in_.next_line(tok_) || to_lower(tok_[0]) != "connectivity")
        return parse_error(path_, in_.line(), "expected CONNECTIVITY after OFFSETS (VTK 5)");
      if (Status s = read_ints(b, 1, connectivity, "cell connectivity"); !s) return s;
      if (a < 1 || offsets(0) != 0 || offsets(a - 1) != b)
        return parse_error(path_, in_.line(), "OFFSETS must start at 0 and end at the connectivity size");
      cell_count_ = a - 1;
    } else {  // CELLS <n> <size>, then n lines "<k> <node>..." holding size values in all
      cell_count_ = a;
      offsets.resize(static_cast<Eigen::Index>(a + 1), 1);
      connectivity.resize(static_cast<Eigen::Index>(std::max(0LL, b - a)), 1);
      offsets(0) = 0;
      std::string_view t;
      long long used = 0;
      for (long long c = 0; c < a; ++c) {
        long long k = 0;
        if (!in_.next_token(t)) return truncated_error(path_, a, "cells", c);
        if (!parse_int(t, k) || k < 0) return parse_error(path_, in_.line(), "cannot parse the node count '" + std::string(t) + "'");
        // Leaves at least one value for each remaining cell, so connectivity is never overrun.
        if (k > b || used + 1 + k + (a - c - 1) > b)
          return parse_error(path_, in_.line(), "cells hold more than the " + std::to_string(b) + " values announced");
        for (long long i = 0; i < k; ++i) {
          long long v = 0;
          if (!in_.next_token(t)) return truncated_error(path_, a, "cells", c);
          if (!parse_int(t, v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
            return parse_error(path_, in_.line(), "cannot parse the node index '" + std::string(t) + "'");
          connectivity(static_cast<Eigen::Index>(used - c + i), 0) = static_cast<int>(v);
        }
        used += 1 + k;
        offsets(static_cast<Eigen::Index>(c + 1), 0) = static_cast<int>(used - (c + 1));
      }
      if (used != b) return parse_error(path_, in_.line(), "cells hold " + std::to_string(used) + " values, " + std::to_string(b) + " announced");
    }
    // Every cell must be a 4-node tet (types are checked once CELL_TYPES is read).
    tets_.resize(static_cast<Eigen::Index>(cell_count_), 4);
    for (long long c = 0; c < cell_count_; ++c) {
      const int begin = offsets(static_cast<Eigen::Index>(c)), end = offsets(static_cast<Eigen::Index>(c + 1));
      if (end - begin != 4 || begin < 0 || end > connectivity.rows())
        return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "': cell " + std::to_string(c) + " has " + std::to_string(end - begin) +
                                                       " nodes; only tetrahedra (VTK type 10) are supported"};
      for (int k = 0; k < 4; ++k) tets_(static_cast<Eigen::Index>(c), k) = connectivity(begin + k, 0);
    }
    have_cells_ = true;
    return {};
  }

  Result<TetMesh<double>> finish(VtkData* fields, TetMeshReport* report) {
    if (!have_points_) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' has no POINTS"};
    if (!have_cells_) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' has no CELLS"};
    if (!have_types_) return Error{ErrorCode::TruncatedFile, "'" + path_ + "' has no CELL_TYPES"};
    if (cell_types_.rows() != cell_count_)
      return Error{ErrorCode::ParseError,
                   "'" + path_ + "': " + std::to_string(cell_types_.rows()) + " CELL_TYPES for " + std::to_string(cell_count_) + " CELLS"};
    int others = 0, first = -1;
    for (Eigen::Index c = 0; c < cell_types_.rows(); ++c)
      if (cell_types_(c, 0) != kVtkTetra && others++ == 0) first = static_cast<int>(c);
    if (others > 0)
      return Error{ErrorCode::UnsupportedFormat, "'" + path_ + "': " + std::to_string(others) + " cell(s) not tetrahedra; first: cell " +
                                                     std::to_string(first) + " has VTK type " + std::to_string(cell_types_(first, 0)) +
                                                     " (only type 10 is supported)"};
    const long long n = points_.rows();
    for (const VtkField& f : cell_fields_)
      if (f.num_items() != cell_count_)
        return Error{ErrorCode::ParseError, "'" + path_ + "': cell array '" + f.name + "' has " + std::to_string(f.num_items()) + " items for " +
                                                std::to_string(cell_count_) + " cells"};
    for (const VtkField& f : point_fields_)
      if (f.num_items() != n)
        return Error{ErrorCode::ParseError, "'" + path_ + "': point array '" + f.name + "' has " + std::to_string(f.num_items()) + " items for " +
                                                std::to_string(n) + " points"};

    TetMesh<double>::Nodes nodes = points_;
    TetMesh<double>::Tets tets = tets_;
    // make_tet_mesh keeps the referenced nodes in order; the point arrays must follow.
    std::vector<char> used(static_cast<size_t>(n), 0);
    for (Eigen::Index t = 0; t < tets.rows(); ++t)
      for (int k = 0; k < 4; ++k)
        if (tets(t, k) >= 0 && tets(t, k) < n) used[static_cast<size_t>(tets(t, k))] = 1;
    TetMeshReport rep;
    Result<TetMesh<double>> mesh = make_tet_mesh<double>(std::move(nodes), std::move(tets), &rep, path_);
    if (!mesh) return mesh;
    if (report) *report = rep;
    if (fields) {
      fields->cell_data = std::move(cell_fields_);
      fields->point_data = std::move(point_fields_);
      if (rep.removed_unreferenced_nodes > 0)
        for (VtkField& f : fields->point_data) {
          std::vector<int> keep;
          for (long long i = 0; i < n; ++i)
            if (used[static_cast<size_t>(i)]) keep.push_back(static_cast<int>(i));
          if (f.is_int()) {
            Eigen::MatrixXi m = f.ints(keep, Eigen::all);
            f.ints = std::move(m);
          } else {
            Eigen::MatrixXd m = f.scalars(keep, Eigen::all);
            f.scalars = std::move(m);
          }
        }
    }
    return mesh;
  }

  std::string path_;
  TextCursor in_;
  std::vector<std::string_view> tok_;
  bool new_cells_ = false;
  Section section_ = Section::Dataset;
  long long cell_items_ = 0, point_items_ = 0, cell_count_ = 0;
  bool have_points_ = false, have_cells_ = false, have_types_ = false;
  Eigen::MatrixXd points_;
  TetMesh<double>::Tets tets_;
  Eigen::MatrixXi cell_types_;
  std::vector<VtkField> cell_fields_, point_fields_;
};

inline Status vtk_append_fields(std::string& out, const std::string& path, const char* section, const std::vector<VtkField>& fields, int items) {
  if (fields.empty()) return {};
  for (const VtkField& f : fields) {
    if (f.name.empty() || f.name.find_first_of(" \t\r\n") != std::string::npos)
      return Status(ErrorCode::InvalidArgument, "write_vtk '" + path + "': array name '" + f.name + "' is empty or contains whitespace");
    if (f.ints.size() > 0 && f.scalars.size() > 0)
      return Status(ErrorCode::InvalidArgument, "write_vtk '" + path + "': array '" + f.name + "' has both scalars and ints; set one");
    if (f.num_items() != items || f.num_components() < 1)
      return Status(ErrorCode::InvalidArgument, "write_vtk '" + path + "': " + section + " array '" + f.name + "' is " +
                                                    std::to_string(f.num_items()) + " by " + std::to_string(f.num_components()) + ", expected " +
                                                    std::to_string(items) + " rows");
  }
  out += std::string(section) + " " + std::to_string(items) + "\nFIELD FieldData " + std::to_string(fields.size()) + "\n";
  for (const VtkField& f : fields) {
    const int c = f.num_components();
    out += f.name + " " + std::to_string(c) + " " + std::to_string(items) + (f.is_int() ? " int\n" : " double\n");
    for (int i = 0; i < items; ++i) {
      for (int k = 0; k < c; ++k) {
        if (k) out += ' ';
        if (f.is_int())
          append_number(out, f.ints(i, k));
        else
          append_number(out, f.scalars(i, k));
      }
      out += '\n';
    }
  }
  return {};
}

}  // namespace detail

/// Reads a legacy VTK ASCII UNSTRUCTURED_GRID of tetrahedra (versions 1.0 to 5.1; every cell
/// must be VTK type 10), with its CELL_DATA and POINT_DATA arrays (SCALARS with LOOKUP_TABLE,
/// VECTORS, NORMALS, TENSORS, TEXTURE_COORDINATES, COLOR_SCALARS, FIELD arrays; float/double
/// types become `scalars`, the integer types `ints`). The mesh goes through make_tet_mesh;
/// point arrays are compacted with the nodes it removes.
///
/// Errors (naming the file): FileNotFound, EmptyFile, TruncatedFile (fewer values than
/// announced, no POINTS/CELLS/CELL_TYPES), ParseError (with the line), UnsupportedFormat
/// (BINARY, another DATASET, a version beyond 5.x, cells other than tetrahedra), and those of
/// make_tet_mesh.
///
/// @param fields  optional; receives the arrays (one item per tet / per node of the result)
/// @param report  optional; what make_tet_mesh repaired
/// @return #N by 3 nodes (m), #T by 4 tets
inline Result<TetMesh<double>> read_vtk(const std::string& path, VtkData* fields = nullptr, TetMeshReport* report = nullptr) {
  try {
    std::string text;
    if (Status s = detail::read_text_file(path, text); !s) return s.error();
    return detail::VtkReader(path, text).read(fields, report);
  } catch (...) {
    return detail::error_from_exception("reading '" + path + "'");
  }
}

/// Writes `mesh` as a legacy VTK 3.0 ASCII UNSTRUCTURED_GRID (cell type 10), coordinates and
/// real values in the shortest exact form. Arrays go into CELL_DATA / POINT_DATA as FIELD
/// arrays (any number of components, int or double), which ParaView shows by name.
///
/// Errors: InvalidArgument (a tet index outside the nodes; an array with a bad name, both or
/// neither of scalars/ints, or not one row per tet / node), FileNotFound, TruncatedFile.
///
/// @param cell_data   arrays with #T rows
/// @param point_data  arrays with #N rows
template <class Scalar>
Status write_vtk(const std::string& path, const TetMesh<Scalar>& mesh, const std::vector<VtkField>& cell_data = {},
                 const std::vector<VtkField>& point_data = {}) {
  try {
    const int n = mesh.num_nodes(), t = mesh.num_tets();
    for (int e = 0; e < t; ++e)
      for (int k = 0; k < 4; ++k)
        if (mesh.tets(e, k) < 0 || mesh.tets(e, k) >= n)
          return Status(ErrorCode::InvalidArgument, "write_vtk '" + path + "': tet " + std::to_string(e) + " references node " +
                                                        std::to_string(mesh.tets(e, k)) + " of " + std::to_string(n));
    std::string out;
    out.reserve(static_cast<size_t>(n) * 64 + static_cast<size_t>(t) * 36 + 256);
    out += "# vtk DataFile Version 3.0\nfracture tet mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
    out += "POINTS " + std::to_string(n) + " double\n";
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        detail::append_number(out, static_cast<double>(mesh.nodes(i, k)));
      }
      out += '\n';
    }
    out += "CELLS " + std::to_string(t) + " " + std::to_string(5LL * t) + "\n";
    for (int e = 0; e < t; ++e) {
      out += '4';
      for (int k = 0; k < 4; ++k) {
        out += ' ';
        detail::append_number(out, mesh.tets(e, k));
      }
      out += '\n';
    }
    out += "CELL_TYPES " + std::to_string(t) + "\n";
    for (int e = 0; e < t; ++e) out += "10\n";
    if (Status s = detail::vtk_append_fields(out, path, "CELL_DATA", cell_data, t); !s) return s;
    if (Status s = detail::vtk_append_fields(out, path, "POINT_DATA", point_data, n); !s) return s;
    return detail::write_text_file(path, out);
  } catch (...) {
    return detail::error_from_exception("writing '" + path + "'");
  }
}

}  // namespace fracture
