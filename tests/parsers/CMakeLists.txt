vpc_add_tests(test_mesh_file.cpp test_srdf.cpp test_urdf_collision.cpp)
