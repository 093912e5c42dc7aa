/// @file
/// @brief expect_matrix_near(): element-wise comparison of Eigen objects for GoogleTest, reporting
/// the size check and the worst entry.
#pragma once

#include <cmath>
#include <sstream>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace vpc::test {

/// Passes when a and b have the same shape and |a_ij - b_ij| <= tol (1 + |b_ij|) if `relative`,
/// else |a_ij - b_ij| <= tol, for every entry.
template <typename A, typename B>
::testing::AssertionResult matrix_near(const Eigen::MatrixBase<A>& a,
                                       const Eigen::MatrixBase<B>& b,
                                       double tol,
                                       bool relative = false) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size mismatch: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  double worst = -1.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double x = static_cast<double>(a(i, j));
      const double y = static_cast<double>(b(i, j));
      double err = std::abs(x - y);
      if (relative) err /= (1.0 + std::abs(y));
      if (!(err <= tol)) {  // also catches NaN
        if (std::isnan(err) || err > worst) {
          worst = std::isnan(err) ? INFINITY : err;
          wi = i;
          wj = j;
        }
      }
    }
  }
  if (worst < 0.0) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os << "worst entry (" << wi << ", " << wj << "): " << a(wi, wj) << " vs " << b(wi, wj)
     << ", error " << worst << (relative ? " (relative)" : "") << " > tol " << tol;
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace vpc::test

#define EXPECT_MATRIX_NEAR(a, b, tol) EXPECT_TRUE(::vpc::test::matrix_near((a), (b), (tol)))
#define EXPECT_MATRIX_NEAR_REL(a, b, tol) \
  EXPECT_TRUE(::vpc::test::matrix_near((a), (b), (tol), true))
