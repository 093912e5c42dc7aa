# The Python module's tests (pytest, Debian python3-pytest), run by ctest as one test.
add_executable(vpc_python_reference reference_loop.cpp)
target_link_libraries(vpc_python_reference PRIVATE vpc_app vpc_warnings)

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                RESULT_VARIABLE _vpc_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_vpc_no_pytest)
  message(STATUS "vpc: the Python tests need pytest and numpy for ${Python3_EXECUTABLE} "
                 "(python3-pytest python3-numpy; scripts/setup.sh)")
  return()
endif()
set(_vpc_example_05 "")
if(TARGET 05_embed_in_your_loop)
  set(_vpc_example_05 $<TARGET_FILE:05_embed_in_your_loop>)
endif()
set(_vpc_run "")
if(TARGET vpc_run)
  set(_vpc_run $<TARGET_FILE:vpc_run>)
endif()
add_test(NAME python_pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(
  python_pytest
  PROPERTIES ENVIRONMENT
             "PYTHONPATH=${VPC_PYTHON_BUILD_DIR};VPC_MODELS_DIR=${VPC_MODELS_DIR};VPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};VPC_REFERENCE_LOOP=$<TARGET_FILE:vpc_python_reference>;VPC_EXAMPLE_05=${_vpc_example_05};VPC_RUN=${_vpc_run};VPC_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out"
             TIMEOUT 600)

# `cmake --install` of the Python component into a fresh prefix: the package lands where the
# system Python looks under that prefix, and imports from there.
add_test(NAME python_install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install
                 -DPACKAGE_DIR=${VPC_PYTHON_INSTALL_DIR}
                 -DINSTALL_PREFIX=${CMAKE_INSTALL_PREFIX} -DPYTHON=${Python3_EXECUTABLE} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)

# `pip wheel --no-build-isolation` of a copy of the packaging files, offline, reusing this build
# (VPC_BUILD_DIR): the wheel holds the package and the module, and installs into a folder that
# the system Python then imports from.
add_test(NAME python_pip_wheel
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/pip -DPYTHON=${Python3_EXECUTABLE} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_pip_test.cmake)
set_tests_properties(python_pip_wheel PROPERTIES DEPENDS python_install TIMEOUT 300)
