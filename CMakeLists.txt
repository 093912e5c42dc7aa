cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(vpc VERSION 0.1.0 DESCRIPTION "Visual Predictive Control of several robot arms" LANGUAGES CXX)

option(VPC_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(VPC_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(VPC_BUILD_BENCHMARKS "Build vpc_bench (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(VPC_WARNINGS_AS_ERRORS "Treat warnings as errors on the project's own targets" OFF)
option(VPC_SANITIZE "Build the project's own targets with ASan+UBSan" OFF)
option(VPC_BUILD_FUZZERS "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)
# Unity builds of the test executables and of vpc_bench (tests/CMakeLists.txt says why and what
# it asks of the test files).
option(VPC_UNITY_BUILD "One translation unit each for vpc_tests, vpc_tests_alloc, vpc_bench" ON)
# vpc_tests in batches of this many files (0: one translation unit). The tests link vpc_compiled
# (cmake/vpc_compiled.cmake), so a batch costs little more than its own code, and the batches
# build on all cores at once.
set(VPC_UNITY_BATCH_SIZE 8 CACHE STRING "Files per unity batch of vpc_tests (0: all in one)")
# vpc_tests_alloc counts the heap allocations of a step (tests/support/allocation_counter.hpp).
# Its counter interposes malloc, as a sanitizer's runtime does: not in a sanitizer build.
if(VPC_SANITIZE)
  set(_vpc_alloc_default OFF)
else()
  set(_vpc_alloc_default ON)
endif()
option(VPC_ALLOCATION_TESTS "Build and run the allocation-counting tests (vpc_tests_alloc)"
       ${_vpc_alloc_default})
if(VPC_SANITIZE AND VPC_ALLOCATION_TESTS)
  message(FATAL_ERROR "VPC_ALLOCATION_TESTS = ON with VPC_SANITIZE = ON; expected OFF: the "
                      "allocation counter and the sanitizer's runtime both interpose malloc")
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  # ccache, when installed, for rebuilds (a fresh clone gains nothing: nothing is cached yet). A
  # launcher given on the command line (-DCMAKE_CXX_COMPILER_LAUNCHER=...) wins.
  find_program(VPC_CCACHE ccache)
  if(VPC_CCACHE AND NOT DEFINED CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${VPC_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt CONFIG REQUIRED)    # NLopt::nlopt; nlopt.hpp needs only the C library
find_package(urdfdom CONFIG REQUIRED)  # urdfdom::urdfdom_model
find_package(fcl CONFIG REQUIRED)      # fcl (0.7 exports no namespace)
find_package(Qhull CONFIG REQUIRED)    # Qhull::qhull_r, the reentrant C library (convex_hull.hpp)
find_package(assimp CONFIG REQUIRED)   # assimp::assimp (mesh files: parsers/mesh_file.hpp)
find_package(tinyxml2 CONFIG REQUIRED) # tinyxml2::tinyxml2 (SRDF: parsers/srdf.hpp)

add_library(vpc INTERFACE)
add_library(vpc::vpc ALIAS vpc)
target_compile_features(vpc INTERFACE cxx_std_17)
target_include_directories(vpc INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vpc INTERFACE Eigen3::Eigen NLopt::nlopt urdfdom::urdfdom_model fcl
                                      Qhull::qhull_r assimp::assimp tinyxml2::tinyxml2)

# Warnings and sanitizers for the project's own targets only: never exported to consumers.
# VPC_WARNING_FLAGS: GCC's and clang's set (the install test compiles its consumer with them too).
set(VPC_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wnon-virtual-dtor)
add_library(vpc_warnings INTERFACE)
target_compile_options(
  vpc_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:${VPC_WARNING_FLAGS}>
                         $<$<BOOL:${VPC_WARNINGS_AS_ERRORS}>:-Werror>)
if(VPC_SANITIZE)
  target_compile_options(vpc_warnings INTERFACE -fsanitize=address,undefined
                                                -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(vpc_warnings INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/vpc_compiled.cmake)
if(PROJECT_IS_TOP_LEVEL)
  include(cmake/vpc_doxygen.cmake)  # vpc_api_docs, on demand
endif()

set(VPC_MODELS_DIR "${PROJECT_SOURCE_DIR}/models")

# The runner programs (vpc_run, ...): application code with its own dependency (yaml-cpp).
option(VPC_BUILD_APPS "Build the vpc_run scenario runner" ${PROJECT_IS_TOP_LEVEL})
if(VPC_BUILD_APPS AND EXISTS ${PROJECT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

# The Python module (python/CMakeLists.txt): AUTO builds it when pybind11 and the Python headers
# are found, ON requires them. It is built for the system Python, /usr/bin/python3, whose
# packages (numpy, pytest) scripts/setup.sh installs, unless -DPython3_EXECUTABLE names another.
set(VPC_BUILD_PYTHON AUTO CACHE STRING "Build the Python module vpc (AUTO, ON, OFF)")
set_property(CACHE VPC_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(NOT VPC_BUILD_PYTHON MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "VPC_BUILD_PYTHON = '${VPC_BUILD_PYTHON}'; expected AUTO, ON or OFF")
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the module and the tests")
endif()

if(VPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VPC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VPC_BUILD_BENCHMARKS)
  add_subdirectory(tests/benchmark)
endif()
if(VPC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(NOT VPC_BUILD_PYTHON STREQUAL "OFF")
  add_subdirectory(python)  # after the examples: its tests run example 05 beside its own
endif()

set(VPC_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/vpc/cmake)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES models/pr2_arms.urdf models/third_arm.urdf models/ur5.urdf
        DESTINATION ${CMAKE_INSTALL_DATADIR}/vpc/models OPTIONAL)
install(TARGETS vpc EXPORT vpcTargets)
install(EXPORT vpcTargets NAMESPACE vpc:: DESTINATION ${VPC_CMAKE_DIR})
configure_package_config_file(cmake/vpcConfig.cmake.in ${PROJECT_BINARY_DIR}/vpcConfig.cmake
                              INSTALL_DESTINATION ${VPC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vpcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/vpcConfig.cmake ${PROJECT_BINARY_DIR}/vpcConfigVersion.cmake
        DESTINATION ${VPC_CMAKE_DIR})
