find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# How the tests are built
# -----------------------
# Adding a test file: put tests/<folder>/test_<what>.cpp into the folder and its name into the
# folder's vpc_add_tests(...) list (tests/<folder>/CMakeLists.txt). Nothing else.
#
# vpc_add_tests(<files...>) puts each file into one of two shared GoogleTest executables:
#   vpc_tests        the files that do not count heap allocations;
#   vpc_tests_alloc  the files that include "support/allocation_counter.hpp" (CMake reads the
#                    file when it configures): they link support/allocation_counter.cpp, which
#                    interposes the C allocator to count every heap allocation, so these files
#                    never share an executable with the others.
# With VPC_UNITY_BUILD=ON (the default) they are unity-built: vpc_tests in batches of
# VPC_UNITY_BATCH_SIZE files, vpc_tests_alloc as one translation unit. Why: GCC spends 3-4 s on
# the headers of Eigen, FCL and the vpc declarations in every translation unit; a batch pays
# that once. The
# price: the files of a batch share one scope. A name at file scope, anonymous namespaces
# included (kPi, TwoArms, a helper function), must not be defined in two files of the group; a
# clash is a compile error ("redefinition of ..."), fixed by renaming in the new file. Re-run
# CMake when a file gains or loses the allocation_counter.hpp include (a change of a list re-runs
# it anyway).
# -DVPC_UNITY_BUILD=OFF compiles one translation unit per file (vpc_tests links them; each
# allocation-counting file is an executable of its own): quicker while editing one file, and it
# checks that each file includes what it uses.
#
# vpc_add_test(<name> <sources...>): a GoogleTest executable of its own (tests/apps uses it), for
# a file that needs other libraries or must not share the scope of the others.
#
# The executables link vpc::compiled (cmake/vpc_compiled.cmake): the library's definitions are
# compiled once, not in every test's translation unit. The header-only build is under test in
# install_consumer (tests/install/).
#
# The tests' own code is compiled at -O1 in a Release build: the library under test is
# vpc_compiled, at the build's -O3, and the tests' assertions and set-up need no more; it saves a
# fifth of their compile time. At -O1, GCC 12 reports a maybe-uninitialized value inside Eigen's
# DenseStorage that -O2 and -O3 do not: a false positive, so the warning is off in these units.
#
# Either way every TEST is one ctest test named Suite.Name (gtest_discover_tests); select them
# with `ctest -R <regex>`.
function(vpc_test_target name library)
  target_link_libraries(${name} PRIVATE ${library} vpc_warnings GTest::gtest_main)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1 -Wno-maybe-uninitialized>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

function(vpc_add_test name)
  add_executable(${name} ${ARGN})
  vpc_test_target(${name} vpc::compiled)
endfunction()

# The same for the allocation-counting files, with the counter.
function(vpc_add_alloc_test name)
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  vpc_test_target(${name} vpc::compiled)
endfunction()

