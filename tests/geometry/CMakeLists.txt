vpc_add_tests(test_segment_distance.cpp test_fcl_distance.cpp test_obstacle_distance.cpp
              test_link_geometry.cpp test_collision.cpp test_collision_capsules.cpp
              test_self_collision.cpp test_shape_points.cpp test_capsule_fit.cpp
              test_convex_hull.cpp test_mesh_containment.cpp test_polytope_penetration.cpp
              test_fcl_shapes.cpp test_fcl_shape_distance.cpp test_collision_mixed.cpp)
