/// @file
/// @brief The camera's axes at the tip of a chain: whether the tip link is named as an optical
/// frame, and the fixed rotation that makes an x-forward camera link an optical frame.
#pragma once

#include <string>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/parsers/urdf.hpp>

namespace vpc {

/// True if `link` is named as an optical frame: it ends in "optical_frame" or "_optical".
VPC_INLINE bool is_optical_frame_name(const std::string& link);

/// The optical frame of an x-forward, z-up camera link: tip_T_optical = rpy(-pi/2, 0, -pi/2), i.e.
/// the optical z, x, y axes are the tip's x, -y, -z axes (written exactly).
VPC_INLINE Pose xforward_T_optical();

/// @brief Makes the chain's tip the camera's optical frame, as `axes` states its convention.
/// ArmModel::from_urdf_file() and from_urdf_string() call it; call it yourself before ArmModel's
/// constructor for a chain read with parse_urdf_chain_*().
/// @return the chain, with last_T_tip followed by xforward_T_optical() for CameraAxes::XForward,
///         unchanged otherwise.
/// @throws vpc::ModelError for CameraAxes::Auto when the tip is not named as an optical frame
///         (is_optical_frame_name()), naming the tip link and what to do.
VPC_INLINE ChainDescription apply_camera_axes(ChainDescription chain, CameraAxes axes);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/kinematics/camera_axes.hxx>
#endif
