// Bad files, systematically and across formats: every truncation of a valid file of each format,
// empty and blank files, and the same defect written in each tet format (TetGen, Gmsh 2.2 and 4.1,
// VTK), which must give the same error code in all of them, with the file named. A reader may
// refuse anything; what it accepts must be a valid mesh.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "fracture/fem/prepared_body.hpp"
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/io_obj.hpp"
#include "fracture/mesh/read_tet_mesh.hpp"
#include "mesh/io_test_util.hpp"

using fracture::ErrorCode;
using fracture::TetMesh;
using fracture_test::TempDir;

namespace {

std::string read_file(const std::string& path) { return fracture_test::read_all(path); }

// What make_tet_mesh promises of an accepted mesh.
bool valid_tet_mesh(const TetMesh<double>& m) {
  if (m.num_tets() == 0 || !m.nodes.allFinite()) return false;
  for (int t = 0; t < m.num_tets(); ++t) {
    for (int k = 0; k < 4; ++k)
      if (m.tets(t, k) < 0 || m.tets(t, k) >= m.num_nodes()) return false;
    const Eigen::Vector3d a = m.nodes.row(m.tets(t, 0)), b = m.nodes.row(m.tets(t, 1)), c = m.nodes.row(m.tets(t, 2)), d = m.nodes.row(m.tets(t, 3));
    if (!(fracture::tet_signed_volume(a, b, c, d) > 0)) return false;
  }
  return true;
}

TetMesh<double> cube_mesh() {
  TetMesh<double> m = fracture_test::kuhn_grid(1);
  return m;
}

bool names(const fracture::Error& e, const std::string& path) { return e.message.find(path) != std::string::npos; }

}  // namespace

TEST_CASE("Every truncation of a valid tet mesh file is refused naming the file, or read as a valid mesh", "[reliability][io]") {
  TempDir dir;
  const TetMesh<double> cube = cube_mesh();
  REQUIRE(fracture::write_tetgen(dir.file("cube"), cube).ok());
  REQUIRE(fracture::write_gmsh(dir.file("cube22.msh"), cube, fracture::GmshVersion::V22).ok());
  REQUIRE(fracture::write_gmsh(dir.file("cube41.msh"), cube, fracture::GmshVersion::V41).ok());
  REQUIRE(fracture::write_vtk(dir.file("cube.vtk"), cube, {{"damage", Eigen::VectorXd::Ones(cube.num_tets()), {}}},
                              {{"u", Eigen::MatrixXd::Zero(cube.num_nodes(), 3), {}}})
              .ok());
  const std::string node = read_file(dir.file("cube.node")), ele = read_file(dir.file("cube.ele"));
  struct Case {
    std::string name, text;
    std::function<std::string(const std::string&)> write;  // writes the truncated text, returns the path to read
  };
  std::vector<Case> cases = {
      {"cube22.msh", read_file(dir.file("cube22.msh")), [&](const std::string& t) { return dir.write("t22.msh", t); }},
      {"cube41.msh", read_file(dir.file("cube41.msh")), [&](const std::string& t) { return dir.write("t41.msh", t); }},
      {"cube.vtk", read_file(dir.file("cube.vtk")), [&](const std::string& t) { return dir.write("t.vtk", t); }},
      {"cube.node", node,
       [&](const std::string& t) {
         dir.write("tn.ele", ele);
         return dir.write("tn.node", t);
       }},
      {"cube.ele", ele,
       [&](const std::string& t) {
         dir.write("te.node", node);
         dir.write("te.ele", t);
         return dir.file("te.node");
       }},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    int refused = 0, accepted = 0;
    for (size_t cut = 0; cut < c.text.size(); ++cut) {
      const std::string path = c.write(c.text.substr(0, cut));
      INFO("cut at byte " << cut << " of " << c.text.size());
      auto r = fracture::read_tet_mesh(path);
      if (r.ok()) {
        ++accepted;
        CHECK(valid_tet_mesh(r.value()));
        // Accepted only when nothing the mesh needs was cut off (a partial last number may still parse).
        CHECK(r->num_tets() == cube.num_tets());
      } else {
        ++refused;
        CHECK(r.error().code != ErrorCode::InternalError);
        CHECK(!r.error().message.empty());
        // The message names the file that is short (for TetGen: the pair, or the one file).
        const std::string base = path.substr(0, path.rfind('.'));
        CHECK(names(r.error(), base));
      }
    }
    CHECK(refused > 0);
    // At most the trailing section end / last line may be missing for the mesh to be complete.
    CHECK(accepted < static_cast<int>(c.text.size()) / 4);
  }
}

