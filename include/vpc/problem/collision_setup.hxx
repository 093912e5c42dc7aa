/// @file
/// @brief The definitions of <vpc/problem/collision_setup.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/collision_setup.hpp>

namespace vpc::detail {

VPC_INLINE DistanceSetOptions
distance_set_options(const VpcOptions& o, const std::vector<std::vector<DisabledPair>>& self) {
  DistanceSetOptions d;
  d.inter_arm = o.arm_distances;
  d.obstacles = o.obstacle_distances;
  d.self_collision = o.self_collision && o.collision_model != CollisionModel::PaperSegments;
  d.link_radius = o.link_radius;
  d.d_min = o.d_min;
  d.self_d_min = o.self_d_min;
  d.exact_shapes = o.collision_model == CollisionModel::Mixed;
  d.rules = o.clearances;
  d.self_disabled = self;
  return d;
}

}  // namespace vpc::detail
