#pragma once
// ConstrainedSystem: the linear stiffness of a body restricted to the unknowns of a DofMap,
// its assembly pattern and its factorization, built together and reused by every solve.

#include <chrono>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/detail/timing.hpp"
#include "fracture/fem/dof_map.hpp"
#include "fracture/fem/stiffness_assembly.hpp"
#include "fracture/fem/tet_elements.hpp"
#include "fracture/solve/make_linear_solver.hpp"

namespace fracture {

/// Wall-clock cost of building a ConstrainedSystem (ms).
struct SystemTimings {
  double pattern = 0;    ///< sparsity pattern and slot map
  double assembly = 0;   ///< linear stiffness values
  double analyze = 0;    ///< symbolic analysis (ordering)
  double factorize = 0;  ///< numeric factorization
};

/// K0 (the linear stiffness over the unknowns of `dofs`, lower triangle) and a solver holding
/// its factorization. Move-only; the matrix lives on the heap so that the solver's pointer to it
/// survives moves.
template <class Scalar = double>
struct ConstrainedSystem {
  using SparseMatrix = typename StiffnessAssembler<Scalar>::SparseMatrix;

  DofMap<Scalar> dofs;
  StiffnessAssembler<Scalar> assembler;
  std::unique_ptr<SparseMatrix> stiffness;       ///< K0, lower triangle (N/m)
  std::unique_ptr<LinearSolver<Scalar>> solver;  ///< factored K0 (or a PCG on it); null if not factored
  SystemTimings timings;

  bool factored() const { return solver != nullptr; }
  int num_free() const { return dofs.num_free; }

  /// Bytes of pattern, slot map, matrix values and factorization.
  std::size_t memory_bytes() const {
    return assembler.memory_bytes() + (stiffness ? static_cast<std::size_t>(stiffness->nonZeros()) * (sizeof(Scalar) + sizeof(int)) : 0) +
           (solver ? solver->memory_bytes() : 0);
  }
};

/// Builds the pattern, assembles K0 and (when `factorize`) factors it with `settings.backend`.
/// Errors: InvalidArgument when no unknown is left or the matrix is not positive definite (a
/// rigid mode left unconstrained), or the backend is unavailable.
template <class Scalar>
Result<ConstrainedSystem<Scalar>> make_constrained_system(const TetMesh<Scalar>& mesh, const TetElements<Scalar>& elements, DofMap<Scalar> dofs,
                                                          const SolverSettings& settings, bool factorize = true) try {
  using Clock = std::chrono::steady_clock;
  ConstrainedSystem<Scalar> s;
  if (dofs.num_free == 0) return Error{ErrorCode::InvalidArgument, "every degree of freedom is constrained: nothing to solve"};
  auto t0 = Clock::now();
  s.assembler = StiffnessAssembler<Scalar>(mesh, dofs);
  s.timings.pattern = detail::elapsed_ms(t0);
  t0 = Clock::now();
  s.stiffness = std::make_unique<typename ConstrainedSystem<Scalar>::SparseMatrix>(s.assembler.pattern());
  s.assembler.assemble(mesh, elements, dofs, nullptr, *s.stiffness);
  s.timings.assembly = detail::elapsed_ms(t0);
  s.dofs = std::move(dofs);
  if (!factorize) return s;
  Result<std::unique_ptr<LinearSolver<Scalar>>> solver = make_linear_solver<Scalar>(settings);
  if (!solver) return solver.error();
  t0 = Clock::now();
  if (Status st = solver.value()->analyze(*s.stiffness); !st) return st.error();
  s.timings.analyze = detail::elapsed_ms(t0);
  t0 = Clock::now();
  if (Status st = solver.value()->factorize(*s.stiffness); !st) return st.error();
  s.timings.factorize = detail::elapsed_ms(t0);
  s.solver = std::move(solver.value());
  return s;
} catch (const std::exception& e) {
  return Error{ErrorCode::InternalError, std::string("make_constrained_system: ") + e.what()};
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<ConstrainedSystem<double>> make_constrained_system<double>(const TetMesh<double>&, const TetElements<double>&,
                                                                                               DofMap<double>, const SolverSettings&, bool);
}  // namespace fracture
#endif
