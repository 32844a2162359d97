// Writes the seed corpora of fuzz/corpus/ with the library's own writers (a unit cube in six
// tets, with cell and point arrays; a single tet; a tetrahedron and a cube surface). Re-run it
// only to regenerate the seeds:
//   c++ -std=c++17 -I include -I /usr/include/eigen3 fuzz/make_seed_corpus.cpp -o /tmp/seeds && /tmp/seeds fuzz/corpus
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "fracture/mesh/io_gmsh.hpp"
#include "fracture/mesh/io_tetgen.hpp"
#include "fracture/mesh/io_vtk.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"

namespace fs = std::filesystem;

static std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
static void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

int main(int argc, char** argv) {
  const fs::path out = argc > 1 ? argv[1] : "fuzz/corpus";
  fracture::TetMesh<double>::Nodes cube_nodes(8, 3);
  cube_nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1;
  fracture::TetMesh<double>::Tets cube_tets(6, 4);
  cube_tets << 0, 1, 3, 7, 0, 1, 5, 7, 0, 2, 3, 7, 0, 2, 6, 7, 0, 4, 5, 7, 0, 4, 6, 7;
  auto cube = fracture::make_tet_mesh<double>(cube_nodes, cube_tets);
  fracture::TetMesh<double>::Nodes tet_nodes(4, 3);
  tet_nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  fracture::TetMesh<double>::Tets tet_tets(1, 4);
  tet_tets << 0, 1, 2, 3;
  auto tet = fracture::make_tet_mesh<double>(tet_nodes, tet_tets);
  if (!cube || !tet) return 1;
  const fs::path tmp = fs::temp_directory_path() / "fracture_seeds";
  fs::create_directories(tmp);
  fracture::VtkField damage{"damage", Eigen::MatrixXd::Constant(6, 1, 0.5), {}};
  fracture::VtkField piece{"piece", {}, Eigen::MatrixXi::Zero(6, 1)};
  fracture::VtkField u{"displacement", Eigen::MatrixXd::Zero(8, 3), {}};
  int n = 0;
  for (const auto* m : {&cube.value(), &tet.value()}) {
    const std::string name = n++ == 0 ? "cube" : "tet";
    const bool with_data = name == "cube";
    if (!fracture::write_vtk((tmp / "m.vtk").string(), *m,
                             with_data ? std::vector<fracture::VtkField>{damage, piece} : std::vector<fracture::VtkField>{},
                             with_data ? std::vector<fracture::VtkField>{u} : std::vector<fracture::VtkField>{}))
      return 1;
    put(out / "vtk" / (name + ".vtk"), slurp(tmp / "m.vtk"));
    for (auto v : {fracture::GmshVersion::V22, fracture::GmshVersion::V41}) {
      if (!fracture::write_gmsh((tmp / "m.msh").string(), *m, v)) return 1;
      put(out / "gmsh" / (name + (v == fracture::GmshVersion::V22 ? "22" : "41") + ".msh"), slurp(tmp / "m.msh"));
    }
    if (!fracture::write_tetgen((tmp / "m").string(), *m)) return 1;
    const std::string node = slurp(tmp / "m.node"), ele = slurp(tmp / "m.ele");
    put(out / "tetgen" / (name + ".tetgen"), node + std::string(1, '\0') + ele);
    put(out / "read_tet_mesh" / (name + "_tetgen"), std::string(1, '\0') + node + std::string(1, '\0') + ele);
    put(out / "read_tet_mesh" / (name + "_msh"), std::string(1, '\1') + slurp(out / "gmsh" / (name + "41.msh")));
    put(out / "read_tet_mesh" / (name + "_vtk"), std::string(1, '\2') + slurp(out / "vtk" / (name + ".vtk")));
  }
  put(out / "obj" / "tetrahedron.obj", "# a closed tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  put(out / "obj" / "cube_groups.obj",
      "o cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvn 0 0 1\nvt 0 0\n"
      "g surface\nf 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\ng crack\nf 2/1/1 3/1/1 7/1/1 6/1/1\nf 3 4 8 7\nf -8 -4 -1 -5\n");
  put(out / "obj" / "open_square.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  fs::remove_all(tmp);
  std::cout << "seeds written to " << out << "\n";
  return 0;
}
