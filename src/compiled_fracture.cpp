// fracture::compiled: the fracture core (points, partition, split, pieces, velocities, convex
// parts), for double, compiled once.
#define FRACTURE_COMPILING_FRACTURE
#include "fracture/fracture_body.hpp"
#include "fracture/pieces/convex_parts.hpp"
#include "fracture/velocity/tau_velocities.hpp"
