/// @file
/// @brief Central finite differences, to check the library's analytic derivatives.
#pragma once

#include <Eigen/Core>

namespace vpc::test {

/// Jacobian of f: R^n -> R^m at x by central differences with step h (per coordinate).
/// `f` takes an Eigen::VectorXd and returns an Eigen::VectorXd.
template <typename F>
Eigen::MatrixXd numerical_jacobian(F&& f, const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp(i) = x(i) + h;
    xm(i) = x(i) - h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
    xp(i) = x(i);
    xm(i) = x(i);
  }
  return J;
}

}  // namespace vpc::test
