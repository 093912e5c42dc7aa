vpc_add_test(test_simulator test_simulator.cpp)
