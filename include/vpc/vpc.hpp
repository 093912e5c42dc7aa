/// @file
/// @brief Umbrella header: includes every public header of vpc.
#pragma once

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/kinematics/urdf_chain.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/simulation/simulator.hpp>