TEST_CASE("Every truncation of a closed OBJ surface is refused or read as faces in range", "[reliability][io][obj]") {
  const std::string obj =
      "# cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  int closed = 0;
  for (size_t cut = 0; cut < obj.size(); ++cut) {
    INFO("cut at byte " << cut);
    auto r = fracture::parse_obj(obj.substr(0, cut), "cube.obj");
    if (!r.ok()) {
      CHECK(r.error().code != ErrorCode::InternalError);
      CHECK(names(r.error(), "cube.obj"));
      continue;
    }
    CHECK(r->vertices.allFinite());
    for (int f = 0; f < r->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) CHECK((r->faces(f, k) >= 0 && r->faces(f, k) < r->num_vertices()));
    // A prefix is a surface with missing faces: the mesher's check refuses it as open.
    auto prepared = fracture::prepare_closed_surface(r.value(), "cube.obj");
    if (prepared.ok()) {
      ++closed;
    } else {
      CHECK((prepared.error().code == ErrorCode::OpenSurface || prepared.error().code == ErrorCode::FlatSurface ||
             prepared.error().code == ErrorCode::DegenerateElement));
      CHECK(names(prepared.error(), "cube.obj"));
    }
  }
  CHECK(closed <= 2);  // the whole text minus (part of) its final newline
}

TEST_CASE("Empty, blank and binary-garbage files of every format are refused naming the file", "[reliability][io]") {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> contents = {
      {"empty", ""}, {"blank", " \n\t\r\n  \n"}, {"bom", "\xEF\xBB\xBF\n"}, {"garbage", std::string("\x00\xff\x13\x37\n\x80", 6)}};
  for (const auto& [kind, text] : contents) {
    for (const char* ext : {".msh", ".vtk", ".node"}) {
      const std::string path = dir.write(kind + ext, text);
      if (std::string(ext) == ".node") dir.write(kind + ".ele", text);
      INFO(path);
      auto r = fracture::read_tet_mesh(path);
      REQUIRE_FALSE(r.ok());
      CHECK(names(r.error(), kind));
      if (kind != "garbage")
        CHECK(r.error().code == ErrorCode::EmptyFile);
      else
        CHECK((r.error().code == ErrorCode::ParseError || r.error().code == ErrorCode::UnsupportedFormat));
    }
    const std::string obj = dir.write(kind + ".obj", text);
    auto r = fracture::read_obj(obj);
    INFO(obj);
    REQUIRE_FALSE(r.ok());
    CHECK(names(r.error(), kind + ".obj"));
    CHECK(r.error().code != ErrorCode::InternalError);
  }
}