function(vpc_add_tests)
  foreach(_file ${ARGN})
    get_filename_component(_file ${_file} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    if(NOT EXISTS ${_file})
      message(FATAL_ERROR "vpc_add_tests: no file ${_file}")
    endif()
    file(STRINGS ${_file} _counts
         REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]support/allocation_counter\\.hpp[\">]")
    if(_counts)
      set_property(GLOBAL APPEND PROPERTY VPC_ALLOC_TEST_SOURCES ${_file})
    else()
      set_property(GLOBAL APPEND PROPERTY VPC_TEST_SOURCES ${_file})
    endif()
  endforeach()
endfunction()

# One folder per header group, mirroring include/vpc/.
foreach(_dir core camera kinematics parsers prediction geometry control simulation integration apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()

# The shared executables, from the files the folders listed (in the folders' order).
get_property(_sources GLOBAL PROPERTY VPC_TEST_SOURCES)
if(_sources)
  vpc_add_test(vpc_tests ${_sources})
  if(VPC_UNITY_BUILD)
    set_target_properties(vpc_tests PROPERTIES UNITY_BUILD ON
                                               UNITY_BUILD_BATCH_SIZE ${VPC_UNITY_BATCH_SIZE})
  endif()
endif()
get_property(_sources GLOBAL PROPERTY VPC_ALLOC_TEST_SOURCES)
if(NOT VPC_ALLOCATION_TESTS)
  set(_sources)
endif()
if(_sources AND VPC_UNITY_BUILD)
  vpc_add_alloc_test(vpc_tests_alloc ${_sources})
  set_target_properties(vpc_tests_alloc PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
else()
  foreach(_src ${_sources})
    get_filename_component(_name ${_src} NAME_WE)
    vpc_add_alloc_test(${_name} ${_src})
  endforeach()
endif()

# Package checks (they test the build and install, not the code: the sanitizer run skips them).
option(VPC_PACKAGE_TESTS "Test that each header compiles alone and that the install is usable" ON)
if(NOT VPC_PACKAGE_TESTS)
  return()
endif()

# Every public header compiles on its own as C++17, the floor (and the umbrella header as C++20:
# install_consumer below). The objects are part of the build, so that make compiles their
# translation units on both cores together with the others, and the test
# checks that they are up to date, compiling what changed since: a header that does not compile
# alone fails the build and this test. Never unity-built, whatever CMAKE_UNITY_BUILD says: each
# header needs a translation unit of its own.
# The headers are compiled with VPC_COMPILED, declarations only (2 s a header instead of up to
# 25 s): their definitions (.hxx) are compiled by vpc_compiled, and
# header-only, all of them together, by install_consumer.
file(GLOB_RECURSE _vpc_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/vpc/*.hpp)
# The internal ones too (the step's parts in solver/ and perception/): each must compile alone.
# vpc_header_objects(<target> <definition> <headers...>): an OBJECT library of one translation
# unit per header, which includes it twice (the second checks its include guard), compiled as
# C++17 with <definition> defined.
function(vpc_header_objects target definition)
  set(_sources)
  foreach(_h ${ARGN})
    string(MAKE_C_IDENTIFIER ${_h} _id)
    set(_src ${CMAKE_CURRENT_BINARY_DIR}/${target}/${_id}.cpp)
    file(GENERATE OUTPUT ${_src} CONTENT "#include <${_h}>\n#include <${_h}>  // include guard\n")
    list(APPEND _sources ${_src})
  endforeach()
  add_library(${target} OBJECT ${_sources})
  target_link_libraries(${target} PRIVATE vpc::vpc vpc_warnings)
  target_compile_definitions(${target} PRIVATE ${definition})
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                             CXX_EXTENSIONS OFF UNITY_BUILD OFF)
endfunction()
# The headers of vpc_headers_without_urdfdom (below) are compiled there only, the stronger check.
set(_vpc_headers_without_urdfdom
    vpc/parsers/urdf.hpp vpc/kinematics/camera_axes.hpp vpc/kinematics/arm_kinematics.hpp
    vpc/problem/vpc_problem.hpp vpc/control/vpc_controller.hpp)
set(_vpc_headers_cxx17 ${_vpc_headers})
list(REMOVE_ITEM _vpc_headers_cxx17 ${_vpc_headers_without_urdfdom})
vpc_header_objects(vpc_headers_cxx17 VPC_COMPILED ${_vpc_headers_cxx17})
# The controller's options, StepResult and the solver's types compile without NLopt: nlopt.h's
# include guard is defined, so that an #include <nlopt.h> brings nothing and any use of it fails.
# Header-only, as a user includes them.
vpc_header_objects(vpc_headers_without_nlopt NLOPT_H vpc/solver/solver_types.hpp
                   vpc/solver/step_result.hpp vpc/control/controller_options.hpp
                   vpc/problem/vpc_options.hpp vpc/solver/strategy.hpp)
# The URDF reader's declarations, the kinematics and the controller compile without urdfdom,
# tinyxml2 and assimp (their include guards defined), as the library's own targets compile them
# (VPC_COMPILED): only the definitions that read robot files include them.
vpc_header_objects(
  vpc_headers_without_urdfdom
  "VPC_COMPILED;URDF_PARSER_URDF_PARSER_H;URDF_INTERFACE_MODEL_H;TINYXML2_INCLUDED;AI_ASSIMP_HPP_INC"
  ${_vpc_headers_without_urdfdom})
add_test(NAME headers_compile_alone
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --parallel 2 --target
                 vpc_headers_cxx17 vpc_headers_without_nlopt vpc_headers_without_urdfdom)
# Serial (ctest runs it last, alone): it may re-run CMake and compile on both cores.
set_tests_properties(headers_compile_alone PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# Every definition in a .hxx is VPC_INLINE, and every header reaches its .hxx only without
# VPC_COMPILED (include/vpc/core/compiled.hpp): a definition that is not inline links twice in a
# header-only program of two translation units, which no build of the project has.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The include folders are layers (tests/package/check_layers.py): none includes a folder above it,
# and NLopt, FCL and assimp are included only by the files that own them.
add_test(NAME include_layers
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/package/check_layers.py
                 ${PROJECT_SOURCE_DIR}/include)
add_test(NAME hxx_definitions_inline
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/package/check_hxx.py
                 ${PROJECT_SOURCE_DIR}/include)

# A consumer project builds against a fresh `cmake --install` of this tree, and runs. Its
# main.cpp includes vpc/vpc.hpp first and is compiled as C++20 with the project's warnings
# (errors too with VPC_WARNINGS_AS_ERRORS): this is also the check that the umbrella header
# compiles alone as C++20, formerly an object of its own compiled the same way (40 s saved).
# One compiler process: it runs beside the other tests; COST makes ctest start it first.
set(_vpc_consumer_flags)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(_vpc_consumer_flags ${VPC_WARNING_FLAGS})
  if(VPC_WARNINGS_AS_ERRORS)
    list(APPEND _vpc_consumer_flags -Werror)
  endif()
endif()
string(JOIN " " _vpc_consumer_flags ${_vpc_consumer_flags})
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${_vpc_consumer_flags}" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 COST 1000)

# The API reference (cmake/vpc_doxygen.cmake) builds, has VpcController's page, and Doxygen warns
# of nothing: every documented parameter list is complete and every reference resolves.
if(TARGET vpc_api_docs)
  add_test(NAME api_docs
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -P
                   ${CMAKE_CURRENT_SOURCE_DIR}/package/run_api_docs.cmake)
  set_tests_properties(api_docs PROPERTIES TIMEOUT 300)
endif()
