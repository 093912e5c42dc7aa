/// @file
/// @brief From the problem's options to its distance set (internal): each arm's capsules and
/// the distance set's options (which pairs, clearances, exclusions, self-collision pairs).
#pragma once

#include <vector>

#include <vpc/constraints/collision.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/geometry/link_capsules.hpp>
#include <vpc/geometry/self_collision.hpp>
#include <vpc/problem/vpc_options.hpp>

namespace vpc::detail {

/// The capsules of arm `model` under the options' collision model.
inline LinkGeometry<double> arm_link_geometry(const ArmModel<double>& model, const VpcOptions& o) {
  return link_capsules(model, o.collision_model, o.link_radius);
}

/// @brief The options of the problem's distance set: the pairs VpcOptions enables, d_min and
/// self_d_min, the clearance rules and, per arm, the link pairs left out of self-collision.
VPC_INLINE DistanceSetOptions
distance_set_options(const VpcOptions& o, const std::vector<std::vector<DisabledPair>>& self);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/problem/collision_setup.hxx>
#endif
