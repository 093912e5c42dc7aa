/// @file
/// @brief The controller's own check of a point against every row (internal): NLopt may report
/// success at an infeasible point, so no point becomes a command without it.
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>

namespace vpc::detail {

/// Whether a point meets every row (terminal rows aside), and its cost (inf if not finite).
struct Verdict {
  bool feasible = false;
  double cost = std::numeric_limits<double>::infinity();
};

/// @brief The verdict on x: every row but the terminal ones within `tol` (natural units). A
/// point whose rows cannot be evaluated is not feasible. Never throws.
VPC_INLINE Verdict judge(VpcProblem& p, const Eigen::Ref<const VecX>& x, double tol);

/// A point's largest violation with its row (terminal rows aside), and the largest terminal row
/// (0 while the terminal rows are off).
struct Recheck {
  Violation violation;
  double terminal = 0.0;
};

/// @brief Every row at x; an infinite violation where the rows cannot be evaluated. Never throws.
VPC_INLINE Recheck recheck(VpcProblem& p, const Eigen::Ref<const VecX>& x);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/solver/recheck.hxx>
#endif
