/// @file
/// @brief The exception hierarchy and the checking macros of the library.
///
/// Policy: construction and configuration errors throw a class derived from vpc::Error; the control
/// cycle (controller step, solver) never throws for an expected outcome and returns a status
/// instead. Every message starts with "[vpc] <where>: ", names the faulty value and its expected
/// range, e.g. "z0[2] = -0.1; expected a finite depth > 0 m (the point must be in front of the
/// camera)", and size errors read "expected size N, got M".
///
/// Hot paths (forward kinematics, Jacobians, distances, the predictors' inner loops) check sizes
/// and indices only, which is O(1); scanning their inputs for NaN is left to the callers that
/// receive data from outside (FeaturePredictor::predict(), Simulator, the controller).
#pragma once

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

#include <vpc/core/compiled.hpp>

namespace vpc {

/// Base of every exception thrown by the library.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A function received an argument outside its documented domain (size, sign, finiteness).
class InvalidArgument : public Error {
 public:
  explicit InvalidArgument(const std::string& what) : Error(what) {}
};

/// A robot model could not be built: unreadable file, XML that does not parse, missing link, ...
class ModelError : public Error {
 public:
  explicit ModelError(const std::string& what) : Error(what) {}
};

/// A geometric operation has no defined result for its input (a point at or behind the camera).
class GeometryError : public Error {
 public:
  explicit GeometryError(const std::string& what) : Error(what) {}
};

namespace detail {

/// Builds "[vpc] where: message".
VPC_INLINE std::string format_message(const char* where, const std::string& message);

/// Throws `Exception` with a formatted message. Kept out of line so that the checks stay cheap.
template <typename Exception = InvalidArgument>
[[noreturn]] __attribute__((noinline, cold)) void raise(const char* where,
                                                        const std::string& message) {
  throw Exception(format_message(where, message));
}

/// "expected N, got M" for size checks.
VPC_INLINE std::string size_message(const char* what, long expected, long got);

/// A number for messages, with 8 significant digits: "-0.1", "1e-09", "nan", "inf" (std::to_string
/// would print 1e-09 as "0.000000").
VPC_INLINE std::string to_text(double value);

/// A vector for messages: "(x, y, z)". `V` is any vector with size() and operator() (Eigen).
template <typename V>
std::string vector_text(const V& v) {
  std::ostringstream os;
  os << std::setprecision(8) << "(";
  for (long i = 0; i < static_cast<long>(v.size()); ++i) {
    os << (i > 0 ? ", " : "") << static_cast<double>(v(i));
  }
  os << ")";
  return os.str();
}

/// Throws InvalidArgument "what[i] = value; expected <expected>" for the first non-finite entry
/// of `v`, an Eigen vector or matrix ("what(r, c)" for a matrix). Out of line: called only once a
/// cheap allFinite() check has failed.
template <typename V>
[[noreturn]] __attribute__((noinline, cold)) void raise_non_finite(const char* where,
                                                                   const std::string& what,
                                                                   const V& v,
                                                                   const std::string& expected) {
  const bool vector = v.cols() == 1 || v.rows() == 1;
  for (long c = 0; c < static_cast<long>(v.cols()); ++c) {
    for (long r = 0; r < static_cast<long>(v.rows()); ++r) {
      const double x = static_cast<double>(v(r, c));
      if (std::isfinite(x)) continue;
      const std::string index = vector ? "[" + std::to_string(v.cols() == 1 ? r : c) + "]"
                                       : "(" + std::to_string(r) + ", " + std::to_string(c) + ")";
      raise(where, what + index + " = " + to_text(x) + "; expected " + expected);
    }
  }
  raise(where, what + " is not finite; expected " + expected);
}

}  // namespace detail
}  // namespace vpc

/// Always-on check that throws vpc::InvalidArgument with `msg` (a std::string expression) when
/// `cond` is false. `where` names the public function.
#define VPC_CHECK(cond, where, msg)                    \
  do {                                                 \
    if (!(cond)) ::vpc::detail::raise((where), (msg)); \
  } while (false)

/// Finiteness check of an Eigen object: throws vpc::InvalidArgument "what[i] = nan; expected
/// <expected>" naming the first bad entry. `what` and `expected` are std::string expressions,
/// evaluated only on failure.
#define VPC_CHECK_FINITE(v, where, what, expected)                                           \
  do {                                                                                       \
    if (!(v).allFinite()) ::vpc::detail::raise_non_finite((where), (what), (v), (expected)); \
  } while (false)

/// Size check: throws vpc::InvalidArgument "what: expected size N, got M".
#define VPC_CHECK_SIZE(where, what, expected, got)                                           \
  do {                                                                                       \
    if (static_cast<long>(expected) != static_cast<long>(got))                               \
      ::vpc::detail::raise((where), ::vpc::detail::size_message((what), (expected), (got))); \
  } while (false)

/// Programmer-error check on hot paths; compiled out under NDEBUG like eigen_assert.
#ifdef NDEBUG
#define VPC_ASSERT(cond, msg) ((void)0)
#else
#include <cassert>
#define VPC_ASSERT(cond, msg) assert((cond) && (msg))
#endif

#ifndef VPC_COMPILED
#include <vpc/core/error.hxx>
#endif
