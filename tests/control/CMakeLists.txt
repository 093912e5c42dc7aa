vpc_add_tests(test_nlopt_solver.cpp test_vpc_problem.cpp test_vpc_controller.cpp
              test_controller_faults.cpp test_controller_screening.cpp test_controller_separated.cpp
              test_controller_allocation.cpp test_solver_view.cpp test_working_set.cpp
              test_move_blocking.cpp test_resolved_rate.cpp test_jacobi_svd.cpp
              test_ibvs_controller.cpp test_target_motion.cpp test_vision_faults.cpp
              test_controller_in_turn.cpp test_joint_noise.cpp test_iteration_estimate.cpp
              test_controller_moves.cpp test_step_budget.cpp test_stall_escape.cpp
              test_tracker.cpp)
