/// @file
/// @brief The constraint rows of eq. (14)-(17) over the horizon: what each row constrains, its
/// scale for the solver, and the layout of the rows in the problem.
#pragma once

#include <algorithm>
#include <vector>

#include <vpc/constraints/collision.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_options.hpp>

namespace vpc {

/// Kinds of constraint row, for labels and violation reports.
enum class RowKind { JointUpper, JointLower, ImageUpper, ImageLower, Distance, Terminal };

VPC_INLINE const char* to_string(RowKind k);

/// What a row constrains: kind, arm, horizon step (1..Np) and index (joint, feature coordinate or
/// distance pair).
struct RowInfo {
  RowKind kind;
  Index arm;     ///< the only arm whose inputs the row depends on; -1 for an arm-arm distance.
  Index step;    ///< predicted state k+step, 1..Np.
  Index index;   ///< joint, feature coordinate, or pair of the distance set.
  double scale;  ///< the row enters the solver as scale * c(x), c in natural units.
};

namespace detail {

/// @brief The rows of the problem, in the order VpcProblem evaluates them: per arm its joint
/// limits (step, joint; continuous joints have none) and image bounds (step, coordinate), then
/// the distances (step, pair), then one terminal row per arm. Each pair of bounds is upper then
/// lower. Scales: 1 for joints, 2 / (S_max - S_min) for the image, 1 / d_min for distances,
/// 1 / delta_tc for the terminal rows.
VPC_INLINE std::vector<RowInfo> constraint_rows(const std::vector<const ArmTask*>& tasks,
                                                const DistanceSet& distances,
                                                const VpcOptions& o);

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/problem/constraint_rows.hxx>
#endif
