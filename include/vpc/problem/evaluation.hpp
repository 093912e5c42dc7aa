/// @file
/// @brief What VpcProblem computes at one point: the cost, the rows and their gradients
/// (Evaluation), and the largest violation there (Violation).
#pragma once

#include <vpc/core/types.hpp>

namespace vpc {

/// The problem's values at one point x (VpcProblem::evaluate()).
struct Evaluation {
  bool valid = true;       ///< every prediction defined (no target point behind its camera).
  double cost = 0.0;       ///< J(x), eq. (11) with the optional terms.
  VecX arm_cost;           ///< each arm's share of `cost` (it depends on that arm's inputs only).
  VecX cost_gradient;      ///< dJ/dx (with gradients).
  VecX c;                  ///< every row c(x) in natural units (rad, normalised image units, m).
  MatX J;                  ///< dc/dx, rows() x variables() (with gradients).
  bool gradients = false;  ///< cost_gradient and J belong to this point.
};

/// A largest violation and where it is (VpcProblem::max_violation()).
struct Violation {
  static constexpr Index kNone = -2;        ///< nothing violated.
  static constexpr Index kBox = -1;         ///< a velocity bound of eq. (13).
  static constexpr Index kPrediction = -3;  ///< a predicted target point behind its camera.
  double value = 0.0;                       ///< natural units; inf for kPrediction.
  Index row = kNone;                        ///< a row, or kNone, kBox, kPrediction.
};

}  // namespace vpc
