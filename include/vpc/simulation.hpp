/// @file
/// @brief Umbrella header of the simulation layer: the arms' simulator (vpc::Simulator), its
/// targets, the closed loop (vpc::run_closed_loop), the fault injector and the ground truth on
/// the robot's collision shapes (vpc::ShapeTruth). A controller on a real robot needs none of it;
/// <vpc/vpc.hpp> is the library's.
#pragma once

#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/closed_loop_types.hpp>
#include <vpc/simulation/fault_injection.hpp>
#include <vpc/simulation/shape_truth.hpp>
#include <vpc/simulation/simulator.hpp>
#include <vpc/simulation/square_target.hpp>
