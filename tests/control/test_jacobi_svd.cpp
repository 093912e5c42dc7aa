// The small one-sided Jacobi SVD behind ResolvedRate (core/jacobi_svd.hpp): its pseudo-inverse
// solve meets the four Penrose conditions and equals Eigen's JacobiSVD solve, for full-rank,
// rank-deficient (the 8 x 7 image Jacobian of 4 points and a 7-joint arm has rank 6), wide and
// tall matrices; the threshold drops the directions below it.
#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <vpc/core/jacobi_svd.hpp>

#include "support/random.hpp"

namespace {

using vpc::Index;
using vpc::MatX;
using vpc::VecX;

// A random rows x cols matrix of the given rank: a product of random factors.
MatX svd_random_of_rank(vpc::test::Random& rng, Index rows, Index cols, Index rank) {
  MatX left(rows, rank), right(rank, cols);
  for (Index i = 0; i < left.size(); ++i) left.data()[i] = rng.uniform(-1.0, 1.0);
  for (Index i = 0; i < right.size(); ++i) right.data()[i] = rng.uniform(-1.0, 1.0);
  return left * right;
}

// A^+ column by column from the solve.
MatX svd_pseudo_inverse(const vpc::detail::SmallJacobiSvd& svd, Index rows, double threshold) {
  MatX P(svd.singular_values().size(), rows);
  VecX x;
  for (Index k = 0; k < rows; ++k) {
    svd.solve(VecX::Unit(rows, k), threshold, x);
    P.col(k) = x;
  }
  return P;
}

struct SvdShape {
  Index rows, cols, rank;
};

TEST(SmallJacobiSvd, ItsSolveIsThePseudoInverseOfFullAndDeficientRankMatrices) {
  vpc::test::Random rng;
  const SvdShape shapes[] = {{8, 7, 6}, {8, 7, 7}, {2, 7, 2}, {4, 7, 3}, {12, 7, 6}, {6, 3, 3}};
  for (const SvdShape& sh : shapes) {
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE(::testing::Message()
                   << sh.rows << " x " << sh.cols << ", rank " << sh.rank << ", trial " << trial);
      const MatX A = svd_random_of_rank(rng, sh.rows, sh.cols, sh.rank);
      vpc::detail::SmallJacobiSvd svd(sh.rows, sh.cols);
      const int sweeps = svd.compute(A);
      EXPECT_LT(sweeps, vpc::detail::SmallJacobiSvd::kMaxSweeps);
      const MatX P = svd_pseudo_inverse(svd, sh.rows, 1e-9);
      const double tol = 1e-10 * (1.0 + P.norm()) * (1.0 + A.norm());
      // The Penrose conditions: A P A = A, P A P = P, A P and P A symmetric.
      EXPECT_LT((A * P * A - A).norm(), tol);
      EXPECT_LT((P * A * P - P).norm(), tol * (1.0 + P.norm()));
      EXPECT_LT((A * P - (A * P).transpose()).norm(), tol);
      EXPECT_LT((P * A - (P * A).transpose()).norm(), tol);
      // The same solve as Eigen's SVD with the same threshold.
      Eigen::JacobiSVD<MatX> eigen_svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
      eigen_svd.setThreshold(1e-9);
      const VecX b = rng.vector(sh.rows, -1.0, 1.0);
      VecX x;
      svd.solve(b, 1e-9, x);
      EXPECT_LT((x - eigen_svd.solve(b)).norm(), tol * (1.0 + b.norm()));
      // Its singular values, sorted, are Eigen's.
      VecX sigma = svd.singular_values();
      std::sort(sigma.data(), sigma.data() + sigma.size(), std::greater<double>());
      const Index n = std::min(sh.rows, sh.cols);
      EXPECT_LT((sigma.head(n) - eigen_svd.singularValues()).norm(), 1e-10 * (1.0 + A.norm()));
    }
  }
}

TEST(SmallJacobiSvd, TheThresholdDropsTheDirectionsBelowIt) {
  // diag(1, 1e-6) in a rotated basis: with a threshold of 1e-3 only the first direction counts.
  const double c = std::cos(0.3), s = std::sin(0.3);
  MatX R(2, 2);
  R << c, -s, s, c;
  const MatX A = R * (VecX(2) << 1.0, 1e-6).finished().asDiagonal() * R.transpose();
  vpc::detail::SmallJacobiSvd svd(2, 2);
  svd.compute(A);
  VecX x;
  const VecX b = R.col(1);  // along the small direction
  svd.solve(b, 1e-3, x);
  EXPECT_LT(x.norm(), 1e-12);
  svd.solve(b, 1e-9, x);
  EXPECT_NEAR(x.norm(), 1e6, 1e-3);
}

TEST(SmallJacobiSvd, TheZeroMatrixAndNoComputeGiveTheZeroSolution) {
  vpc::detail::SmallJacobiSvd svd(3, 4);
  VecX x;
  svd.solve(VecX::Ones(3), 1e-9, x);
  EXPECT_EQ(x, VecX::Zero(4));
  svd.compute(MatX::Zero(3, 4));
  svd.solve(VecX::Ones(3), 1e-9, x);
  EXPECT_EQ(x, VecX::Zero(4));
}

}  // namespace
