find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# vpc_add_test(<name> <sources...>): one GoogleTest executable, discovered by ctest.
function(vpc_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vpc::vpc vpc_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

# One folder per header group, mirroring include/vpc/.
foreach(_dir core camera kinematics prediction geometry control simulation integration apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

# Package checks (they test the build and install, not the code: the sanitizer run skips them).
option(VPC_PACKAGE_TESTS "Test that each header compiles alone and that the install is usable" ON)
if(NOT VPC_PACKAGE_TESTS)
  return()
endif()

# Every public header compiles on its own (C++17, the floor), and the umbrella header, which
# includes them all, compiles as C++20 too.
file(GLOB_RECURSE _vpc_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/vpc/*.hpp)
set(_vpc_header_sources)
foreach(_h ${_vpc_headers})
  string(MAKE_C_IDENTIFIER ${_h} _id)
  set(_src ${CMAKE_CURRENT_BINARY_DIR}/headers/${_id}.cpp)
  file(GENERATE OUTPUT ${_src} CONTENT "#include <${_h}>\n#include <${_h}>  // include guard\n")
  list(APPEND _vpc_header_sources ${_src})
endforeach()
add_library(vpc_headers_cxx17 OBJECT EXCLUDE_FROM_ALL ${_vpc_header_sources})
set(_vpc_umbrella ${CMAKE_CURRENT_BINARY_DIR}/headers/umbrella_cxx20.cpp)
file(GENERATE OUTPUT ${_vpc_umbrella} CONTENT "#include <vpc/vpc.hpp>\n")
add_library(vpc_headers_cxx20 OBJECT EXCLUDE_FROM_ALL ${_vpc_umbrella})
foreach(_std 17 20)
  target_link_libraries(vpc_headers_cxx${_std} PRIVATE vpc::vpc vpc_warnings)
  set_target_properties(vpc_headers_cxx${_std} PROPERTIES CXX_STANDARD ${_std}
                                                          CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
endforeach()
add_test(NAME headers_compile_alone
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --parallel 2 --target
                 vpc_headers_cxx17 vpc_headers_cxx20)
set_tests_properties(headers_compile_alone PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# A consumer project builds against a fresh `cmake --install` of this tree.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
