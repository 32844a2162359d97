// fracture::compiled: the OpenVDB mesher, for double, compiled once (only with fracture::openvdb).
#define FRACTURE_COMPILING_OPENVDB
#include "fracture/mesh/tetrahedralize.hpp"
