vpc_add_tests(test_segment_distance.cpp test_fcl_distance.cpp test_obstacle_distance.cpp
              test_link_geometry.cpp test_collision.cpp test_collision_capsules.cpp
              test_self_collision.cpp)
