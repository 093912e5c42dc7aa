# Numbered examples, each showing one idea; every example also runs as a ctest test.
file(GLOB _vpc_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(_src ${_vpc_examples})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE vpc::compiled vpc_warnings)
  target_compile_definitions(${_name} PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
  if(VPC_BUILD_TESTS)
    # An example that takes --reproducible runs with it: its deadline out of reach, the step
    # budget alone ends its steps, and its verdict is the same on any machine and under any load.
    file(STRINGS ${_src} _reproducible REGEX "--reproducible")
    if(_name STREQUAL "06_your_own_robot")
      # Two models/ur5.urdf arms, three goal pairs (one crossing), checked on the URDF's shapes.
      # The 1 s deadline leaves every solve to its evaluation cap: the verdict does not depend
      # on the machine's load.
      add_test(NAME example_${_name} COMMAND ${_name} --pairs 3 --deadline 1 --min-converged 3)
    elseif(_reproducible)
      add_test(NAME example_${_name} COMMAND ${_name} --reproducible)
    else()
      add_test(NAME example_${_name} COMMAND ${_name})
    endif()
    set_tests_properties(example_${_name} PROPERTIES TIMEOUT 300)
  endif()
endforeach()
