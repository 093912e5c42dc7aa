/// @file
/// @brief The capsules the distance rows keep apart, built from an arm's model: the paper's
/// segments, or capsules fitted to enclose the URDF's collision shapes of each link.
#pragma once

#include <cmath>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/capsule_fit.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/shape_points.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// Capsules per link at most, by default (link_capsules()).
inline constexpr int kMaxCapsulesPerLink = 2;

/// @brief The capsules of `model` that the distance rows keep apart.
/// @param[in] model         the arm, with its links' collision shapes (ChainDescription::links).
/// @param[in] kind          CollisionModel::PaperSegments: the paper's segments; Capsules: per
///                          URDF link with `<collision>` shapes, capsules whose union encloses
///                          them all (geometry/capsule_fit.hpp), in its body frame; the bodies
///                          none of whose links has a shape keep their paper segments.
/// @param[in] paper_radius  radius of the paper's segments, metres (finite, >= 0).
/// @param[in] max_capsules  capsules per link at most (fit_capsules(): a link gets another only
///                          where it encloses a quarter less volume), >= 1.
/// @throws vpc::InvalidArgument for a bad radius or shape.
VPC_INLINE LinkGeometry<double> link_capsules(const ArmModel<double>& model,
                                              CollisionModel kind,
                                              double paper_radius,
                                              int max_capsules = kMaxCapsulesPerLink);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/link_capsules.hxx>
#endif
