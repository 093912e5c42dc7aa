/// @file
/// @brief Umbrella header: includes every public header of vpc.
#pragma once

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/constraints/collision.hpp>
#include <vpc/control/nlopt_solver.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/kinematics/urdf_chain.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/simulator.hpp>
#include <vpc/simulation/square_target.hpp>
