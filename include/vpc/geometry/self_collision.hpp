/// @file
/// @brief The link pairs of one arm that are never checked for self-collision, computed from the
/// model as a robot setup assistant computes an SRDF's `disable_collisions` list: adjacent links,
/// and links whose capsules are within the clearance at every sampled configuration or at none.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// How disabled_self_pairs() samples the arm's configurations.
struct SelfCollisionSampling {
  int samples = 2000;  ///< configurations drawn uniformly inside the joint limits, >= 1.
  unsigned seed = 1;   ///< seed of the draw (the list is the same for the same model and seed).
  /// Range of a continuous joint (no limits), drawn in [-this, this], rad.
  double continuous_range = kPi;
};

/// @brief The URDF link pairs of one arm that the self-collision rows leave out.
///
/// Only the links that carry fitted capsules (LinkSegment::start_joint < 0) take part: the
/// paper's segments have no volume to collide. A pair is disabled as
/// - "Adjacent": the parent and child links of one of the chain's joints, or two links on one body;
/// - "Always": its capsules are closer than `clearance` at every sampled configuration (they
///   overlap where the joint between them sits: no motion can separate them);
/// - "Never": they are at least `clearance` apart at every sample (no reachable configuration
///   brings them together, as far as the samples show).
/// The pairs left are those that meet at some samples and not at others: they get rows.
/// @param[in] model      the arm.
/// @param[in] links      its capsules (built for `model`).
/// @param[in] clearance  the self-collision clearance, metres (VpcOptions::self_d_min), >= 0.
/// @param[in] sampling   how many configurations, and the seed.
/// @return the disabled pairs, link1 < link2 by name, sorted, each with its reason.
/// @throws vpc::InvalidArgument for a geometry of another arm, a bad clearance or sampling.
VPC_INLINE std::vector<DisabledPair> disabled_self_pairs(
    const ArmModel<double>& model,
    const LinkGeometry<double>& links,
    double clearance,
    const SelfCollisionSampling& sampling = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/self_collision.hxx>
#endif
