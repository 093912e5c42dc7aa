/// @file
/// @brief Move blocking: Nc free inputs per arm over a prediction horizon of Np steps. Input j of
/// the horizon is free input min(j, Nc - 1): the first Nc - 1 inputs are free one by one, and the
/// last free input is held to the end of the horizon (Cagienard et al., "Move blocking strategies
/// in receding horizon control", J. Process Control 2007). Nc = Np is the paper's problem.
#pragma once

#include <algorithm>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// @brief The map between an arm's Nc free inputs (the decision variables) and its Np applied
/// inputs (what the predictor integrates). Invariant: 1 <= control_horizon() <= horizon().
class MoveBlocking {
 public:
  /// @throws vpc::InvalidArgument unless 1 <= control_horizon <= horizon.
  MoveBlocking(Index horizon, Index control_horizon);

  /// Np, the applied inputs (and predicted states) of the horizon.
  Index horizon() const { return np_; }
  /// Nc, the free inputs.
  Index control_horizon() const { return nc_; }
  /// Whether some input is held (Nc < Np).
  bool blocked() const { return nc_ < np_; }

  /// The free input that input j (0 .. Np-1) of the horizon applies.
  Index block_of(Index j) const { return std::min(j, nc_ - 1); }

  /// @brief How many of the inputs 0 .. j that reach the state k+j+1 apply free input b:
  /// d Q(k+j+1) / d u_b = T_s uses(b, j) I (eq. 2).
  Index uses(Index b, Index j) const {
    if (b < nc_ - 1) return b <= j ? 1 : 0;
    return std::max<Index>(0, j - b + 1);
  }

  /// @brief The Np applied inputs of an arm of `dof` joints from its Nc free ones (step-major).
  void expand(const Eigen::Ref<const VecX>& free, Index dof, Eigen::Ref<VecX> applied) const;

  /// @brief The derivative in the free inputs of a quantity whose derivative in the applied
  /// inputs is `J_applied` (columns step-major, `dof` per step): the columns of the inputs that
  /// apply the same free input are summed (J_free = J_applied B).
  void compress_columns(const Eigen::Ref<const MatX>& J_applied,
                        Index dof,
                        Eigen::Ref<MatX> J_free) const;

  /// @brief The free inputs of the same plan one period later: free input b becomes the applied
  /// input b + 1 of `free`, so the held input stays held (the receding horizon's shift).
  void shift(const Eigen::Ref<const VecX>& free, Index dof, Eigen::Ref<VecX> shifted) const;

 private:
  Index np_, nc_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/problem/move_blocking.hxx>
#endif
