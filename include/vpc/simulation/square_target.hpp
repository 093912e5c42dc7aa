/// @file
/// @brief The targets of the paper's simulations: four points of a planar square, centred on the
/// camera's optical axis at depth z* in front of the camera at its desired pose, parallel to the
/// image plane (the paper does not give its targets; section 5 says only "four points").
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <vpc/camera/pinhole_camera.hpp>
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
inline SquareTarget square_target(const Pose& base_T_camera, double depth, double side) {
  VPC_CHECK(std::isfinite(depth) && depth > 0, "square_target",
            "depth = " + detail::to_text(depth) +
                "; expected a finite distance > 0 m (the target must be in front of the camera)");
  VPC_CHECK(std::isfinite(side) && side > 0, "square_target",
            "side = " + detail::to_text(side) + "; expected a finite length > 0 m");
  VPC_CHECK_FINITE(base_T_camera.matrix(), "square_target", "base_T_camera",
                   "a finite camera pose (forward kinematics at a finite configuration)");
  SquareTarget t;
  t.s_star.resize(8);
  t.z_star = VecX::Constant(4, depth);
  const double h = side / 2;
  const double corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int i = 0; i < 4; ++i) {
    const Vec3 cam_p(corners[i][0], corners[i][1], depth);
    t.base_points.push_back(base_T_camera * cam_p);
    t.s_star.segment<2>(2 * i) = project_or_throw(cam_p);
  }
  return t;
}

}  // namespace vpc
