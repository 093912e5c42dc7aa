/// @file
/// @brief The definitions of <vpc/perception/measurement_check.hpp>, which includes this file
/// unless VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/perception/measurement_check.hpp>

namespace vpc::detail {

VPC_INLINE Index first_non_finite(const VecX& v) {
  for (Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i))) return i;
  }
  return -1;
}

}  // namespace vpc::detail
