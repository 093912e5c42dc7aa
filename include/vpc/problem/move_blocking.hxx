/// @file
/// @brief The definitions of <vpc/problem/move_blocking.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/move_blocking.hpp>

namespace vpc {

VPC_INLINE MoveBlocking::MoveBlocking(Index horizon, Index control_horizon)
    : np_(horizon), nc_(control_horizon) {
  VPC_CHECK(np_ >= 1 && nc_ >= 1 && nc_ <= np_, "MoveBlocking",
            "control horizon " + std::to_string(nc_) + " and horizon " + std::to_string(np_) +
                "; expected 1 <= control horizon <= horizon");
}

VPC_INLINE void MoveBlocking::expand(const Eigen::Ref<const VecX>& free,
                                     Index dof,
                                     Eigen::Ref<VecX> applied) const {
  for (Index j = 0; j < np_; ++j) {
    applied.segment(j * dof, dof) = free.segment(block_of(j) * dof, dof);
  }
}

VPC_INLINE void MoveBlocking::compress_columns(const Eigen::Ref<const MatX>& J_applied,
                                               Index dof,
                                               Eigen::Ref<MatX> J_free) const {
  J_free.leftCols((nc_ - 1) * dof) = J_applied.leftCols((nc_ - 1) * dof);
  auto last = J_free.middleCols((nc_ - 1) * dof, dof);
  last = J_applied.middleCols((nc_ - 1) * dof, dof);
  for (Index j = nc_; j < np_; ++j) last += J_applied.middleCols(j * dof, dof);
}

VPC_INLINE void MoveBlocking::shift(const Eigen::Ref<const VecX>& free,
                                    Index dof,
                                    Eigen::Ref<VecX> shifted) const {
  for (Index b = 0; b < nc_; ++b) {
    shifted.segment(b * dof, dof) = free.segment(block_of(b + 1) * dof, dof);
  }
}

}  // namespace vpc
