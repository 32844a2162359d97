#pragma once
// make_linear_solver: the factory behind SolverBackend. Auto picks CHOLMOD when the
// fracture::cholmod component is compiled in (FRACTURE_HAS_CHOLMOD=1) and Scalar is double.

#include <exception>
#include <memory>
#include <string>
#include <type_traits>

#include "fracture/detail/compiled_lib.hpp"
#include "fracture/solve/eigen_ldlt_solver.hpp"
#include "fracture/solve/linear_solver.hpp"
#include "fracture/solve/pcg_solver.hpp"

// The one preprocessor switch of the core: the macro is defined only by the fracture::cholmod
// CMake component, which also links CHOLMOD, so a user who does not opt in never sees CHOLMOD.
#if defined(FRACTURE_HAS_CHOLMOD) && FRACTURE_HAS_CHOLMOD
#include "fracture/solve/cholmod_solver.hpp"
#define FRACTURE_DETAIL_CHOLMOD_AVAILABLE 1
#else
#define FRACTURE_DETAIL_CHOLMOD_AVAILABLE 0
#endif

namespace fracture {

/// Settings of the sparse solver of a body.
struct SolverSettings {
  SolverBackend backend = SolverBackend::Auto;  ///< see SolverBackend
  PcgSettings pcg;                              ///< for SolverBackend::Pcg
};

/// Whether CHOLMOD was compiled in (the fracture::cholmod component is linked).
constexpr bool cholmod_available() { return FRACTURE_DETAIL_CHOLMOD_AVAILABLE != 0; }

/// The backend `requested` resolves to for this Scalar: Auto -> Cholmod if available and Scalar
/// is double, else EigenLdlt; Cholmod for float -> EigenLdlt (CHOLMOD is double only).
/// Cholmod requested but not compiled in is an error in make_linear_solver, not a fallback.
template <class Scalar>
SolverBackend resolve_backend(SolverBackend requested) {
  constexpr bool is_double = std::is_same<Scalar, double>::value;
  if (requested == SolverBackend::Auto) return cholmod_available() && is_double ? SolverBackend::Cholmod : SolverBackend::EigenLdlt;
  if (requested == SolverBackend::Cholmod && !is_double) return SolverBackend::EigenLdlt;
  return requested;
}

/// A new, empty solver for `settings.backend`. InvalidArgument when Cholmod is requested
/// explicitly but the fracture::cholmod component is not compiled in.
template <class Scalar = double>
Result<std::unique_ptr<LinearSolver<Scalar>>> make_linear_solver(const SolverSettings& settings = {}) try {
  using Ptr = std::unique_ptr<LinearSolver<Scalar>>;
  const SolverBackend b = resolve_backend<Scalar>(settings.backend);
  switch (b) {
    case SolverBackend::EigenLdlt: return Ptr(new EigenLdltSolver<Scalar>());
    case SolverBackend::Pcg: return Ptr(new PcgSolver<Scalar>(settings.pcg));
    case SolverBackend::Cholmod:
#if FRACTURE_DETAIL_CHOLMOD_AVAILABLE
      if constexpr (std::is_same<Scalar, double>::value) return Ptr(new CholmodSolver());
#endif
      return Error{ErrorCode::InvalidArgument, "solver backend 'cholmod' is not compiled in: link the fracture::cholmod CMake component"};
    case SolverBackend::Auto: break;
  }
  return Error{ErrorCode::InternalError, "unresolved solver backend"};
} catch (const std::exception& e) {
  return Error{ErrorCode::InternalError, std::string("make_linear_solver: ") + e.what()};
}

/// Parses "auto", "eigen-ldlt" (or "eigen", "ldlt"), "cholmod", "pcg".
inline Result<SolverBackend> solver_backend_by_name(const std::string& name) {
  if (name == "auto") return SolverBackend::Auto;
  if (name == "eigen-ldlt" || name == "eigen" || name == "ldlt") return SolverBackend::EigenLdlt;
  if (name == "cholmod") return SolverBackend::Cholmod;
  if (name == "pcg" || name == "cg") return SolverBackend::Pcg;
  return Error{ErrorCode::InvalidArgument, "unknown solver backend '" + name + "' (known: auto, eigen-ldlt, cholmod, pcg)"};
}

}  // namespace fracture

#if FRACTURE_INSTANTIATE_DOUBLE  // compiled once in fracture::compiled (detail/compiled_lib.hpp)
namespace fracture {
FRACTURE_EXTERN_TEMPLATE_FEM Result<std::unique_ptr<LinearSolver<double>>> make_linear_solver<double>(const SolverSettings&);
}  // namespace fracture
#endif
