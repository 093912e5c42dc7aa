vpc_add_tests(test_simulator.cpp)
