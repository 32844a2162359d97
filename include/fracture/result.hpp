#pragma once
// Error values for everything that can fail on bad input. Nothing in fracture throws
// through an engine's step: functions that can fail return Result<T> (a value or an
// Error naming the problem) or Status.

#include <string>
#include <utility>
#include <variant>

namespace fracture {

/// What kind of problem an Error reports. The message says the specifics (file, counts, indices).
enum class ErrorCode {
  InvalidArgument,    ///< a parameter out of its valid range
  FileNotFound,       ///< cannot open the file
  EmptyFile,          ///< the file holds no data
  TruncatedFile,      ///< the file ends before the data it announces
  ParseError,         ///< malformed content
  UnsupportedFormat,  ///< unknown extension or format version
  NonFiniteValue,     ///< NaN or Inf in coordinates or inputs
  IndexOutOfRange,    ///< an element references a node that does not exist
  DegenerateElement,  ///< zero-volume tet or zero-area triangle
  InvertedElement,    ///< tet with negative orientation that cannot be fixed unambiguously
  OpenSurface,        ///< surface has boundary edges (holes)
  NonManifold,        ///< an edge shared by more than two faces, or inconsistent orientation
  FlatSurface,        ///< the surface encloses no volume
  TooSmall,           ///< body smaller than the mesher can resolve
  NotConverged,       ///< an iterative method did not converge
  BudgetExceeded,     ///< a configured budget stopped the computation
  InternalError,      ///< a broken invariant inside the library (a bug: please report)
};

/// Short stable name of an error code, for logs and JSON.
inline const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::FileNotFound: return "file_not_found";
    case ErrorCode::EmptyFile: return "empty_file";
    case ErrorCode::TruncatedFile: return "truncated_file";
    case ErrorCode::ParseError: return "parse_error";
    case ErrorCode::UnsupportedFormat: return "unsupported_format";
    case ErrorCode::NonFiniteValue: return "non_finite_value";
    case ErrorCode::IndexOutOfRange: return "index_out_of_range";
    case ErrorCode::DegenerateElement: return "degenerate_element";
    case ErrorCode::InvertedElement: return "inverted_element";
    case ErrorCode::OpenSurface: return "open_surface";
    case ErrorCode::NonManifold: return "non_manifold";
    case ErrorCode::FlatSurface: return "flat_surface";
    case ErrorCode::TooSmall: return "too_small";
    case ErrorCode::NotConverged: return "not_converged";
    case ErrorCode::BudgetExceeded: return "budget_exceeded";
    case ErrorCode::InternalError: return "internal_error";
  }
  return "unknown";
}

/// A condition that makes results less accurate, though not wrong enough to refuse them.
enum class WarningCode {
  VolumetricLocking,  ///< Poisson's ratio close to 0.5: linear tets lock (fem/volumetric_locking.hpp)
};

inline const char* to_string(WarningCode code) {
  switch (code) {
    case WarningCode::VolumetricLocking: return "volumetric_locking";
  }
  return "unknown";
}

/// A warning: a code for programs and a message for people.
struct Warning {
  WarningCode code = WarningCode::VolumetricLocking;
  std::string message;
};

/// A failure: a code for programs and a message for people.
struct Error {
  ErrorCode code = ErrorCode::InternalError;
  std::string message;
};

/// A value of type T, or the Error that prevented computing it.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}  // NOLINT: implicit by design
  Result(ErrorCode code, std::string message) : state_(Error{code, std::move(message)}) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  /// The value; only valid when ok().
  T& value() & { return std::get<0>(state_); }
  const T& value() const& { return std::get<0>(state_); }
  T&& value() && { return std::get<0>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  /// The error; only valid when !ok().
  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

/// Success, or the Error that stopped an operation with no value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design
  Status(ErrorCode code, std::string message) : error_{code, std::move(message)}, ok_(false) {}
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace fracture
