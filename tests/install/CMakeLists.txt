# A project that uses the installed vpc package, as a user would.
cmake_minimum_required(VERSION 3.21)
project(vpc_consumer LANGUAGES CXX)
find_package(vpc 0.1 CONFIG REQUIRED)
# The package must not push the project's own warning flags onto its users.
get_target_property(_opts vpc::vpc INTERFACE_COMPILE_OPTIONS)
if(_opts)
  message(FATAL_ERROR "vpc::vpc exports compile options to consumers: ${_opts}")
endif()
# C++20, above the package's floor (cxx_std_17): main.cpp, which includes vpc/vpc.hpp first, is
# the check that the umbrella header compiles alone as C++20.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_executable(vpc_consumer main.cpp)
target_link_libraries(vpc_consumer PRIVATE vpc::vpc)
# vpc's installed headers as -I, not -isystem (the default for an imported target's include
# directories), so that the project's warnings, passed in CMAKE_CXX_FLAGS, apply to them as in
# the build tree; Eigen's, FCL's and urdfdom's stay system headers. Before CMake 3.23 neither
# property exists and vpc's headers are compiled as system headers, without warnings.
if(NOT CMAKE_VERSION VERSION_LESS 3.25)
  set_property(TARGET vpc::vpc PROPERTY SYSTEM FALSE)
else()
  set_property(TARGET vpc::vpc PROPERTY IMPORTED_NO_SYSTEM TRUE)
endif()
# The README's loop, examples/05_embed_in_your_loop.cpp, built against the installed package with
# the project's warnings; run_install_test.cmake runs it on the section 5.2-5.5 setups.
if(DEFINED VPC_SOURCE_DIR)
  add_executable(vpc_embed ${VPC_SOURCE_DIR}/examples/05_embed_in_your_loop.cpp)
  target_link_libraries(vpc_embed PRIVATE vpc::vpc)
  target_compile_definitions(vpc_embed PRIVATE VPC_MODELS_DIR="${VPC_SOURCE_DIR}/models")
endif()
