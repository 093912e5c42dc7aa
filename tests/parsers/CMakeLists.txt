vpc_add_tests(test_mesh_file.cpp test_srdf.cpp test_urdf_collision.cpp)
vpc_add_test(dev_scn test_srdf.cpp ../control/test_vpc_problem.cpp)
