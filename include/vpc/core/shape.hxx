/// @file
/// @brief The definitions of <vpc/core/shape.hpp>, which includes this file unless VPC_COMPILED is
/// defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/core/shape.hpp>

namespace vpc {

VPC_INLINE const char* to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box:
      return "box";
    case ShapeKind::Cylinder:
      return "cylinder";
    case ShapeKind::Sphere:
      return "sphere";
    case ShapeKind::Mesh:
      return "mesh";
  }
  return "unknown";
}

}  // namespace vpc
