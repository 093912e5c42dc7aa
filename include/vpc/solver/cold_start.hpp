/// @file
/// @brief The resolved-rate cold start (internal, ColdStart::ResolvedRate): the start of the
/// arms without a usable plan.
#pragma once

#include <algorithm>
#include <exception>
#include <memory>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/prediction/resolved_rate.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/solver/admissible.hpp>
#include <vpc/solver/recheck.hpp>

namespace vpc::detail {

/// @brief The cold arms' part of x (cold[k] != 0) from the resolved rate: per arm the IBVS rate
/// that would remove the image error over the horizon, cut to the first input's bound, each
/// joint kept inside its limits to the end of the horizon, held by every free input; q, s, z
/// are the state the problem was set to. Kept only where the whole start (in `candidate`, work
/// space) meets every row to `tol` (terminal rows aside): one evaluation without gradients and
/// one small SVD per arm. Returns the number of arms started from it (0: x unchanged, also where
/// a degenerate state has no resolved rate).
VPC_INLINE long resolved_rate_start(VpcProblem& p,
                                    const std::vector<std::unique_ptr<ResolvedRate>>& rates,
                                    const std::vector<VecX>& q,
                                    const std::vector<VecX>& s,
                                    const std::vector<VecX>& z,
                                    const std::vector<char>& cold,
                                    double tol,
                                    VecX& candidate,
                                    VecX& x);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/solver/cold_start.hxx>
#endif
