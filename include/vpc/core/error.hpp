/// @file
/// @brief The exception hierarchy and the checking macros of the library.
///
/// Policy: construction and configuration errors throw a class derived from vpc::Error; the control
/// cycle (controller step, solver) never throws for an expected outcome and returns a status
/// instead. Every message starts with "[vpc] <where>: ", and size errors read "expected N, got M".
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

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
inline std::string format_message(const char* where, const std::string& message) {
  std::ostringstream os;
  os << "[vpc] " << where << ": " << message;
  return os.str();
}

/// Throws `Exception` with a formatted message. Kept out of line so that the checks stay cheap.
template <typename Exception = InvalidArgument>
[[noreturn]] __attribute__((noinline, cold)) void raise(const char* where,
                                                        const std::string& message) {
  throw Exception(format_message(where, message));
}

/// "expected N, got M" for size checks.
inline std::string size_message(const char* what, long expected, long got) {
  std::ostringstream os;
  os << what << ": expected size " << expected << ", got " << got;
  return os.str();
}

}  // namespace detail
}  // namespace vpc

/// Always-on check that throws vpc::InvalidArgument with `msg` (a std::string expression) when
/// `cond` is false. `where` names the public function.
#define VPC_CHECK(cond, where, msg)                    \
  do {                                                 \
    if (!(cond)) ::vpc::detail::raise((where), (msg)); \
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
