/// @file
/// @brief From the problem's options to its distance set (internal): each arm's capsules and
/// the distance set's options (which pairs, clearances, exclusions, self-collision pairs).
#pragma once

#include <vector>

#include <vpc/constraints/collision.hpp>
#include <vpc/control/vpc_options.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/geometry/link_capsules.hpp>
#include <vpc/geometry/self_collision.hpp>

namespace vpc::detail {

/// The capsules of arm `model` under the options' collision model.
inline LinkGeometry<double> arm_link_geometry(const ArmModel<double>& model, const VpcOptions& o) {
  return link_capsules(model, o.collision_model, o.link_radius);
}

/// @brief The options of the problem's distance set: the pairs VpcOptions enables, d_min and
/// self_d_min, the clearance rules and, per arm, the link pairs left out of self-collision.
inline DistanceSetOptions distance_set_options(const VpcOptions& o,
                                               const std::vector<std::vector<DisabledPair>>& self) {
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
