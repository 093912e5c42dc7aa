/// @file
/// @brief Every definition of vpc, for the one translation unit of a program that compiles them
/// when the program defines VPC_COMPILED (vpc/core/compiled.hpp):
///
///     // vpc_compiled.cpp, compiled with -DVPC_COMPILED like the rest of the program
///     #include <vpc/compiled.hxx>
///
/// Without VPC_COMPILED every header includes its own definitions and this file is not needed.
#pragma once

#ifndef VPC_COMPILED
#error "vpc/compiled.hxx is for a program built with VPC_COMPILED (see vpc/core/compiled.hpp)"
#endif

#include <vpc/camera/pinhole_camera.hxx>
#include <vpc/constraints/collision.hxx>
#include <vpc/constraints/exact_rows.hxx>
#include <vpc/constraints/pair_rules.hxx>
#include <vpc/control/collision_setup.hxx>
#include <vpc/control/constraint_rows.hxx>
#include <vpc/control/controller_options.hxx>
#include <vpc/control/ibvs_controller.hxx>
#include <vpc/control/move_blocking.hxx>
#include <vpc/control/nlopt_solver.hxx>
#include <vpc/control/resolved_rate.hxx>
#include <vpc/control/solver_types.hxx>
#include <vpc/control/step_clock.hxx>
#include <vpc/control/step_result.hxx>
#include <vpc/control/vpc_controller.hxx>
#include <vpc/control/vpc_options.hxx>
#include <vpc/control/vpc_problem.hxx>
#include <vpc/core/error.hxx>
#include <vpc/core/shape.hxx>
#include <vpc/detail/admissible.hxx>
#include <vpc/detail/cold_start.hxx>
#include <vpc/detail/collada_check.hxx>
#include <vpc/detail/file_read.hxx>
#include <vpc/detail/iteration_estimate.hxx>
#include <vpc/detail/jacobi_svd.hxx>
#include <vpc/detail/latency.hxx>
#include <vpc/detail/measurement_check.hxx>
#include <vpc/detail/mesh_weld.hxx>
#include <vpc/detail/preconditioner.hxx>
#include <vpc/detail/problem_arm.hxx>
#include <vpc/detail/recheck.hxx>
#include <vpc/detail/solver_view.hxx>
#include <vpc/detail/stall_watch.hxx>
#include <vpc/detail/step_solver.hxx>
#include <vpc/detail/vision_faults.hxx>
#include <vpc/detail/working_set.hxx>
#include <vpc/geometry/capsule_fit.hxx>
#include <vpc/geometry/convex_hull.hxx>
#include <vpc/geometry/convex_pieces.hxx>
#include <vpc/geometry/fcl_distance.hxx>
#include <vpc/geometry/fcl_shape_distance.hxx>
#include <vpc/geometry/fcl_shapes.hxx>
#include <vpc/geometry/link_capsules.hxx>
#include <vpc/geometry/mesh_containment.hxx>
#include <vpc/geometry/obstacle.hxx>
#include <vpc/geometry/polytope_penetration.hxx>
#include <vpc/geometry/self_collision.hxx>
#include <vpc/geometry/shape_points.hxx>
#include <vpc/kinematics/pr2_convention.hxx>
#include <vpc/kinematics/urdf_chain.hxx>
#include <vpc/parsers/mesh_file.hxx>
#include <vpc/parsers/srdf.hxx>
#include <vpc/parsers/urdf_collision.hxx>
#include <vpc/prediction/feature_predictor.hxx>
#include <vpc/simulation/closed_loop.hxx>
#include <vpc/simulation/fault_injection.hxx>
#include <vpc/simulation/shape_truth.hxx>
#include <vpc/simulation/simulator.hxx>
#include <vpc/simulation/square_target.hxx>
