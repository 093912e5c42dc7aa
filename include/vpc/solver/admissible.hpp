/// @file
/// @brief The projection every candidate plan goes through before it is re-checked (internal):
/// into the box of eq. (13), and its first input so that the next joint state is inside the
/// joint limits of eq. (14).
#pragma once

#include <algorithm>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_problem.hpp>

namespace vpc::detail {

/// @brief Moves x (the problem's variables) into the box of eq. (13), then moves each arm's first
/// input so that q0 + T_s u0 is inside the bounds the joint rows keep for every non-continuous
/// joint (VpcProblem::joint_row_lower(), joint_row_upper()), then into the box again (which
/// wins, so the applied velocity bound always holds); q0 is the measured state.
///
/// SLSQP meets the box (rows when preconditioned) and the joint-limit rows only to its tolerance,
/// and the applied command is the first input: this is a no-op for a point inside, and moves a
/// point the re-check would accept by at most the feasibility tolerance / T_s. Every constraint
/// is re-checked afterwards at the moved point.
VPC_INLINE void make_admissible(const VpcProblem& p, Eigen::Ref<VecX> x);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/solver/admissible.hxx>
#endif
