/// @file
/// @brief The targets of the paper's simulations: four points of a planar square, centred on the
/// camera's optical axis at depth z* in front of the camera at its desired pose, parallel to the
/// image plane (the paper does not give its targets; section 5 says only "four points").
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// A target and what the camera sees of it at the desired pose.
struct SquareTarget {
  std::vector<Vec3> base_points;  ///< the four corners in F_b.
  VecX s_star;                    ///< desired features (8 values), the corners seen at the goal.
  VecX z_star;                    ///< desired depths (4 values), all equal to the distance.
};

/// @brief Square of side `side` at distance `depth` along the optical axis of the camera pose
/// base_T_camera, parallel to its image plane. Corners in the camera frame are
/// (±side/2, ±side/2, depth), ordered (-,-), (+,-), (+,+), (-,+).
/// @throws vpc::InvalidArgument if side or depth is not finite and positive, or base_T_camera is
///         not finite.
VPC_INLINE SquareTarget square_target(const Pose& base_T_camera, double depth, double side);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/simulation/square_target.hxx>
#endif
