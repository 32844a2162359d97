// fracture::compiled: FractureSystem's members, compiled once.
#define FRACTURE_COMPILING_SYSTEM
#include "fracture/world/fracture_system.hpp"
