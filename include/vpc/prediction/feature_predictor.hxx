/// @file
/// @brief The definitions of <vpc/prediction/feature_predictor.hpp>, which includes this file
/// unless VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/prediction/feature_predictor.hpp>

namespace vpc {

VPC_INLINE const char* to_string(PredictionModel model) {
  switch (model) {
    case PredictionModel::Global:
      return "Global";
    case PredictionModel::LocalEuler:
      return "LocalEuler";
    case PredictionModel::LocalRK4:
      return "LocalRK4";
  }
  return "unknown";
}

VPC_INLINE const char* to_string(DepthPolicy depth) {
  switch (depth) {
    case DepthPolicy::Real:
      return "Real";
    case DepthPolicy::Desired:
      return "Desired";
  }
  return "unknown";
}

VPC_INLINE const char* to_string(PredictionStatus status) {
  switch (status) {
    case PredictionStatus::Ok:
      return "ok";
    case PredictionStatus::PointBehindCamera:
      return "a predicted point reached z <= 0 (behind the camera) or could not be projected";
  }
  return "unknown";
}

}  // namespace vpc
