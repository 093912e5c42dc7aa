/// @file
/// @brief The definitions of <vpc/simulation/square_target.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/simulation/square_target.hpp>

namespace vpc {

VPC_INLINE SquareTarget square_target(const Pose& base_T_camera, double depth, double side) {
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
