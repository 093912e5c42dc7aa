/// @file
/// @brief The controller's own check of a point against every row (internal): NLopt may report
/// success at an infeasible point, so no point becomes a command without it.
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/types.hpp>

namespace vpc::detail {

/// Whether a point meets every row (terminal rows aside), and its cost (inf if not finite).
struct Verdict {
  bool feasible = false;
  double cost = std::numeric_limits<double>::infinity();
};

/// @brief The verdict on x: every row but the terminal ones within `tol` (natural units). A
/// point whose rows cannot be evaluated is not feasible. Never throws.
inline Verdict judge(VpcProblem& p, const Eigen::Ref<const VecX>& x, double tol) {
  Verdict v;
  try {
    const Violation viol = p.max_violation(x, false);
    const double cost = p.evaluate(x, false).cost;
    v.feasible = viol.value <= tol;
    if (std::isfinite(viol.value) && std::isfinite(cost)) v.cost = cost;
  } catch (const std::exception&) {
  }
  return v;
}

/// A point's largest violation with its row (terminal rows aside), and the largest terminal row
/// (0 while the terminal rows are off).
struct Recheck {
  Violation violation;
  double terminal = 0.0;
};

/// @brief Every row at x; an infinite violation where the rows cannot be evaluated. Never throws.
inline Recheck recheck(VpcProblem& p, const Eigen::Ref<const VecX>& x) {
  Recheck c;
  try {
    c.violation = p.max_violation(x, false);
    if (!p.options().terminal || !p.terminal_active()) return c;
    const Evaluation& e = p.evaluate(x, false);
    for (Index r = 0; r < p.rows(); ++r) {
      if (p.row(r).kind == RowKind::Terminal) c.terminal = std::max(c.terminal, e.c(r));
    }
  } catch (const std::exception&) {
    c.violation = {std::numeric_limits<double>::infinity(), Violation::kNone};
    c.terminal = 0.0;
  }
  return c;
}

}  // namespace vpc::detail
