/// @file
/// @brief The definitions of <vpc/problem/constraint_rows.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/constraint_rows.hpp>

namespace vpc {

VPC_INLINE const char* to_string(RowKind k) {
  switch (k) {
    case RowKind::JointUpper:
      return "joint upper limit";
    case RowKind::JointLower:
      return "joint lower limit";
    case RowKind::ImageUpper:
      return "image upper bound";
    case RowKind::ImageLower:
      return "image lower bound";
    case RowKind::Distance:
      return "distance";
    case RowKind::Terminal:
      return "terminal";
  }
  return "unknown";
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE std::vector<RowInfo> constraint_rows(const std::vector<const ArmTask*>& tasks,
                                                const DistanceSet& distances,
                                                const VpcOptions& o) {
  const Index np = o.horizon;
  std::vector<RowInfo> rows;
  for (std::size_t a = 0; a < tasks.size(); ++a) {
    const ArmTask& t = *tasks[a];
    const Index ai = static_cast<Index>(a);
    if (o.joint_limits) {
      for (Index j = 0; j < np; ++j) {
        for (Index i = 0; i < t.model.dof(); ++i) {
          if (t.model.is_continuous(i)) continue;
          rows.push_back({RowKind::JointUpper, ai, j + 1, i, 1.0});
          rows.push_back({RowKind::JointLower, ai, j + 1, i, 1.0});
        }
      }
    }
    if (o.image_bounds) {
      const double range = (o.image_max - o.image_min).maxCoeff();
      for (Index j = 0; j < np; ++j) {
        for (Index f = 0; f < t.s_star.size(); ++f) {
          rows.push_back({RowKind::ImageUpper, ai, j + 1, f, 2.0 / range});
          rows.push_back({RowKind::ImageLower, ai, j + 1, f, 2.0 / range});
        }
      }
    }
  }
  const double dscale = o.d_min > 0 ? 1.0 / o.d_min : 1.0;
  for (Index j = 0; j < np; ++j) {
    for (Index p = 0; p < distances.size(); ++p) {
      const DistancePair& pair = distances.pair(p);
      const Index arm = pair.kind == DistancePairKind::ArmArm ? -1 : pair.arm_a;
      rows.push_back({RowKind::Distance, arm, j + 1, p, dscale});
    }
  }
  if (o.terminal) {
    const double tscale =
        o.terminal_tolerance > 0 ? 1.0 / std::max(o.terminal_tolerance, 1e-3) : 1.0;
    for (std::size_t a = 0; a < tasks.size(); ++a) {
      rows.push_back({RowKind::Terminal, static_cast<Index>(a), np, 0, tscale});
    }
  }
  return rows;
}

}  // namespace vpc::detail