namespace {

// The same small mesh written by hand in each tet format; node coordinates as text so that
// "nan" and "inf" can be written, node indices 0-based (-1 and too large allowed).
struct HandMesh {
  std::vector<std::array<std::string, 3>> nodes;
  std::vector<std::array<int, 4>> tets;
};

std::string tetgen_node(const HandMesh& m) {
  std::string s = std::to_string(m.nodes.size()) + " 3 0 0\n";
  for (size_t i = 0; i < m.nodes.size(); ++i) s += std::to_string(i) + " " + m.nodes[i][0] + " " + m.nodes[i][1] + " " + m.nodes[i][2] + "\n";
  return s;
}
std::string tetgen_ele(const HandMesh& m) {
  std::string s = std::to_string(m.tets.size()) + " 4 0\n";
  for (size_t t = 0; t < m.tets.size(); ++t) {
    s += std::to_string(t);
    for (int n : m.tets[t]) s += " " + std::to_string(n);
    s += "\n";
  }
  return s;
}
// Gmsh tags are 1-based: index i is tag i + 1 (so -1 becomes tag 0, which is not a node).
std::string gmsh22(const HandMesh& m) {
  std::string s = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" + std::to_string(m.nodes.size()) + "\n";
  for (size_t i = 0; i < m.nodes.size(); ++i) s += std::to_string(i + 1) + " " + m.nodes[i][0] + " " + m.nodes[i][1] + " " + m.nodes[i][2] + "\n";
  s += "$EndNodes\n$Elements\n" + std::to_string(m.tets.size()) + "\n";
  for (size_t t = 0; t < m.tets.size(); ++t) {
    s += std::to_string(t + 1) + " 4 2 1 1";
    for (int n : m.tets[t]) s += " " + std::to_string(n + 1);
    s += "\n";
  }
  return s + "$EndElements\n";
}
std::string gmsh41(const HandMesh& m) {
  const size_t N = m.nodes.size(), T = m.tets.size();
  std::string s =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 " + std::to_string(N) + " 1 " + std::to_string(N) + "\n3 1 0 " + std::to_string(N) + "\n";
  for (size_t i = 0; i < N; ++i) s += std::to_string(i + 1) + "\n";
  for (size_t i = 0; i < N; ++i) s += m.nodes[i][0] + " " + m.nodes[i][1] + " " + m.nodes[i][2] + "\n";
  s += "$EndNodes\n$Elements\n1 " + std::to_string(T) + " 1 " + std::to_string(T) + "\n3 1 4 " + std::to_string(T) + "\n";
  for (size_t t = 0; t < T; ++t) {
    s += std::to_string(t + 1);
    for (int n : m.tets[t]) s += " " + std::to_string(n + 1);
    s += "\n";
  }
  return s + "$EndElements\n";
}
std::string vtk(const HandMesh& m) {
  const size_t N = m.nodes.size(), T = m.tets.size();
  std::string s = "# vtk DataFile Version 3.0\nhand\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " + std::to_string(N) + " double\n";
  for (const auto& n : m.nodes) s += n[0] + " " + n[1] + " " + n[2] + "\n";
  s += "CELLS " + std::to_string(T) + " " + std::to_string(5 * T) + "\n";
  for (const auto& t : m.tets)
    s += "4 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " + std::to_string(t[3]) + "\n";
  s += "CELL_TYPES " + std::to_string(T) + "\n";
  for (size_t t = 0; t < T; ++t) s += "10\n";
  return s;
}

// Two positive tets sharing the face (1, 2, 3), nodes 0 and 4 on either side.
HandMesh two_tets() { return {{{"0", "0", "0"}, {"1", "0", "0"}, {"0", "1", "0"}, {"0", "0", "1"}, {"1", "1", "1"}}, {{0, 1, 2, 3}, {4, 2, 1, 3}}}; }

struct Outcome {
  bool ok = false;
  ErrorCode code = ErrorCode::InternalError;
  std::string message;
  fracture::TetMeshReport report;
  TetMesh<double> mesh;
};

// Reads `m` written in each of the four formats.
std::vector<std::pair<std::string, Outcome>> read_in_every_format(const TempDir& dir, const std::string& name, const HandMesh& m) {
  std::vector<std::pair<std::string, std::string>> paths;
  dir.write(name + ".ele", tetgen_ele(m));
  paths.push_back({"tetgen", dir.write(name + ".node", tetgen_node(m))});
  paths.push_back({"gmsh 2.2", dir.write(name + "22.msh", gmsh22(m))});
  paths.push_back({"gmsh 4.1", dir.write(name + "41.msh", gmsh41(m))});
  paths.push_back({"vtk", dir.write(name + ".vtk", vtk(m))});
  std::vector<std::pair<std::string, Outcome>> out;
  for (const auto& [format, path] : paths) {
    Outcome o;
    auto r = fracture::read_tet_mesh(path, &o.report);
    o.ok = r.ok();
    if (r.ok()) {
      o.mesh = r.value();
    } else {
      o.code = r.error().code;
      o.message = r.error().message;
      if (!names(r.error(), dir.file(name))) o.message = "(file not named) " + o.message;
    }
    out.push_back({format, std::move(o)});
  }
  return out;
}

}  // namespace

