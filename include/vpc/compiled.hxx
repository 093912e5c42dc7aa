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
#include <vpc/control/controller_options.hxx>
#include <vpc/control/ibvs_controller.hxx>
#include <vpc/control/stall_watch.hxx>
#include <vpc/control/vpc_controller.hxx>
#include <vpc/core/error.hxx>
#include <vpc/core/jacobi_svd.hxx>
#include <vpc/core/shape.hxx>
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
#include <vpc/kinematics/camera_axes.hxx>
#include <vpc/kinematics/pr2_convention.hxx>
#include <vpc/parsers/collada_check.hxx>
#include <vpc/parsers/file_read.hxx>
#include <vpc/parsers/mesh_file.hxx>
#include <vpc/parsers/mesh_weld.hxx>
#include <vpc/parsers/srdf.hxx>
#include <vpc/parsers/urdf.hxx>
#include <vpc/parsers/urdf_collision.hxx>
#include <vpc/perception/latency.hxx>
#include <vpc/perception/measurement_check.hxx>
#include <vpc/perception/tracker.hxx>
#include <vpc/perception/vision_faults.hxx>
#include <vpc/prediction/feature_predictor.hxx>
#include <vpc/prediction/resolved_rate.hxx>
#include <vpc/problem/collision_setup.hxx>
#include <vpc/problem/constraint_rows.hxx>
#include <vpc/problem/move_blocking.hxx>
#include <vpc/problem/problem_arm.hxx>
#include <vpc/problem/vpc_options.hxx>
#include <vpc/problem/vpc_problem.hxx>
#include <vpc/simulation/closed_loop.hxx>
#include <vpc/simulation/fault_injection.hxx>
#include <vpc/simulation/shape_truth.hxx>
#include <vpc/simulation/simulator.hxx>
#include <vpc/simulation/square_target.hxx>
#include <vpc/solver/admissible.hxx>
#include <vpc/solver/cold_start.hxx>
#include <vpc/solver/iteration_estimate.hxx>
#include <vpc/solver/nlopt_solver.hxx>
#include <vpc/solver/preconditioner.hxx>
#include <vpc/solver/recheck.hxx>
#include <vpc/solver/solver_types.hxx>
#include <vpc/solver/solver_view.hxx>
#include <vpc/solver/step_clock.hxx>
#include <vpc/solver/step_result.hxx>
#include <vpc/solver/step_solver.hxx>
#include <vpc/solver/working_set.hxx>
