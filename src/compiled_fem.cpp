// fracture::compiled: the FEM stage (elements, support, assembly, solvers, impact load, solve,
// strain energy), for double, compiled once.
#define FRACTURE_COMPILING_FEM
#include "fracture/energy/cap_strain_energy.hpp"
#include "fracture/energy/strain_energy.hpp"
#include "fracture/fem/boundary_surface.hpp"
#include "fracture/fem/choose_support.hpp"
#include "fracture/fem/constrained_system.hpp"
#include "fracture/fem/impact_load.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/prepared_body.hpp"
#include "fracture/fem/quasi_static_solve.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/solve/make_linear_solver.hpp"
