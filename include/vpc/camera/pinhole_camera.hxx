/// @file
/// @brief The definitions of <vpc/camera/pinhole_camera.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/camera/pinhole_camera.hpp>

namespace vpc {

VPC_INLINE const char* to_string(ProjectionStatus status) {
  switch (status) {
    case ProjectionStatus::Ok:
      return "ok";
    case ProjectionStatus::NonFiniteInput:
      return "non-finite input";
    case ProjectionStatus::BehindCamera:
      return "point at or behind the camera (z <= 0)";
    case ProjectionStatus::TooClose:
      return "point too close to the camera plane (projection overflows)";
  }
  return "unknown";
}

}  // namespace vpc
