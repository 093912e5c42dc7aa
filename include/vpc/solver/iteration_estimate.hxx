/// @file
/// @brief The definitions of <vpc/solver/iteration_estimate.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/solver/iteration_estimate.hpp>

namespace vpc::detail {

VPC_INLINE void IterationEstimate::measure(double seconds, unsigned rows) {
  window_[next_] = {seconds, rows};
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
  assumed_s_ = 0.0;
}

VPC_INLINE void IterationEstimate::assume(double seconds, unsigned rows) {
  if (known() || !(seconds > 0)) return;
  assumed_s_ = seconds;
  assumed_rows_ = rows;
}

VPC_INLINE double IterationEstimate::median(unsigned rows) const {
  std::array<double, kWindow> v{};
  for (std::size_t i = 0; i < count_; ++i) {
    v[i] = scaled(window_[i].seconds, window_[i].rows, rows);
  }
  const std::size_t mid = (count_ - 1) / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid),
                   v.begin() + static_cast<std::ptrdiff_t>(count_));
  return v[mid];
}

}  // namespace vpc::detail
