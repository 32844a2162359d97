// fracture::compiled: the surface checks and tet-mesh construction, for double, compiled once.
#define FRACTURE_COMPILING_MESH
#include "fracture/mesh/check_surface.hpp"
#include "fracture/mesh/make_tet_mesh.hpp"
