vpc_add_tests(test_nlopt_solver.cpp test_vpc_problem.cpp test_vpc_controller.cpp
              test_controller_faults.cpp test_solver_view.cpp)
