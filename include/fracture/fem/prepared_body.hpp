#pragma once
// prepare_body: everything about a fracturable body that does not depend on the impact,
// computed once when the body is registered: elements, masses, mass properties, surface data,
// the 3-2-1 support and the factorization of the constrained linear stiffness.

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <array>
#include <exception>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/fem/boundary_surface.hpp"
#include "fracture/fem/choose_support.hpp"
#include "fracture/fem/constrained_system.hpp"
#include "fracture/fem/mass_properties.hpp"
#include "fracture/fem/material.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/fem/volumetric_locking.hpp"
#include "fracture/mesh/connected_components.hpp"
#include "fracture/result.hpp"
#include "fracture/mesh/tet_mesh.hpp"
#include "fracture/result.hpp"

namespace fracture {

/// How to prepare a body.
struct PrepareSettings {
  SolverSettings solver;                            ///< backend of the support factorization
  std::array<int, 3> support_nodes = {-1, -1, -1};  ///< 3-2-1 support nodes a, b, c; -1: chosen (see choose_support)
  bool factorize = true;                            ///< false: skip the support factorization (a body used only with fixed-node solves)
};

/// Wall-clock cost of prepare_body (ms).
struct PrepareTimings {
  double elements = 0;   ///< per-tet precompute, masses, mass properties, surface data
  SystemTimings system;  ///< pattern, assembly, analysis, factorization of the support system
  double total = 0;      ///< all of prepare_body
};

/// A body ready for impacts. Holds its own copy of the mesh. Move-only. One solve at a time per
/// body (the factorization's workspace is shared); different bodies are independent.
template <class Scalar = double>
struct PreparedBody {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  TetMesh<Scalar> mesh;              ///< rest configuration (m), topology up to date
  Material material;                 ///< SI
  TetElements<Scalar> elements;      ///< Dm^-1, volumes, Lamé parameters
  Vector lumped_mass;                ///< #N nodal masses (kg)
  MassProperties<Scalar> mass;       ///< exact mass (kg), volume (m^3), centre (m), inertia about it (kg m^2)
  Scalar size = 0;                   ///< bounding-box diagonal (m): the length scale of tolerances
  BoundarySurface<Scalar> boundary;  ///< surface data for contact loads
  Support321<Scalar> support;        ///< the 3-2-1 support of the default boundary condition
  ConstrainedSystem<Scalar> system;  ///< K0 on the support's unknowns and its factorization
  SolverSettings solver_settings;    ///< as prepared (used for per-impact systems too)
  PrepareTimings timings;
  std::vector<Warning> warnings;  ///< conditions that make the results less accurate (volumetric locking: nu close to 0.5)

  int num_nodes() const { return mesh.num_nodes(); }
  int num_tets() const { return mesh.num_tets(); }

  /// Approximate bytes held (elements, masses, surface, pattern, matrix, factorization; not the mesh).
  std::size_t memory_bytes() const {
    return static_cast<std::size_t>(elements.rest_inverse.size() + elements.volume.size() + lumped_mass.size()) * sizeof(Scalar) +
           boundary.nodes.size() * (sizeof(int) + 4 * sizeof(Scalar)) + system.memory_bytes();
  }
};

/// Prepares `mesh` (a single face-connected body) made of `material`.
/// Errors: the material's (validate_material); InvalidArgument for an empty mesh, a mesh of
/// several face-connected components ("prepare each piece as its own body"), or a body of zero
/// volume; the elements' errors (degenerate or inverted tets, bad indices, NaN: see
/// compute_tet_elements); support and factorization errors; InternalError on allocation failure.
template <class Scalar>
Result<PreparedBody<Scalar>> prepare_body(const TetMesh<Scalar>& mesh, const Material& material, const PrepareSettings& settings = {}) {
  using Clock = std::chrono::steady_clock;
  try {
    const auto t_start = Clock::now();
    PreparedBody<Scalar> body;
    if (Status s = validate_material(material); !s) return s.error();
    if (mesh.num_tets() == 0 || mesh.num_nodes() < 4) return Error{ErrorCode::InvalidArgument, "prepare_body: the mesh has no tets"};
    body.mesh = mesh;
    if (body.mesh.neighbors.rows() != body.mesh.num_tets() || body.mesh.boundary_face_tet.size() != body.mesh.boundary_faces.rows() ||
        body.mesh.boundary_faces.rows() == 0) {
      if (body.mesh.update_topology() != 0) return Error{ErrorCode::NonManifold, "prepare_body: faces shared by more than two tets"};
    }
    body.material = material;
    if (const VolumetricLocking locking = volumetric_locking(material); locking.at_risk)
      body.warnings.push_back({WarningCode::VolumetricLocking, locking.message});
    Result<TetElements<Scalar>> elements = compute_tet_elements(body.mesh, material);
    if (!elements) return elements.error();
    body.elements = std::move(elements.value());
    const Scalar volume = body.elements.volume.sum();
    if (!(volume > 0)) return Error{ErrorCode::DegenerateElement, "prepare_body: the body has zero volume"};
    const int components = face_connected_components(body.mesh);
    if (components != 1)
      return Error{ErrorCode::InvalidArgument,
                   "prepare_body: the mesh has " + std::to_string(components) + " face-connected components; prepare each piece as its own body"};
    body.lumped_mass = lumped_masses(body.mesh, body.elements, material.density);
    body.mass = mass_properties(body.mesh, material.density);
    body.size = (body.mesh.nodes.colwise().maxCoeff() - body.mesh.nodes.colwise().minCoeff()).norm();
    body.boundary = make_boundary_surface(body.mesh);
    body.solver_settings = settings.solver;
    Result<Support321<Scalar>> support = choose_support(body.mesh, body.mass.center, settings.support_nodes);
    if (!support) return support.error();
    body.support = support.value();
    body.timings.elements = detail::elapsed_ms(t_start);
    Result<ConstrainedSystem<Scalar>> system = make_constrained_system(
        body.mesh, body.elements, make_support_dof_map<Scalar>(body.mesh.num_nodes(), body.support), settings.solver, settings.factorize);
    if (!system) return system.error();
    body.system = std::move(system.value());
    body.timings.system = body.system.timings;
    body.timings.total = detail::elapsed_ms(t_start);
    return body;
  } catch (const std::bad_alloc&) {
    return Error{ErrorCode::InternalError, "prepare_body: out of memory"};
  } catch (const std::exception& e) {
    return Error{ErrorCode::InternalError, std::string("prepare_body: ") + e.what()};
  }
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<PreparedBody<double>> prepare_body<double>(const TetMesh<double>&, const Material&, const PrepareSettings&);
}  // namespace fracture
#endif