TEST_CASE("The same defect gives the same error, naming the file and the culprit, in every tet format", "[reliability][io]") {
  TempDir dir;
  struct Defect {
    const char* name;
    std::function<void(HandMesh&)> make;
    ErrorCode code;
    const char* says;  // in the message
  };
  const std::vector<Defect> defects = {
      {"nan", [](HandMesh& m) { m.nodes[3][1] = "nan"; }, ErrorCode::NonFiniteValue, "NaN"},
      {"inf", [](HandMesh& m) { m.nodes[4][2] = "-inf"; }, ErrorCode::NonFiniteValue, "Inf"},
      {"index_too_large", [](HandMesh& m) { m.tets[1][0] = 7; }, ErrorCode::IndexOutOfRange, ""},
      {"index_negative", [](HandMesh& m) { m.tets[0][2] = -1; }, ErrorCode::IndexOutOfRange, ""},
      {"flat_tet",
       [](HandMesh& m) {
         m.nodes[4] = {"0.5", "0.5", "0"};
         m.tets[1] = {0, 1, 2, 4};
       },
       ErrorCode::DegenerateElement, "tet 1"},
      {"repeated_node",
       [](HandMesh& m) {
         m.tets[1] = {4, 2, 2, 3};
       },
       ErrorCode::DegenerateElement, "tet 1"},
      {"overlapping",
       [](HandMesh& m) {
         m.nodes[4] = {"0.2", "0.2", "0.2"};
       },
       ErrorCode::InvertedElement, "tet 1"},
      {"face_of_three",
       [](HandMesh& m) {
         m.nodes.push_back({"0.9", "0.9", "0.8"});
         m.tets.push_back({5, 2, 1, 3});
       },
       ErrorCode::NonManifold, ""},
      {"no_tets", [](HandMesh& m) { m.tets.clear(); }, ErrorCode::EmptyFile, ""},
  };
  for (const Defect& d : defects) {
    HandMesh m = two_tets();
    d.make(m);
    for (const auto& [format, o] : read_in_every_format(dir, d.name, m)) {
      INFO(d.name << " in " << format << ": " << o.message);
      REQUIRE_FALSE(o.ok);
      CHECK(o.code == d.code);
      CHECK(o.message.find("(file not named)") == std::string::npos);
      CHECK(o.message.find(d.says) != std::string::npos);
    }
  }
}

TEST_CASE("Repairable tet meshes are repaired the same way in every format, and say so", "[reliability][io]") {
  TempDir dir;
  SECTION("an inverted tet is re-oriented") {
    HandMesh m = two_tets();
    std::swap(m.tets[1][1], m.tets[1][2]);
    for (const auto& [format, o] : read_in_every_format(dir, "inverted", m)) {
      INFO(format << ": " << o.message);
      REQUIRE(o.ok);
      CHECK(valid_tet_mesh(o.mesh));
      CHECK(o.report.reoriented_tets == 1);
      CHECK(o.report.reoriented_examples == std::vector<int>{1});
    }
  }
  SECTION("a duplicated node that a tet uses cuts the mesh in two, which the report and prepare_body say") {
    HandMesh m = two_tets();
    m.nodes.push_back({"1", "0", "0"});  // a copy of node 1
    m.tets[1] = {4, 2, 5, 3};            // tet 1 no longer shares the face (1, 2, 3) with tet 0
    for (const auto& [format, o] : read_in_every_format(dir, "duplicated", m)) {
      INFO(format << ": " << o.message);
      REQUIRE(o.ok);
      CHECK(o.report.components == 2);
      auto body = fracture::prepare_body(o.mesh, fracture::materials::glass());
      REQUIRE_FALSE(body.ok());
      CHECK_THAT(body.error().message, Catch::Contains("2 face-connected components"));
    }
  }
  SECTION("unreferenced nodes (one a copy of a used node) are removed") {
    HandMesh m = two_tets();
    m.nodes.push_back({"5", "5", "5"});  // used by no tet
    m.nodes.push_back({"1", "1", "1"});  // a copy of node 4, used by no tet
    for (const auto& [format, o] : read_in_every_format(dir, "unreferenced", m)) {
      INFO(format << ": " << o.message);
      REQUIRE(o.ok);
      CHECK(o.mesh.num_nodes() == 5);
      CHECK(o.report.removed_unreferenced_nodes == 2);
      CHECK(o.report.components == 1);
    }
  }
}
