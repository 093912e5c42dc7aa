/// @file
/// @brief The definitions of <vpc/core/error.hpp>, which includes this file unless VPC_COMPILED is
/// defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/core/error.hpp>

namespace vpc::detail {

VPC_INLINE std::string format_message(const char* where, const std::string& message) {
  std::ostringstream os;
  os << "[vpc] " << where << ": " << message;
  return os.str();
}

VPC_INLINE std::string size_message(const char* what, long expected, long got) {
  std::ostringstream os;
  os << what << ": expected size " << expected << ", got " << got;
  return os.str();
}

VPC_INLINE std::string to_text(double value) {
  std::ostringstream os;
  os << std::setprecision(8) << value;
  return os.str();
}

}  // namespace vpc::detail
