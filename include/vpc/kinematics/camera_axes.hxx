/// @file
/// @brief The definitions of <vpc/kinematics/camera_axes.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/kinematics/camera_axes.hpp>

namespace vpc {

VPC_INLINE bool is_optical_frame_name(const std::string& link) {
  const auto ends_with = [&](const std::string& suffix) {
    return link.size() >= suffix.size() &&
           link.compare(link.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with("optical_frame") || ends_with("_optical");
}

VPC_INLINE Pose xforward_T_optical() {
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

VPC_INLINE ChainDescription apply_camera_axes(ChainDescription chain, CameraAxes axes) {
  if (axes == CameraAxes::XForward) {
    chain.last_T_tip = chain.last_T_tip * xforward_T_optical();
  } else if (axes == CameraAxes::Auto && !is_optical_frame_name(chain.tip_link)) {
    detail::raise<ModelError>(
        "apply_camera_axes",
        detail::where_in(chain.source) + ": tip link '" + chain.tip_link +
            "' is not named as an optical frame; expected the camera's optical frame (z forward, "
            "x right, y down; a name ending in 'optical_frame' or '_optical', ROS REP 103) as the "
            "tip, or its convention stated: UrdfOptions::camera_axes = CameraAxes::Optical (its z "
            "axis is the optical axis) or CameraAxes::XForward (its x axis looks forward, z up)");
  }
  return chain;
}

}  // namespace vpc
