/// @file
/// @brief The definitions of <vpc/simulation/closed_loop.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/simulation/closed_loop.hpp>

namespace vpc {

VPC_INLINE void true_distances(const DistanceSet& set,
                               const Simulator& sim,
                               double* d_arms,
                               double* d_obstacle) {
  constexpr const char* kWhere = "true_distances";
  VPC_CHECK(d_arms != nullptr && d_obstacle != nullptr, kWhere,
            "d_arms and d_obstacle must not be null; expected pointers to the two outputs");
  VPC_CHECK(set.arms() == sim.arms(), kWhere,
            "the distance set has " + std::to_string(set.arms()) + " arms and the simulator " +
                std::to_string(sim.arms()) + "; expected the same arms");
  std::vector<const ArmData<double>*> data;
  for (Index a = 0; a < sim.arms(); ++a) data.push_back(&sim.data(a));
  VecX d(set.size());
  MatX J(set.size(), set.total_dof());
  set.compute(data, sim.time(), d, J);
  *d_arms = std::numeric_limits<double>::infinity();
  *d_obstacle = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < set.size(); ++i) {
    double* target = set.pair(i).kind == DistancePairKind::ArmArm ? d_arms : d_obstacle;
    *target = std::min(*target, d(i));
  }
}

}  // namespace vpc
