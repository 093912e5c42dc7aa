vpc_add_tests(test_urdf_chain.cpp test_arm_kinematics.cpp test_ur5_model.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_pr2_convention.cpp)
  vpc_add_tests(test_pr2_convention.cpp)
endif()
